# ClassicTwinTask, the compiled twins of Gymnasium's CartPole-v1, Acrobot-v1,
# Pendulum-v1 and MountainCarContinuous-v0 (evocore.pyx includes this file; see
# classic_control.h).
# evorobotpy.classic_twins decides when a Gymnasium environment may be run by its twin.
from libcpp.string cimport string

cdef extern from "classic_control.h" namespace "evo":
    cdef cppclass ClassicTask:
        TaskBuffers buf
        int ninputs()
        int noutputs()
        int nstate()
        double* state()
        void clear_done()
        double step()
        cbool done()
        EpisodeResult run(Evonet& net, const double* state, const float* obs, int maxsteps) except + nogil
    ClassicTask* make_classic_twin(const string& name)

CLASSIC_TWINS = ("CartPole-v1", "Acrobot-v1", "Pendulum-v1", "MountainCarContinuous-v0")


cdef class ClassicTwinTask(_ErProblemBase):
    """ClassicTwinTask(name): the compiled twin of Gymnasium's `name` (one of
    CLASSIC_TWINS) with its default constants. Register float32 observation and action
    buffers and an int32 done flag with copyObs/copyAct/copyDone, then either step from
    a state (set_state, step, get_state: one Gymnasium step each, for the tests) or run a
    whole episode with run_episode from the state and observation Gymnasium's reset gave."""
    cdef ClassicTask* task
    cdef readonly str name

    def __cinit__(self, str name):
        self.task = make_classic_twin(name.encode())
        if self.task == NULL:
            raise ValueError(f"ClassicTwinTask: no compiled twin of {name!r} "
                             f"(there are: {', '.join(CLASSIC_TWINS)})")
        self.name = name
        self._buf = &self.task.buf
        self._ninputs, self._noutputs, self._nrobots = self.task.ninputs(), self.task.noutputs(), 1
        self._records = 0

    def __dealloc__(self):
        del self.task

    cdef int _done_flag(self):
        return self.task.done()

    @property
    def nstate(self):
        """Length of the state (Gymnasium's env.unwrapped.state)."""
        return self.task.nstate()

    def get_state(self):
        """The state as a float64 array (a copy)."""
        cdef double* s = self.task.state()
        return np.array([s[j] for j in range(self.task.nstate())], dtype=np.float64)

    def set_state(self, state):
        """Sets the state (Gymnasium's order) and clears done; the observation is untouched."""
        cdef double[::1] v = self._checked_state(state, "set_state")
        cdef double* s = self.task.state()
        for j in range(self.task.nstate()):
            s[j] = v[j]
        self.task.clear_done()

    def step(self):
        """One step with the registered action; writes the observation and done; returns
        the reward."""
        self._require_buffers()
        return self.task.step()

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
        with nogil:
            r = self.task.run(pn.cnet[0], &v[0], &o[0], maxsteps)
        del keep_alive
        return r.total_reward, r.steps, self.get_state()

    cdef double[::1] _checked_state(self, state, str what):
        cdef double[::1] v = np.ascontiguousarray(state, dtype=np.float64).reshape(-1)
        if v.shape[0] != self.task.nstate():
            raise ValueError(f"{what}: {self.name} has a state of {self.task.nstate()} values, "
                             f"got {v.shape[0]}")
        return v
