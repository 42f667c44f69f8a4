# distutils: language = c++
"""ErDpole: balance two poles of different lengths on a cart (non-Markovian).

Observation (3 float32): cart position / 4.8, pole angles / 0.52 (no velocities).
Action (1 float32): force = 10 N * action, clipped to [-1, 1].
Start: each of x, x', th1, th1', th2, th2' uniform in (-r, r), r = 1.944, 1.215,
0.10472, 0.135088, 0.10472, 0.135088.
Reward 1 per control step (0.02 s) while |x| <= 2.4 m and both |th| <= 0.628329 rad;
the step that leaves these bounds returns 0 and sets done.

Physics: cart 1 kg; poles 0.1 kg / half-length 0.5 m and 0.05 kg / 0.25 m; hinge
friction 2e-6; classical RK4, two steps of 0.01 s per control step. Differences from
the reference: actions are clipped, the generator is std::mt19937_64 seeded with 0 until
seed(), and a NaN state counts as failure.

Each PyErProblem owns its state, random generator and buffers; instances are independent,
and run_episode releases the GIL, so tasks can be evaluated in parallel threads.
"""
from libc.stdint cimport int32_t, uint64_t
from libcpp cimport bool as cbool
import numpy as np
cimport numpy as cnp

from net cimport Evonet, PyEvonet
from taskbuffers cimport checked_buffer


cdef extern from "dpole.h" namespace "evo":
    cdef cppclass Dpole:
        Dpole(uint64_t seed)
        void seed(uint64_t s)
        void setObservationBuffer(float* obs)
        void setActionBuffer(const float* act)
        void setDoneBuffer(int32_t* done)
        cbool buffersReady()
        void reset()
        double step()
        cbool done()
        void render(double* out)

cdef extern from "sincos.h" namespace "evo":
    void sinCos(double x, double& s, double& c)

cdef extern from "episode.h" namespace "evo":
    cdef struct EpisodeResult:
        double total_reward
        int steps
    EpisodeResult run_episode[T](Evonet& net, T& task, int maxsteps) except + nogil

cdef extern from "dpole.h" namespace "evo::Dpole":
    int render_records
    int record_size

cdef extern from *:
    """
    static void dpole_set_state(evo::Dpole* p, const double* v) {
        evo::Dpole::State s;
        for (int j = 0; j < 6; ++j) s[j] = v[j];
        p->setState(s);
    }
    static void dpole_get_state(const evo::Dpole* p, double* out) {
        for (int j = 0; j < 6; ++j) out[j] = p->state()[j];
    }
    """
    void dpole_set_state(Dpole* p, const double* v)
    void dpole_get_state(const Dpole* p, double* out)


def _sin_cos(double x):
    """(sin x, cos x) as the task's derivatives compute them (exposed for the tests)."""
    cdef double s, c
    sinCos(x, s, c)
    return s, c


cnp.import_array()

NINPUTS = 3
NOUTPUTS = 1
NROBOTS = 1
RENDER_DOUBLES = render_records * record_size


cdef class PyErProblem:
    """The double-pole task. Register float32 observation (3) and action (1) buffers and an
    int32 done flag (1) with copyObs/copyAct/copyDone, then reset() and step(), or run a
    whole episode with run_episode(net, maxsteps). render() writes 10-double drawing
    records (track, end stops, cart, wheels, poles; pixels, 50 px/m, centre x = 200 px;
    colours RGB in [0, 1]) into the copyDobj buffer, closed by a type-0 record."""
    cdef Dpole* task
    # references to the arrays handed to C++, so they outlive their registration
    cdef object obs_arr, act_arr, done_arr, dobj_arr
    cdef float[::1] obs_view
    cdef float[::1] act_view
    cdef int32_t[::1] done_view
    cdef double[::1] dobj_view

    def __cinit__(self):
        self.task = new Dpole(0)

    def __dealloc__(self):
        del self.task

    # sizes (per robot; this task has a single robot)
    @property
    def ninputs(self):
        return NINPUTS

    @property
    def noutputs(self):
        return NOUTPUTS

    @property
    def nrobots(self):
        return NROBOTS

    @property
    def low(self):
        return -1.0

    @property
    def high(self):
        return 1.0

    def seed(self, s):
        """Seeds this task's own generator (it starts seeded with 0)."""
        s = int(s)
        if s < 0:
            raise ValueError(f"seed must be a non-negative integer, got {s}")
        self.task.seed(<uint64_t>(s & 0xFFFFFFFFFFFFFFFF))

    def copyObs(self, obs):
        """Registers the float32 observation buffer (ninputs * nrobots = 3 elements)."""
        arr = checked_buffer(obs, np.float32, NINPUTS * NROBOTS, False, "copyObs")
        self.obs_view = arr.reshape(-1)
        self.obs_arr = arr
        self.task.setObservationBuffer(&self.obs_view[0])

    def copyAct(self, act):
        """Registers the float32 action buffer (noutputs * nrobots = 1 element)."""
        arr = checked_buffer(act, np.float32, NOUTPUTS * NROBOTS, False, "copyAct")
        self.act_view = arr.reshape(-1)
        self.act_arr = arr
        self.task.setActionBuffer(&self.act_view[0])

    def copyDone(self, done):
        """Registers the int32 done flag (1 element)."""
        arr = checked_buffer(done, np.int32, 1, False, "copyDone")
        self.done_view = arr.reshape(-1)
        self.done_arr = arr
        self.task.setDoneBuffer(&self.done_view[0])

    def copyDobj(self, dobj):
        """Registers the float64 display buffer (at least 90 doubles: 9 records of 10)."""
        arr = checked_buffer(dobj, np.float64, RENDER_DOUBLES, True, "copyDobj")
        self.dobj_view = arr.reshape(-1)
        self.dobj_arr = arr
        # render() writes through the view; nothing to register in C++

    cdef check_buffers(self):
        if not self.task.buffersReady():
            missing = [name for name, a in (("copyObs", self.obs_arr), ("copyAct", self.act_arr),
                                            ("copyDone", self.done_arr)) if a is None]
            raise RuntimeError("ErDpole: register the buffers first: " + ", ".join(missing))

    def reset(self):
        """New initial state; writes the first observation and clears done."""
        self.check_buffers()
        self.task.reset()

    def step(self):
        """Applies the action, advances 0.02 s, writes observation and done; returns the reward."""
        self.check_buffers()
        return self.task.step()

    def isDone(self):
        return bool(self.task.done())

    def render(self):
        """Writes the drawing records of the current state into the copyDobj buffer."""
        if self.dobj_arr is None:
            raise RuntimeError("ErDpole.render: register a display buffer with copyDobj first")
        self.task.render(&self.dobj_view[0])

    def close(self):
        pass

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
        """A whole episode in compiled code: reset(), the network's resetNet(), then up to
        `maxsteps` times updateNet() and step(), stopping when done. The network must be
        registered on this task's observation (input) and action (output) buffers.
        Returns (total_reward, steps), the same numbers as the per-step Python loop."""
        if not isinstance(netobj, PyEvonet):
            raise TypeError(f"run_episode: expected a net.PyEvonet, got {type(netobj).__name__}")
        if maxsteps < 0:
            raise ValueError(f"run_episode: maxsteps must be >= 0, got {maxsteps}")
        self.check_buffers()
        cdef PyEvonet net = <PyEvonet>netobj
        if (net.cnet.nnetworks(), net.cnet.ninputs(), net.cnet.noutputs()) != (NROBOTS, NINPUTS, NOUTPUTS):
            raise ValueError(f"run_episode: ErDpole needs {NROBOTS} network with {NINPUTS} inputs and "
                             f"{NOUTPUTS} output, got {net.cnet.nnetworks()} x "
                             f"{net.cnet.ninputs()} -> {net.cnet.noutputs()}")
        if not net._ready:
            raise RuntimeError("run_episode: register the network's genotype, input and output first")
        if (cnp.PyArray_DATA(<cnp.ndarray>net._input) != <void*>&self.obs_view[0]
                or cnp.PyArray_DATA(<cnp.ndarray>net._output) != <void*>&self.act_view[0]):
            raise ValueError("run_episode: the network must read this task's observation buffer "
                             "(copyInput) and write its action buffer (copyOutput)")
        cdef EpisodeResult result
        # The loop runs without the GIL (other threads may evaluate other tasks); these
        # references keep every array C++ points into alive even if another thread
        # re-registers a buffer meanwhile.
        keep_alive = (self.obs_arr, self.act_arr, self.done_arr, net._genotype, net._input,
                      net._output, net._neuronact, net._normalization)
        with nogil:
            result = run_episode[Dpole](net.cnet[0], self.task[0], maxsteps)
        del keep_alive
        return result.total_reward, result.steps
