# What the three Er task classes share (included by evocore.pyx): registering and
# checking the NumPy buffers, which are kept referenced here so they outlive their use by
# C++; the sizes, read from the C++ task by the subclass; the checks of run_episode.

cdef extern from "task_buffers.h" namespace "evo":
    cdef cppclass TaskBuffers:
        float* obs
        const float* act
        int32_t* done
        cbool ready()

cdef extern from "episode.h" namespace "evo":
    cdef cppclass EpisodeResult:
        double total_reward
        int steps
    EpisodeResult run_episode[T](Evonet&, T&, int) except + nogil
    void run_episodes[T](Evonet&, T&, int, int, EpisodeResult*) except + nogil

cdef extern from "records.h" namespace "evo::RecordWriter":
    int kRecordSize


cdef list _episode_list(vector[EpisodeResult]& results):
    return [(r.total_reward, r.steps) for r in results]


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
        self._buf.obs = <float*>cnp.PyArray_DATA(checked_buffer(
            obs, np.float32, self._ninputs * self._nrobots, False, "copyObs"))
        self._obs = obs

    def copyAct(self, act):
        """Register the action buffer: float32, noutputs * nrobots elements."""
        self._buf.act = <float*>cnp.PyArray_DATA(checked_buffer(
            act, np.float32, self._noutputs * self._nrobots, False, "copyAct"))
        self._act = act

    def copyDone(self, done):
        """Register the done flag: int32, 1 element."""
        self._buf.done = <int32_t*>cnp.PyArray_DATA(checked_buffer(done, np.int32, 1, False,
                                                                   "copyDone"))
        self._done = done

    def copyDobj(self, dobj):
        """Register the display buffer: float64, at least 10 doubles per drawn record."""
        self._dobj_ptr = <double*>cnp.PyArray_DATA(checked_buffer(
            dobj, np.float64, kRecordSize * self._records, True, "copyDobj"))
        self._dobj_len = dobj.size
        self._dobj = dobj

    def isDone(self):
        return bool(self._done_flag())

    def close(self):
        pass

    cdef int _done_flag(self):
        return 0

    cdef uint64_t _seed_value(self, s) except? 0:
        s = int(s)
        if s < 0:
            raise ValueError(f"seed must be a non-negative integer, got {s}")
        return <uint64_t>(s & 0xFFFFFFFFFFFFFFFF)

    cdef int _require_buffers(self) except -1:
        if not self._buf.ready():
            missing = [n for n, a in (("copyObs", self._obs), ("copyAct", self._act),
                                      ("copyDone", self._done)) if a is None]
            raise RuntimeError("register the task's buffers first: call " + ", ".join(missing))
        return 0

    cdef int _require_dobj(self) except -1:
        if self._dobj is None:
            raise RuntimeError("register a display buffer with copyDobj before render()")
        return 0

    cdef PyEvonet _episode_net(self, netobj, int maxsteps):
        """The network of a run_episode call, after checking it drives this task."""
        if not isinstance(netobj, PyEvonet):
            raise TypeError(f"run_episode expects a net.PyEvonet, got {type(netobj).__name__}")
        cdef PyEvonet pn = <PyEvonet>netobj
        if maxsteps < 0:
            raise ValueError(f"run_episode: maxsteps must be >= 0, got {maxsteps}")
        self._require_buffers()
        if pn.cnet.nnetworks() != self._nrobots or pn.cnet.ninputs() != self._ninputs \
                or pn.cnet.noutputs() != self._noutputs:
            raise ValueError(f"run_episode: this task needs {self._nrobots} network(s) with "
                             f"{self._ninputs} inputs and {self._noutputs} outputs, got "
                             f"{pn.cnet.nnetworks()} x {pn.cnet.ninputs()} -> {pn.cnet.noutputs()}")
        if not pn._ready:
            raise RuntimeError("run_episode: register the network's genotype, input and output "
                               "buffers first")
        if pn._input is not self._obs or pn._output is not self._act:
            raise ValueError("run_episode: the network must read this task's observation buffer "
                             "(copyInput) and write its action buffer (copyOutput)")
        return pn

    cdef int _episodes_count(self, int n) except -1:
        if n < 1:
            raise ValueError(f"run_episodes: the number of episodes must be >= 1, got {n}")
        return n

    cdef tuple _kept_alive(self, PyEvonet pn):
        """Every array C++ points into during an episode: while run_episode holds these,
        another thread may re-register a buffer without freeing one in use."""
        return (self._obs, self._act, self._done, pn._genotype, pn._input, pn._output,
                pn._neuronact, pn._normalization)
