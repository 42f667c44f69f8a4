# The part of PyErProblem both Er robot tasks share: registering and checking the
# NumPy buffers (which are kept referenced here so they outlive their use by C++) and
# the sizes. Included by ErDiscrim.pyx and ErPredprey.pyx after robotenv_decl.pxi.

from net cimport PyEvonet, Evonet

cdef extern from "episode.h" namespace "evo":
    cdef cppclass EpisodeResult:
        double total_reward
        int steps
    EpisodeResult run_episode[T](Evonet&, T&, int) except +


cdef class _ErProblemBase:
    cdef TaskBuffers* _buf
    cdef int _ninputs, _noutputs, _nrobots, _records
    cdef object _obs, _act, _done, _dobj
    cdef double* _dobj_ptr
    cdef int _dobj_len

    @property
    def ninputs(self):
        """Observations per robot."""
        return self._ninputs

    @property
    def noutputs(self):
        """Actions per robot."""
        return self._noutputs

    @property
    def nrobots(self):
        return self._nrobots

    @property
    def low(self):
        return -1.0

    @property
    def high(self):
        return 1.0

    def copyObs(self, obs):
        """Register the observation buffer: float32, ninputs * nrobots elements."""
        self._buf.obs = <float*>_checked_data(obs, np.float32, self._ninputs * self._nrobots,
                                              "observation buffer")
        self._obs = obs

    def copyAct(self, act):
        """Register the action buffer: float32, noutputs * nrobots elements."""
        self._buf.act = <float*>_checked_data(act, np.float32, self._noutputs * self._nrobots,
                                              "action buffer")
        self._act = act

    def copyDone(self, done):
        """Register the done flag: int32, 1 element."""
        self._buf.done = <int*>_checked_data(done, np.int32, 1, "done buffer")
        self._done = done

    def copyDobj(self, dobj):
        """Register the display buffer: float64, at least 10 doubles per drawn record."""
        self._dobj_ptr = <double*>_checked_data(dobj, np.float64, 10 * self._records,
                                                "display buffer", True)
        self._dobj_len = dobj.size
        self._dobj = dobj

    def isDone(self):
        return bool(self._done_flag())

    def close(self):
        pass

    cdef int _done_flag(self):
        return 0

    cdef int _require_buffers(self) except -1:
        if not self._buf.ready():
            missing = [n for n, a in (("copyObs", self._obs), ("copyAct", self._act),
                                      ("copyDone", self._done)) if a is None]
            raise RuntimeError("register the task's buffers first: call " + ", ".join(missing))
        return 0

    cdef Evonet* _episode_net(self, netobj, int maxsteps) except NULL:
        """The network of a run_episode call, after checking it drives this task."""
        if not isinstance(netobj, PyEvonet):
            raise TypeError(f"run_episode expects a net.PyEvonet, got {type(netobj).__name__}")
        cdef PyEvonet pn = <PyEvonet>netobj
        if maxsteps < 0:
            raise ValueError(f"maxsteps must be >= 0, got {maxsteps}")
        self._require_buffers()
        if not pn._ready:
            raise RuntimeError("the network needs its genotype, input and output buffers first")
        if pn._input is not self._obs or pn._output is not self._act:
            raise ValueError("the network must read this task's observation buffer and write its "
                             "action buffer (register the same arrays with copyInput/copyOutput)")
        if pn.cnet.nnetworks() != self._nrobots or pn.cnet.ninputs() != self._ninputs \
                or pn.cnet.noutputs() != self._noutputs:
            raise ValueError(f"network sizes {pn.cnet.nnetworks()} x ({pn.cnet.ninputs()} in, "
                             f"{pn.cnet.noutputs()} out) do not match the task's {self._nrobots} x "
                             f"({self._ninputs}, {self._noutputs})")
        return pn.cnet

    cdef int _require_dobj(self) except -1:
        if self._dobj is None:
            raise RuntimeError("register a display buffer with copyDobj before render()")
        return 0
