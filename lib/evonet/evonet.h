// Evonet: one or more neural-network policies of identical topology, updated step by step.
// PUBLIC INTERFACE FIXED (other modules compile against it); private members are free.
#pragma once
#include <cstdint>
#include <random>
#include <vector>

namespace evo {

class Evonet {
public:
    // Same 20 arguments, same order and meaning as the reference PyEvonet constructor.
    Evonet(int nnetworks, int heterogeneous, int ninputs, int nhiddens, int noutputs,
           int nlayers, int nhiddens2, int bias, int netType, int actFunct, int outType,
           int wInit, int clip, int normalize, int randAct, double randActR, double wrange,
           int nbins, double low, double high);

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

private:
    // implementation's choice
};

}  // namespace evo
