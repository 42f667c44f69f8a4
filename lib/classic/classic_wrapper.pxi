# ClassicTwinTask, the compiled twins of Gymnasium's Acrobot-v1 and Pendulum-v1
# (evocore.pyx includes this file; see classic_control.h). evorobotpy.classic_twins
# decides when a Gymnasium environment may be run by its twin.

cdef extern from "classic_control.h" namespace "evo":
    cdef cppclass Acrobot:
        double s[4]
        cbool terminated
    cdef cppclass Pendulum:
        double s[2]
        cbool terminated
    cdef cppclass ClassicTwin[E]:
        E env
        TaskBuffers& buffers()
        void start(const double* state, const float* obs)
        void reset()
        double step()
        cbool done()

cdef extern from "classic_control.h":
    int kAcrobotInputs "evo::Acrobot::ninputs"
    int kAcrobotOutputs "evo::Acrobot::noutputs"
    int kPendulumInputs "evo::Pendulum::ninputs"
    int kPendulumOutputs "evo::Pendulum::noutputs"

CLASSIC_TWINS = ("Acrobot-v1", "Pendulum-v1")


cdef class ClassicTwinTask(_ErProblemBase):
    """ClassicTwinTask(name): the compiled twin of Gymnasium's `name` (one of
    CLASSIC_TWINS) with its default constants. Register float32 observation and action
    buffers and an int32 done flag with copyObs/copyAct/copyDone, then either step from
    a state (set_state, step, get_state: one Gymnasium step each, for the tests) or run a
    whole episode with run_episode from the state and observation Gymnasium's reset gave."""
    cdef ClassicTwin[Acrobot]* acrobot
    cdef ClassicTwin[Pendulum]* pendulum
    cdef int _nstate
    cdef readonly str name

    def __cinit__(self, str name):
        if name == "Acrobot-v1":
            self.acrobot = new ClassicTwin[Acrobot]()
            self._buf = &self.acrobot.buffers()
            self._ninputs, self._noutputs, self._nstate = kAcrobotInputs, kAcrobotOutputs, 4
        elif name == "Pendulum-v1":
            self.pendulum = new ClassicTwin[Pendulum]()
            self._buf = &self.pendulum.buffers()
            self._ninputs, self._noutputs, self._nstate = kPendulumInputs, kPendulumOutputs, 2
        else:
            raise ValueError(f"ClassicTwinTask: no compiled twin of {name!r} "
                             f"(there are: {', '.join(CLASSIC_TWINS)})")
        self.name = name
        self._nrobots, self._records = 1, 0

    def __dealloc__(self):
        del self.acrobot
        del self.pendulum

    cdef double* _state(self):
        return &self.acrobot.env.s[0] if self.acrobot != NULL else &self.pendulum.env.s[0]

    cdef int _done_flag(self):
        return self.acrobot.done() if self.acrobot != NULL else self.pendulum.done()

    @property
    def nstate(self):
        """Length of the state (Gymnasium's env.unwrapped.state)."""
        return self._nstate

    def get_state(self):
        """The state as a float64 array (a copy)."""
        cdef double* s = self._state()
        return np.array([s[j] for j in range(self._nstate)], dtype=np.float64)

    def set_state(self, state):
        """Sets the state (Gymnasium's order) and clears done; the observation is untouched."""
        cdef double[::1] v = self._checked_state(state, "set_state")
        cdef double* s = self._state()
        for j in range(self._nstate):
            s[j] = v[j]
        if self.acrobot != NULL:
            self.acrobot.env.terminated = False

    def step(self):
        """One step with the registered action; writes the observation and done; returns
        the reward."""
        self._require_buffers()
        return self.acrobot.step() if self.acrobot != NULL else self.pendulum.step()

    def run_episode(self, netobj, state, first_obs, int maxsteps):
        """A whole episode in C++ without the GIL, from `state` and `first_obs` (what
        Gymnasium's reset drew and returned): the network's resetNet(), then up to
        `maxsteps` times updateNet() and step(), stopping on termination. Returns
        (total_reward, steps, final state), the numbers of Gymnasium's step in a Python loop."""
        cdef PyEvonet pn = self._episode_net(netobj, maxsteps)
        cdef double[::1] v = self._checked_state(state, "run_episode")
        cdef float[::1] o = np.ascontiguousarray(first_obs, dtype=np.float32).reshape(-1)
        if o.shape[0] != self._ninputs:
            raise ValueError(f"run_episode: expected an observation of {self._ninputs} values, "
                             f"got {o.shape[0]}")
        keep_alive = self._kept_alive(pn)
        cdef EpisodeResult r
        if self.acrobot != NULL:
            self.acrobot.start(&v[0], &o[0])
            with nogil:
                r = run_episode[ClassicTwin[Acrobot]](pn.cnet[0], self.acrobot[0], maxsteps)
        else:
            self.pendulum.start(&v[0], &o[0])
            with nogil:
                r = run_episode[ClassicTwin[Pendulum]](pn.cnet[0], self.pendulum[0], maxsteps)
        del keep_alive
        return r.total_reward, r.steps, self.get_state()

    cdef double[::1] _checked_state(self, state, str what):
        cdef double[::1] v = np.ascontiguousarray(state, dtype=np.float64).reshape(-1)
        if v.shape[0] != self._nstate:
            raise ValueError(f"{what}: {self.name} has a state of {self._nstate} values, "
                             f"got {v.shape[0]}")
        return v
