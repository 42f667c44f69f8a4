# ErPredpreyProblem, the ErPredprey task class of the compiled core (evocore.pyx includes
# this file; the module ErPredprey re-exports it as PyErProblem, with PREDPREY_OPTIONS as
# TASK_OPTIONS). `PyErProblem(maxsteps=1000)` follows the reference task API; the episode
# length is the `maxsteps` attribute (set it from the experiment's [POLICY] maxsteps).

cdef extern from "erpredprey.h" namespace "evo":
    cdef cppclass ErPredpreyState:
        vector[Robot] robots
    cdef cppclass ErPredprey:
        ErPredprey(int)
        RobotTaskOptions& options()
        ErPredpreyState& state()
        void seed(uint64_t)
        TaskBuffers& buffers()
        int steps()
        void set_steps(int)
        void reset()
        double step()
        cbool done()
        int time()
        int render_records_needed()
        cbool render(double*, int)
        void observe()
        void restart()

cdef extern from "erpredprey.h":
    int kPredpreyInputs "evo::ErPredprey::kInputs"
    int kPredpreyOutputs "evo::ErPredprey::kOutputs"
    int kPredpreyRobots "evo::ErPredprey::kRobots"


# ErPredprey's [TASK] options are those of every robot task; each is an attribute of
# PyErProblem.
PREDPREY_OPTIONS = dict(ROBOT_TASK_OPTIONS)


cdef class ErPredpreyProblem(_RobotTaskBase):
    """One independent predator-prey task. Its reset is deterministic (no randomness).
    Its TASK_OPTIONS are attributes."""
    cdef ErPredprey* task

    cdef RobotTaskOptions* _options(self) noexcept:
        return &self.task.options()

    def __cinit__(self, maxsteps=1000):
        self.task = new ErPredprey(1000)
        self._buf = &self.task.buffers()
        self._ninputs, self._noutputs, self._nrobots = kPredpreyInputs, kPredpreyOutputs, kPredpreyRobots
        self._records = self.task.render_records_needed()

    def __init__(self, maxsteps=1000):
        self.maxsteps = maxsteps

    def __dealloc__(self):
        del self.task

    @property
    def maxsteps(self):
        """Episode length in steps (the time input and the reward are relative to it)."""
        return self.task.steps()

    @maxsteps.setter
    def maxsteps(self, value):
        if int(value) != value or value < 1:
            raise ValueError(f"maxsteps must be a positive integer, got {value!r}")
        self.task.set_steps(int(value))

    @property
    def steps(self):
        """Same as maxsteps (the reference's name)."""
        return self.task.steps()

    @steps.setter
    def steps(self, value):
        self.maxsteps = value

    cdef int _done_flag(self):
        return self.task.done()

    def seed(self, s):
        """Accepted for API compatibility; the task uses no random numbers."""
        self.task.seed(self._seed_value(s))

    def reset(self):
        self._require_buffers()
        self.task.reset()

    def step(self):
        """Moves predator then prey; returns 1 - t/maxsteps on a catch, else 0. Done is
        set by a catch only: the caller stops the episode at maxsteps."""
        self._require_buffers()
        return self.task.step()

    def run_episode(self, netobj, int maxsteps):
        """A whole episode in C++, without the GIL: reset, resetNet, then up to maxsteps
        of updateNet and step until done. The same numbers as the per-step Python loop,
        to the last bit. Returns (total_reward, steps)."""
        cdef PyEvonet pn = self._episode_net(netobj, maxsteps)
        keep_alive = self._kept_alive(pn)
        cdef EpisodeResult r
        with nogil:
            r = run_episode[ErPredprey](pn.cnet[0], self.task[0], maxsteps)
        del keep_alive
        return r.total_reward, r.steps

    def run_episodes(self, netobj, int n, int maxsteps):
        """n episodes one after the other in one call without the GIL, as n calls of
        run_episode would run them: a list of (total_reward, steps)."""
        cdef PyEvonet pn = self._episode_net(netobj, maxsteps)
        cdef vector[EpisodeResult] results = vector[EpisodeResult](self._episodes_count(n))
        keep_alive = self._kept_alive(pn)
        with nogil:
            run_episodes[ErPredprey](pn.cnet[0], self.task[0], n, maxsteps, results.data())
        del keep_alive
        return _episode_list(results)

    def render(self):
        """Fills the display buffer (0.12 px per mm)."""
        self._require_dobj()
        self.task.render(self._dobj_ptr, self._dobj_len)

    @property
    def time(self):
        return self.task.time()

    def pose(self, int i):
        if i not in (0, 1):
            raise IndexError(f"robot index must be 0 or 1, got {i}")
        cdef Robot* r = &self.task.state().robots[i]
        return (r.x, r.y, r.theta)

    def set_state(self, predator=None, prey=None):
        """Start the episode from a chosen state instead of the fixed one: after reset(),
        place the predator (robot 0) and the prey (robot 1) at (x, y, theta) (mm, rad),
        either or both; the observations are rewritten and done cleared. The episode goes
        on with step() (its time keeps counting from reset)."""
        self._require_buffers()
        for i, pose in enumerate((predator, prey)):
            if pose is not None:
                x, y, theta = (float(v) for v in pose)
                self.task.state().robots[i].place(x, y, theta)
        self.task.restart()

    def set_pose(self, int i, double x, double y, double theta):
        """Place robot i by hand and rewrite the observations (set_state)."""
        if i not in (0, 1):
            raise IndexError(f"robot index must be 0 or 1, got {i}")
        self.set_state(**{("predator", "prey")[i]: (x, y, theta)})
