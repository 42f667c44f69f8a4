# The network definition (evo::EvonetDef, evonet.h), declared once for the Cython modules
# that build networks: the core (evocore.pxd) and the MuJoCo twins (evomujoco.pyx). Only
# an extern declaration: cimporting it imports no module at run time.
cdef extern from "evonet.h" namespace "evo":
    # a plain struct to Cython, so it converts to and from a dict of its fields
    ctypedef struct EvonetDef:
        int nnetworks, heterogeneous, ninputs, nhiddens, noutputs, nlayers, nhiddens2, bias
        int netType, actFunct, outType, wInit, clip, normalize, randAct
        double randActR, wrange
        int nbins
        double low, high
