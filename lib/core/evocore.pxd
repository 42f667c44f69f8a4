# Cython declarations of the compiled core's network class:
#     from evocore cimport PyEvonet, Evonet
#     (<PyEvonet>policy_net).cnet.updateNet()
# The C++ code lives in the evocore extension alone, with hidden symbols: code that calls
# Evonet's C++ methods belongs in the core (a .pxi included by evocore.pyx), since another
# module would have to compile evonet.cpp again and hold a second copy of the class.
from libc.stdint cimport uint64_t
from libcpp cimport bool as cbool
from libcpp.string cimport string

from evonet_def cimport EvonetDef


cdef extern from "evonet.h" namespace "evo":
    cdef cppclass Evonet:
        Evonet(const EvonetDef& definition) except +
        Evonet(int nnetworks, int heterogeneous, int ninputs, int nhiddens, int noutputs,
               int nlayers, int nhiddens2, int bias, int netType, int actFunct, int outType,
               int wInit, int clip, int normalize, int randAct, double randActR,
               double wrange, int nbins, double low, double high) except +
        int computeParameters()
        void setGenotype(double* params)
        void setInput(float* obs)
        void setOutput(float* act)
        void setNeuronact(double* act)
        void setNormalization(double* vec)
        void seed(uint64_t s)
        void initWeights() except +
        void resetNet()
        void updateNet() except +
        void updateActive(const unsigned char* active) except + nogil
        cbool heterogeneous()
        cbool hasActionNoise()
        cbool normalizes()
        EvonetDef definition(int n)
        void normphase(int phase)
        void updateNormalizationVectors()
        void setNormalizationVectors() except +
        void resetNormalizationVectors()
        void getNormalizationStats(double* sum, double* sumsq, double* count)
        void setNormalizationStats(const double* sum, const double* sumsq, double count)
        int nnetworks()
        int ninputs()
        int noutputs()
        int nneurons()
        int nhiddens()
        int noutputNeurons()
        string description()
        string warnings()

cdef class PyEvonet:
    cdef Evonet* cnet
    # the registered NumPy arrays, kept alive while C++ points into them
    cdef object _genotype, _input, _output, _neuronact, _normalization
    cdef bint _ready      # genotype, input and output registered: updateNet may run
    cdef dict _definition
