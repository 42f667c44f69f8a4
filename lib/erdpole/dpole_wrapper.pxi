# ErDpoleProblem, the double-pole task class of the compiled core (evocore.pyx includes
# this file; the module ErDpole re-exports it as PyErProblem, with the task's description
# as its docstring).

cdef extern from "dpole.h" namespace "evo":
    cdef cppclass Dpole:
        Dpole(uint64_t seed)
        void seed(uint64_t s)
        TaskBuffers& buffers()
        void reset()
        double step()
        cbool done()
        int render_records_needed()
        cbool render(double* out, int capacity_doubles)
        void run_lockstep(Evonet& nets, int maxsteps, EpisodeResult* out) except + nogil

cdef extern from "dpole.h":
    int kDpoleInputs "evo::Dpole::kInputs"
    int kDpoleOutputs "evo::Dpole::kOutputs"
    int kDpoleRobots "evo::Dpole::kRobots"
    int kDpoleRecords "evo::DpoleTask::render_records"

cdef extern from "sincos.h" namespace "evo":
    void sinCos(double x, double& s, double& c)

cdef extern from *:
    """
    static void dpole_set_state(evo::Dpole* p, const double* v) {
        evo::Dpole::State s;
        for (int j = 0; j < 6; ++j) s[j] = v[j];
        p->set_state(s);
    }
    static void dpole_get_state(const evo::Dpole* p, double* out) {
        for (int j = 0; j < 6; ++j) out[j] = p->state()[j];
    }
    """
    void dpole_set_state(Dpole* p, const double* v)
    void dpole_get_state(const Dpole* p, double* out)


DPOLE_NINPUTS, DPOLE_NOUTPUTS, DPOLE_NROBOTS = kDpoleInputs, kDpoleOutputs, kDpoleRobots
DPOLE_RENDER_DOUBLES = kDpoleRecords * kRecordSize


def _dpole_sin_cos(double x):
    """(sin x, cos x) as the task's derivatives compute them (exposed for the tests)."""
    cdef double s, c
    sinCos(x, s, c)
    return s, c


cdef class ErDpoleProblem(_ErProblemBase):
    """The double-pole task. Register float32 observation (3) and action (1) buffers and an
    int32 done flag (1) with copyObs/copyAct/copyDone, then reset() and step(), or run a
    whole episode with run_episode(net, maxsteps). render() writes 10-double drawing
    records (track, end stops, cart, wheels, poles; pixels, 50 px/m, centre x = 200 px;
    colours RGB in [0, 1]) into the copyDobj buffer, then, when the buffer has room, a
    type-6 scale record (0.05 px/mm, labelled in metres), closed by a type-0 record."""
    cdef Dpole* task
    cdef Evonet* _lockstep_nets         # networks for lock-step episodes, built on first use
    cdef object _lockstep_owner         # the PyEvonet they copy
    cdef int _lockstep_n

    def __cinit__(self):
        self.task = new Dpole(0)
        self._buf = &self.task.buffers()
        self._ninputs, self._noutputs, self._nrobots = kDpoleInputs, kDpoleOutputs, kDpoleRobots
        self._records = self.task.render_records_needed()

    def __dealloc__(self):
        del self.task
        del self._lockstep_nets

    cdef int _done_flag(self):
        return self.task.done()

    def seed(self, s):
        """Seeds this task's own generator (it starts seeded with 0)."""
        self.task.seed(self._seed_value(s))

    def reset(self):
        """New initial state; writes the first observation and clears done."""
        self._require_buffers()
        self.task.reset()

    def step(self):
        """Applies the action, advances 0.02 s, writes observation and done; returns the reward."""
        self._require_buffers()
        return self.task.step()

    def render(self):
        """Writes the drawing records of the current state into the copyDobj buffer."""
        self._require_dobj()
        self.task.render(self._dobj_ptr, self._dobj_len)

    def get_state(self):
        """The state [x, x', th1, th1', th2, th2'] as a float64 array (a copy)."""
        out = np.empty(6, dtype=np.float64)
        cdef double[::1] v = out
        dpole_get_state(self.task, &v[0])
        return out

    def set_state(self, state):
        """Sets the state [x, x', th1, th1', th2, th2']; clears done and writes the observation."""
        cdef double[::1] v = np.ascontiguousarray(state, dtype=np.float64).reshape(-1)
        if v.shape[0] != 6:
            raise ValueError(f"set_state: expected 6 values, got {v.shape[0]}")
        dpole_set_state(self.task, &v[0])

    def run_episode(self, netobj, int maxsteps):
        """A whole episode in compiled code, without the GIL: reset(), the network's
        resetNet(), then up to `maxsteps` times updateNet() and step(), stopping when done.
        The network must be registered on this task's observation (input) and action
        (output) buffers. Returns (total_reward, steps), the same numbers as the per-step
        Python loop."""
        cdef PyEvonet pn = self._episode_net(netobj, maxsteps)
        keep_alive = self._kept_alive(pn)
        cdef EpisodeResult r
        with nogil:
            r = run_episode[Dpole](pn.cnet[0], self.task[0], maxsteps)
        del keep_alive
        return r.total_reward, r.steps

    def run_episodes(self, netobj, int n, int maxsteps):
        """n episodes of one network in one call, without the GIL: a list of (total_reward,
        steps), the numbers of n calls of run_episode. When the network cannot make the
        episodes depend on one another (one network, no action noise, no normalisation),
        they advance in lock-step (run_dpole_lockstep): four episodes' physics at once,
        each on its own copy of the network's state, the finished ones masked."""
        cdef PyEvonet pn = self._episode_net(netobj, maxsteps)
        cdef vector[EpisodeResult] results = vector[EpisodeResult](self._episodes_count(n))
        keep_alive = self._kept_alive(pn)
        if pn.cnet.nnetworks() != 1 or pn.cnet.hasActionNoise() or pn.cnet.normalizes():
            with nogil:
                run_episodes[Dpole](pn.cnet[0], self.task[0], n, maxsteps, results.data())
        else:
            nets = self._lockstep(pn, n)
            with nogil:
                self.task.run_lockstep(nets[0], maxsteps, results.data())
        del keep_alive
        return _episode_list(results)

    cdef Evonet* _lockstep(self, PyEvonet pn, int n) except NULL:
        """n networks like pn's, reading pn's parameters (they change in place between calls)."""
        if self._lockstep_nets == NULL or self._lockstep_owner is not pn or self._lockstep_n != n:
            del self._lockstep_nets
            self._lockstep_nets = NULL
            self._lockstep_nets = new Evonet(pn.cnet.definition(n))
            self._lockstep_owner, self._lockstep_n = pn, n
        self._lockstep_nets.setGenotype(<double*>cnp.PyArray_DATA(<cnp.ndarray>pn._genotype))
        return self._lockstep_nets
