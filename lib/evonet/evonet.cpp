// Evonet: step-by-step neural-network policies over caller-owned buffers.
//
// Neurons of one network are ordered inputs, hiddens, output neurons (K = I + H + O,
// O = noutputs * nbins). Heterogeneous networks have one parameter slice each, in network
// order; homogeneous ones share one. The slice of one network is laid out as
//   [hidden biases, output biases]            (only when bias = 1)
//   weight blocks in the order listed below, each receiver-major
//   [O log-stds]                              (only when randAct = 2)
// Blocks per architecture (C = connection receivers <- senders):
//   0 feed-forward, H = 0      C(out <- in)
//   0 feed-forward, 1 layer    C(hid <- in), C(out <- hid)
//   0 feed-forward, L layers   C(h1 <- in), C(h2 <- h1), ..., C(out <- hL); the H hidden
//                              units are split into L consecutive layers (the first
//                              H % L layers get one unit more); biases stay [hiddens, outputs]
//   1 recurrent                C(hid <- in), C(hid <- hid), C(out <- hid), C(out <- out)
//   2 fully recurrent          C(hid+out <- all K)
//   3 LSTM                     per hidden unit, gates forget, input, output, candidate,
//                              each over [inputs, hiddens]; then C(out <- hid). The H hidden
//                              biases stay allocated (layout of the original) but unused.
// Senders that are updated later in the step contribute their previous-step activation.
#include "evonet.h"
#include "evonet_kernels.h"

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <stdexcept>

// gcc/clang on x86-64 ELF (Linux, BSD) can build a function for a given instruction set.
#if defined(__x86_64__) && defined(__ELF__) && defined(__GNUC__)
#define EVONET_HAVE_AVX2_BUILD 1
#else
#define EVONET_HAVE_AVX2_BUILD 0
#endif

namespace evo {

namespace {

using namespace kernels;

EVO_INLINE void setBias(const double* bias, int n, double* net) {
    if (bias) std::memcpy(net, bias, sizeof(double) * n);
    else std::memset(net, 0, sizeof(double) * n);
}

const char* activationName(int code) {
    static const char* names[] = {"copy", "logistic", "tanh", "linear", "binary"};
    return names[code];
}

int inRange(int v, int lo, int hi, int fallback) { return (v >= lo && v <= hi) ? v : fallback; }

// The AVX2 build of the step is used when the CPU has AVX2, unless the environment
// variable EVONET_NO_AVX2 is set (non-empty): the tests use it to check that both builds
// give the same bits.
bool chooseAvx2() {
#if EVONET_HAVE_AVX2_BUILD
    const char* off = std::getenv("EVONET_NO_AVX2");
    if (off && *off) return false;
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx2");
#else
    return false;
#endif
}

}  // namespace

Evonet::Evonet(int nnetworks, int heterogeneous, int ninputs, int nhiddens, int noutputs,
               int nlayers, int nhiddens2, int bias, int netType, int actFunct, int outType,
               int wInit, int clip, int normalize, int randAct, double randActR, double wrange,
               int nbins, double low, double high)
    : Evonet(EvonetDef{nnetworks, heterogeneous, ninputs, nhiddens, noutputs, nlayers, nhiddens2,
                       bias, netType, actFunct, outType, wInit, clip, normalize, randAct, randActR,
                       wrange, nbins, low, high}) {}

// nhiddens2 is ignored, as in the original.
Evonet::Evonet(const EvonetDef& def) : def_(def) {
    const int nnetworks = def.nnetworks, heterogeneous = def.heterogeneous, ninputs = def.ninputs,
              nhiddens = def.nhiddens, noutputs = def.noutputs, bias = def.bias,
              netType = def.netType, actFunct = def.actFunct, outType = def.outType,
              wInit = def.wInit, clip = def.clip, normalize = def.normalize,
              randAct = def.randAct, nbins = def.nbins;
    int nlayers = def.nlayers;
    const double randActR = def.randActR, wrange = def.wrange, low = def.low, high = def.high;
    if (nnetworks < 1) throw std::invalid_argument("nnetworks must be >= 1");
    if (ninputs < 1) throw std::invalid_argument("ninputs must be >= 1");
    if (noutputs < 1) throw std::invalid_argument("noutputs must be >= 1");
    if (nhiddens < 0) throw std::invalid_argument("nhiddens must be >= 0");
    if (netType < 0 || netType > 3)
        throw std::invalid_argument("netType must be 0 (feed-forward), 1 (recurrent), "
                                    "2 (fully recurrent) or 3 (LSTM)");
    if (actFunct < 0 || actFunct > 4 || outType < 0 || outType > 4)
        throw std::invalid_argument("actFunct and outType must be in 0..4");

    std::ostringstream warn;
    nnets_ = nnetworks;
    hetero_ = heterogeneous ? 1 : 0;
    nin_ = ninputs;
    nhid_ = nhiddens;
    nact_ = noutputs;
    bias_ = bias ? 1 : 0;
    arch_ = static_cast<Arch>(netType);
    actHid_ = actFunct;
    actOut_ = outType;
    outType_ = outType;
    if (arch_ == Arch::Lstm) actHid_ = kLinear;  // hidden output is tanh(c) * o already

    if (nlayers < 1) nlayers = 1;
    if (netType > 0 && nlayers != 1) {
        warn << "nlayers forced to 1: only feed-forward networks have several layers\n";
        nlayers = 1;
    }
    if (nhid_ > 0 && nlayers > nhid_) {
        warn << "nlayers reduced to " << nhid_ << ": fewer hidden units than layers\n";
        nlayers = nhid_;
    }
    wInit_ = inRange(wInit, 0, 2, 0);
    clip_ = inRange(clip, 0, 1, 0);
    normalize_ = inRange(normalize, 0, 1, 0);
    randAct_ = inRange(randAct, 0, 2, 0);
    nbins_ = inRange(nbins, 1, 20, 1);
    if (wInit_ != wInit) warn << "wInit " << wInit << " unknown, using 0\n";
    if (nbins_ != nbins) warn << "nbins " << nbins << " outside 1..20, using 1\n";
    randActR_ = randActR;
    wrange_ = wrange;
    low_ = low;
    high_ = high;
    warnings_ = warn.str();

    nout_ = nact_ * nbins_;
    nneur_ = nin_ + nhid_ + nout_;
    if (arch_ == Arch::FeedForward && nhid_ > 0) {
        for (int l = 0; l < nlayers; ++l) layers_.push_back(nhid_ / nlayers + (l < nhid_ % nlayers));
    }
    buildLayout();

    ownAct_.assign(static_cast<size_t>(nneur_) * nnets_, 0.0);
    act_ = ownAct_.data();
    cell_.assign(static_cast<size_t>(lstmPaddedUnits()) * nnets_, 0.0);
    // scratch: net inputs of a layer, or the LSTM's gates and new hiddens (see updateLstm)
    net_.assign(static_cast<size_t>(5 * lstmPaddedUnits() + nneur_), 0.0);
    useAvx2_ = chooseAvx2();
    sum_.assign(nin_, 0.0);
    sumsq_.assign(nin_, 0.0);
    mean_.assign(nin_, 0.0);
    std_.assign(nin_, 1.0);
    resetNormalizationVectors();
    rng_.seed(0);
}

void Evonet::buildLayout() {
    const int I = nin_, H = nhid_, O = nout_;
    int off = bias_ * (H + O);
    // xavier std uses the block's senders plus those of a neighbouring block with the
    // same receivers (recurrent architecture).
    auto add = [&](int rows, int rowLen, int receivers, int fanIn) {
        blocks_.push_back({off, rows, rowLen, std::sqrt(2.0 / (fanIn + receivers))});
        off += rows * rowLen;
    };
    switch (arch_) {
    case Arch::FeedForward: {
        int senders = I;
        for (int m : layers_) {
            add(m, senders, m, senders);
            senders = m;
        }
        add(O, senders, O, senders);
        break;
    }
    case Arch::Recurrent:
        add(H, I, H, I + H);
        add(H, H, H, I + H);
        add(O, H, O, H + O);
        add(O, O, O, H + O);
        break;
    case Arch::FullyRecurrent:
        add(H + O, nneur_, H + O, nneur_);
        break;
    case Arch::Lstm:
        add(4 * H, I + H, H, I + H);
        add(O, H, O, H);
        break;
    }
    offLogstd_ = off;
    nsingle_ = off + (randAct_ == 2 ? O : 0);
}

int Evonet::computeParameters() const { return hetero_ ? nsingle_ * nnets_ : nsingle_; }

void Evonet::setGenotype(double* params) { genotype_ = params; }
void Evonet::setInput(float* obs) { input_ = obs; }
void Evonet::setOutput(float* act) { output_ = act; }
void Evonet::setNeuronact(double* act) { act_ = act ? act : ownAct_.data(); }
void Evonet::setNormalization(double* vec) { normvec_ = vec; }

void Evonet::seed(uint64_t s) {
    rng_.seed(s);
}

void Evonet::initWeights() {
    if (!genotype_) throw std::logic_error("initWeights: no genotype buffer registered");
    const int nblocks = hetero_ ? nnets_ : 1;
    for (int n = 0; n < nblocks; ++n) {
        double* p = genotype_ + static_cast<long>(n) * nsingle_;
        for (int i = 0; i < bias_ * (nhid_ + nout_); ++i) p[i] = 0.0;
        for (size_t b = 0; b < blocks_.size(); ++b) {
            const Block& blk = blocks_[b];
            double* w = p + blk.offset;
            const int count = blk.rows * blk.rowLen;
            if (wInit_ == 0) {
                for (int i = 0; i < count; ++i) w[i] = rng_.gaussian() * blk.xavierStd;
            } else if (wInit_ == 2) {
                for (int i = 0; i < count; ++i) w[i] = rng_.uniform(-wrange_, wrange_);
            } else {
                // Each row (a receiver's incoming weights; for LSTM one gate of a
                // receiver) gets L2 norm 1, or 0.01 in the last block for linear outputs.
                const double target = (b + 1 == blocks_.size() && outType_ == kLinear) ? 0.01 : 1.0;
                for (int r = 0; r < blk.rows; ++r) {
                    double* row = w + static_cast<long>(r) * blk.rowLen;
                    double ss = 0.0;
                    for (int i = 0; i < blk.rowLen; ++i) {
                        row[i] = rng_.gaussian();
                        ss += row[i] * row[i];
                    }
                    const double scale = ss > 0.0 ? target / std::sqrt(ss) : 0.0;
                    for (int i = 0; i < blk.rowLen; ++i) row[i] *= scale;
                }
            }
        }
        for (int i = offLogstd_; i < nsingle_; ++i) p[i] = 0.0;
    }
}

void Evonet::resetNet() {
    std::memset(act_, 0, sizeof(double) * nneur_ * nnets_);
    std::fill(cell_.begin(), cell_.end(), 0.0);
}

// Observation statistics (raw values), normalisation and clipping, in place in the
// caller's input buffer; then the processed inputs become the input activations.
EVO_INLINE void Evonet::prepareInputs(float* x, double* a) {
    if (normphase_) {
        for (int i = 0; i < nin_; ++i) {
            const double v = x[i];
            sum_[i] += v;
            sumsq_[i] += v * v;
        }
        count_ += 1.0;
    }
    if (normalize_)
        for (int i = 0; i < nin_; ++i) x[i] = static_cast<float>((x[i] - mean_[i]) / std_[i]);
    if (clip_)
        for (int i = 0; i < nin_; ++i) x[i] = x[i] < -5.0f ? -5.0f : (x[i] > 5.0f ? 5.0f : x[i]);
    for (int i = 0; i < nin_; ++i) a[i] = x[i];
}

EVO_INLINE void Evonet::updateFeedForward(const double* p, double* a) {
    const double* bias = bias_ ? p : nullptr;
    int src = 0, nsrc = nin_, dst = nin_;
    for (size_t l = 0; l < layers_.size(); ++l) {
        const int m = layers_[l];
        denseLayer(p + blocks_[l].offset, bias ? bias + (dst - nin_) : nullptr, a + src, m, nsrc,
                   actHid_, a + dst);
        src = dst;
        nsrc = m;
        dst += m;
    }
    denseLayer(p + blocks_.back().offset, bias ? bias + nhid_ : nullptr, a + src, nout_, nsrc,
               actOut_, a + dst);
}

EVO_INLINE void Evonet::updateRecurrent(const double* p, double* a) {
    const double* bias = bias_ ? p : nullptr;
    const int I = nin_, H = nhid_, O = nout_;
    double* net = net_.data();
    setBias(bias, H, net);
    matvecAdd(p + blocks_[0].offset, a, H, I, net);
    matvecAdd(p + blocks_[1].offset, a + I, H, H, net);  // previous hiddens
    activate(actHid_, net, a + I, H);
    setBias(bias ? bias + H : nullptr, O, net);
    matvecAdd(p + blocks_[2].offset, a + I, O, H, net);      // new hiddens
    matvecAdd(p + blocks_[3].offset, a + I + H, O, O, net);  // previous outputs
    activate(actOut_, net, a + I + H, O);
}

EVO_INLINE void Evonet::updateFullyRecurrent(const double* p, double* a) {
    const int H = nhid_, O = nout_;
    double* net = net_.data();
    setBias(bias_ ? p : nullptr, H + O, net);
    matvecAdd(p + blocks_[0].offset, a, H + O, nneur_, net);  // current inputs, previous rest
    activate(actHid_, net, a + nin_, H);
    activate(actOut_, net + H, a + nin_ + H, O);
}

EVO_INLINE void Evonet::updateLstm(const double* p, double* a, double* cell) {
    const int I = nin_, H = nhid_, O = nout_, Z = I + H;
    // Scratch: the gates of every unit, four per unit and padded with zeros to a multiple
    // of four units, then the new hiddens (same padding). `cell` is padded likewise.
    double* gates = net_.data();
    double* hnew = gates + 4 * lstmPaddedUnits();
    // Gate net inputs first (they read the previous hiddens in a[I .. I+H)): a unit's
    // rows forget, input, output, candidate are consecutive in the genotype, so one dot4
    // gives the unit's vector of four.
    const double* w = p + blocks_[0].offset;
    for (int j = 0; j < H; ++j) {
        const double* wj = w + static_cast<long>(4 * j) * Z;
        store4(gates + 4 * j, dot4(wj, wj + Z, wj + 2 * Z, wj + 3 * Z, a, Z));
    }
    // logistic(f + 1), logistic(i), logistic(o), tanh(cand); a loop of its own, whose
    // iterations are independent so the exp chains overlap
    for (int j = 0; j < H; ++j) store4(gates + 4 * j, lstmGates(load4(gates + 4 * j)));
    // c = c' f + tanh(cand) i;  h = tanh(c) o, four units at a time: a 4 x 4 transpose
    // turns four units' gate vectors into one vector per gate. Padding units stay 0.
    for (int j = 0; j < H; j += 4) {
        const v4d u0 = load4(gates + 4 * j), u1 = load4(gates + 4 * j + 4);
        const v4d u2 = load4(gates + 4 * j + 8), u3 = load4(gates + 4 * j + 12);
        const v4d t0 = EVO_SHUFFLE(u0, u1, 0, 4, 2, 6), t1 = EVO_SHUFFLE(u0, u1, 1, 5, 3, 7);
        const v4d t2 = EVO_SHUFFLE(u2, u3, 0, 4, 2, 6), t3 = EVO_SHUFFLE(u2, u3, 1, 5, 3, 7);
        const v4d f = EVO_SHUFFLE(t0, t2, 0, 1, 4, 5), in = EVO_SHUFFLE(t1, t3, 0, 1, 4, 5);
        const v4d o = EVO_SHUFFLE(t0, t2, 2, 3, 6, 7), cand = EVO_SHUFFLE(t1, t3, 2, 3, 6, 7);
        const v4d c = load4(cell + j) * f + cand * in;
        store4(cell + j, c);
        store4(hnew + j, tanhRef(c) * o);
    }
    for (int j = 0; j < H; ++j) a[I + j] = hnew[j];
    denseLayer(p + blocks_[1].offset, bias_ ? p + H : nullptr, hnew, O, H, actOut_, a + I + H);
}

EVO_INLINE void Evonet::writeActions(const double* p, const double* a, float* y) {
    const double* o = a + nin_ + nhid_;
    for (int k = 0; k < nact_; ++k) {
        double v;
        if (nbins_ == 1) {
            v = o[k];
        } else {
            const double* bins = o + k * nbins_;
            int best = 0;
            for (int j = 1; j < nbins_; ++j)
                if (bins[j] > bins[best]) best = j;
            v = low_ + static_cast<double>(best) / (nbins_ - 1) * (high_ - low_);
        }
        if (randAct_ == 1) v += rng_.gaussian() * randActR_;
        else if (randAct_ == 2) v += rng_.gaussian() * std::exp(p[offLogstd_ + k]);
        y[k] = static_cast<float>(v);
    }
}

EVO_INLINE void Evonet::updateAll(const uint8_t* active) {
    for (int n = 0; n < nnets_; ++n) {
        if (active && !active[n]) continue;
        const double* p = genotype_ + (hetero_ ? static_cast<long>(n) * nsingle_ : 0);
        float* x = input_ + static_cast<long>(n) * nin_;
        double* a = act_ + static_cast<long>(n) * nneur_;
        prepareInputs(x, a);
        switch (arch_) {
        case Arch::FeedForward: updateFeedForward(p, a); break;
        case Arch::Recurrent: updateRecurrent(p, a); break;
        case Arch::FullyRecurrent: updateFullyRecurrent(p, a); break;
        case Arch::Lstm: updateLstm(p, a, cell_.data() + static_cast<long>(n) * lstmPaddedUnits()); break;
        }
        writeActions(p, a, output_ + static_cast<long>(n) * nact_);
    }
}

void Evonet::updateAllPortable(const uint8_t* active) { updateAll(active); }

#if EVONET_HAVE_AVX2_BUILD
__attribute__((target("avx2"))) void Evonet::updateAllAvx2(const uint8_t* active) { updateAll(active); }
#else
void Evonet::updateAllAvx2(const uint8_t* active) { updateAll(active); }
#endif

void Evonet::updateNet() {
    if (!genotype_ || !input_ || !output_)
        throw std::logic_error("updateNet: genotype, input and output buffers must be registered");
    if (useAvx2_) updateAllAvx2(nullptr);
    else updateAllPortable(nullptr);
}

void Evonet::updateActive(const uint8_t* active) {
    if (!genotype_ || !input_ || !output_)
        throw std::logic_error("updateNet: genotype, input and output buffers must be registered");
    if (useAvx2_) updateAllAvx2(active);
    else updateAllPortable(active);
}

void Evonet::normphase(int phase) { normphase_ = phase == 1 ? 1 : 0; }

void Evonet::updateNormalizationVectors() {
    for (int i = 0; i < nin_; ++i) {
        mean_[i] = sum_[i] / count_;
        const double var = sumsq_[i] / count_ - mean_[i] * mean_[i];
        std_[i] = std::sqrt(var < 0.01 ? 0.01 : var);
    }
    if (normvec_)
        for (int i = 0; i < nin_; ++i) {
            normvec_[i] = mean_[i];
            normvec_[nin_ + i] = std_[i];
        }
}

void Evonet::setNormalizationVectors() {
    if (!normvec_) throw std::logic_error("setNormalizationVectors: no normalization buffer registered");
    for (int i = 0; i < nin_; ++i) {
        mean_[i] = normvec_[i];
        std_[i] = normvec_[nin_ + i];
    }
}

void Evonet::resetNormalizationVectors() {
    // Small priors keep the first std finite: sumsq = count = 0.01 gives var >= 0.01.
    for (int i = 0; i < nin_; ++i) {
        sum_[i] = 0.0;
        sumsq_[i] = 0.01;
        mean_[i] = 0.0;
        std_[i] = 1.0;
    }
    count_ = 0.01;
}

void Evonet::getNormalizationStats(double* sum, double* sumsq, double* count) const {
    for (int i = 0; i < nin_; ++i) {
        sum[i] = sum_[i];
        sumsq[i] = sumsq_[i];
    }
    *count = count_;
}

void Evonet::setNormalizationStats(const double* sum, const double* sumsq, double count) {
    for (int i = 0; i < nin_; ++i) {
        sum_[i] = sum[i];
        sumsq_[i] = sumsq[i];
    }
    count_ = count;
}

int Evonet::nnetworks() const { return nnets_; }
int Evonet::ninputs() const { return nin_; }
int Evonet::noutputs() const { return nact_; }
int Evonet::nneurons() const { return nneur_; }
int Evonet::nhiddens() const { return nhid_; }
int Evonet::noutputNeurons() const { return nout_; }
std::string Evonet::warnings() const { return warnings_; }

std::string Evonet::description() const {
    std::ostringstream d;
    d << "Network " << nin_ << "->";
    if (layers_.size() > 1)
        for (int m : layers_) d << m << "->";
    else if (nhid_ > 0)
        d << nhid_ << "->";
    d << nout_;
    static const char* archNames[] = {"feed-forward", "recurrent", "fully recurrent", "LSTM recurrent"};
    d << " " << archNames[static_cast<int>(arch_)];
    if (nnets_ > 1) d << " x" << nnets_ << (hetero_ ? " heterogeneous" : " homogeneous");
    d << (bias_ ? " with bias" : " without bias");
    if (arch_ != Arch::Lstm && nhid_ > 0) d << " hidden:" << activationName(actHid_);
    d << " output:" << activationName(actOut_);
    static const char* initNames[] = {"xavier", "normc", "uniform"};
    d << " init:" << initNames[wInit_];
    if (wInit_ == 2) d << " " << wrange_;
    if (normalize_) d << " input-normalization";
    if (clip_) d << " input-clip";
    if (randAct_ == 1) d << " output-noise " << randActR_;
    if (randAct_ == 2) d << " evolvable-output-noise";
    if (nbins_ > 1) d << " bins " << nbins_ << " [" << low_ << "," << high_ << "]";
    return d.str();
}

}  // namespace evo
