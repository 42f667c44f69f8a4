// Evonet: one or more neural-network policies of identical topology, updated step by step.
// The task modules and the guide's code call its public methods; the private layout may change.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "rng.h"

namespace evo {

// A network described by named fields, in the manner of Box2D's definitions: set the
// fields that differ from the defaults, then construct Evonet(def). The fields are the
// reference constructor's 20 arguments; the defaults are those of an experiment's
// [POLICY] section (a feed-forward tanh network of 50 hidden units, no biases), except
// ninputs and noutputs, which have none and must be set (>= 1).
struct EvonetDef {
    int nnetworks = 1;       // networks updated together (one per robot)
    int heterogeneous = 0;   // 1: every network has its own parameters
    int ninputs = 0;         // per network
    int nhiddens = 50;       // per network, all hidden layers together
    int noutputs = 0;        // actions per network
    int nlayers = 1;         // hidden layers (feed-forward only)
    int nhiddens2 = 0;       // ignored, as in the reference
    int bias = 0;            // 1: hidden and output units have biases
    int netType = 0;         // 0 feed-forward, 1 recurrent, 2 fully recurrent, 3 LSTM
    int actFunct = 2;        // hidden: 0 copy, 1 logistic, 2 tanh, 3 linear, 4 binary
    int outType = 2;         // outputs, the same codes
    int wInit = 0;           // 0 Xavier, 1 normalised rows, 2 uniform(-wrange, wrange)
    int clip = 0;            // 1: clip inputs to [-5, 5]
    int normalize = 0;       // 1: normalise inputs by running statistics
    int randAct = 0;         // action noise: 0 none, 1 Gaussian * randActR, 2 evolvable std
    double randActR = 0.01;
    double wrange = 1.0;
    int nbins = 1;           // output neurons per action (argmax decoding when > 1)
    double low = -1.0;       // action range (linear outputs are not clipped to it)
    double high = 1.0;
};

class Evonet {
public:
    explicit Evonet(const EvonetDef& def);
    // Same 20 arguments, same order and meaning as the reference PyEvonet constructor.
    Evonet(int nnetworks, int heterogeneous, int ninputs, int nhiddens, int noutputs,
           int nlayers, int nhiddens2, int bias, int netType, int actFunct, int outType,
           int wInit, int clip, int normalize, int randAct, double randActR, double wrange,
           int nbins, double low, double high);
    // Not copyable: the object holds pointers into its own storage and caller buffers.
    Evonet(const Evonet&) = delete;
    Evonet& operator=(const Evonet&) = delete;

    int computeParameters() const;

    // Buffers owned by the caller (NumPy arrays); sizes are checked by the wrapper.
    void setGenotype(double* params);      // nparams
    void setInput(float* obs);             // ninputs * nnetworks
    void setOutput(float* act);            // noutputs * nnetworks
    void setNeuronact(double* act);        // (ninputs + nhiddens + noutputs*nbins) * nnetworks
    void setNormalization(double* vec);    // 2 * ninputs

    void seed(uint64_t s);
    void initWeights();
    void resetNet();
    void updateNet();
    // updateNet for the networks n with active[n] != 0 only (nnetworks flags); the others
    // keep their state and outputs. Episodes in lock-step mask the finished ones with it.
    void updateActive(const uint8_t* active);
    // the definition's fields that lock-step episodes need to know (after the range fixes)
    bool heterogeneous() const { return hetero_ != 0; }
    bool hasActionNoise() const { return randAct_ != 0; }
    bool normalizes() const { return normalize_ != 0; }
    // whether the step runs its AVX2 build (code that runs beside it may choose alike)
    bool usesAvx2() const { return useAvx2_; }
    // n networks like this one's (of one network) sharing its parameters
    EvonetDef definition(int n) const {
        EvonetDef d = def_;
        d.nnetworks = n;
        d.heterogeneous = 0;
        return d;
    }

    void normphase(int phase);
    void updateNormalizationVectors();
    void setNormalizationVectors();
    void resetNormalizationVectors();
    // Raw running statistics (per input: sum, sum of squares; one shared count), so a
    // checkpoint can save and restore them exactly.
    void getNormalizationStats(double* sum, double* sumsq, double* count) const;
    void setNormalizationStats(const double* sum, const double* sumsq, double count);

    // sizes, for the wrapper's buffer checks
    int nnetworks() const;
    int ninputs() const;         // per network
    int noutputs() const;        // actions per network
    int nneurons() const;        // per network: ninputs + nhiddens + noutputs*nbins

    // Extra read-only accessors (not in the original interface).
    int nhiddens() const;        // per network, all hidden layers together
    int noutputNeurons() const;  // per network: noutputs * nbins
    // One line such as "Network 4->10->2 fully recurrent with bias hidden:tanh output:linear
    // init:xavier"; the wrapper prints it, as the reference did on construction.
    std::string description() const;
    // Range fixes applied to the constructor arguments, one per line (empty if none).
    std::string warnings() const;

private:
    // Which update routine runs; the parameter layout follows from it (see evonet.cpp).
    enum class Arch { FeedForward, Recurrent, FullyRecurrent, Lstm };

    // configuration after the range fixes
    int nnets_, hetero_, nin_, nhid_, nact_, nbins_, nout_, nneur_;
    int bias_, actHid_, actOut_, outType_, wInit_, clip_, normalize_, randAct_;
    Arch arch_;
    double randActR_, wrange_, low_, high_;
    std::vector<int> layers_;        // FF hidden layer sizes (one entry per layer, may be empty)
    std::string warnings_;
    EvonetDef def_;                  // as given to the constructor

    // parameter layout of one network (offsets into its slice of the genotype)
    int nsingle_;                    // parameters of one network
    // A weight block: `rows` rows of `rowLen` contiguous weights (receiver-major). For the
    // LSTM block a row is one gate of one receiver, so rows = 4 * nhid.
    struct Block {
        int offset, rows, rowLen;
        double xavierStd;            // winit 0 standard deviation
    };
    std::vector<Block> blocks_;      // in genotype order (doc/evonet.md, parameter layout)
    int offLogstd_;                  // first log-std (randAct 2)

    // buffers registered by the caller
    double* genotype_ = nullptr;
    float* input_ = nullptr;
    float* output_ = nullptr;
    double* act_ = nullptr;          // registered neuronact buffer, or ownAct_ until one is given
    double* normvec_ = nullptr;
    std::vector<double> ownAct_;
    std::vector<double> cell_;       // LSTM cell states, nhid per network padded to 4
    std::vector<double> net_;        // scratch net inputs of one network

    // observation normalisation (shared by all networks)
    int normphase_ = 0;
    double count_;
    std::vector<double> sum_, sumsq_, mean_, std_;

    Rng rng_;                        // initial weights and action noise

    // The step is compiled twice from the same source (evonet.cpp): a portable build and,
    // on x86-64, one for AVX2 machines, chosen at construction; both give identical bits.
    bool useAvx2_ = false;
    void updateAll(const uint8_t* active);
    int lstmPaddedUnits() const { return (nhid_ + 3) / 4 * 4; }
    void updateAllPortable(const uint8_t* active);
    void updateAllAvx2(const uint8_t* active);

    void buildLayout();
    void prepareInputs(float* x, double* a);
    void updateFeedForward(const double* p, double* a);
    void updateRecurrent(const double* p, double* a);
    void updateFullyRecurrent(const double* p, double* a);
    void updateLstm(const double* p, double* a, double* cell);
    void writeActions(const double* p, const double* a, float* y);
};

}  // namespace evo
