# distutils: language = c++
"""evomujoco: compiled twins of Gymnasium's v5 Hopper, HalfCheetah, Walker2d, Ant and
Humanoid (locomotor.h), and the batch that plays many candidates' episodes in one call
(locomotor_batch.h).

Built only where the mujoco wheel's headers are at hand, and linked against its
libmujoco: import it through evorobotpy.mujoco_twin, which loads the installed library
first and says in one line what is missing. The networks of the batch are this module's
own Evonets (evonet.cpp is compiled in here too, with the same flags as in evocore):
only their definition (PyEvonet.definition()) and NumPy buffers come from Python.
"""
import numpy as np
cimport numpy as cnp
from libc.stdint cimport uint8_t, uint64_t
from libcpp cimport bool as cbool
from libcpp.string cimport string
from libcpp.vector cimport vector

from evonet_def cimport EvonetDef

cnp.import_array()

cdef extern from "mujoco/mujoco.h":
    ctypedef struct mjModel:
        int nq, nv, nu, nbody
    int mj_version()
    int mjVERSION_HEADER
    void mj_deleteModel(mjModel* m)


cdef extern from "locomotor.h" namespace "evo":
    cdef enum class Robot:
        Hopper, HalfCheetah, Walker2d, Ant, Humanoid
    cdef cppclass LocomotorOptions:
        int frame_skip
        double forward_reward_weight, ctrl_cost_weight, contact_cost_weight, healthy_reward
        cbool terminate_when_unhealthy
        double healthy_state_range[2]
        double healthy_z_range[2]
        double healthy_angle_range[2]
        double contact_force_range[2]
        double contact_cost_range[2]
        cbool exclude_current_positions, include_cinert, include_cvel, include_qfrc_actuator
        cbool include_cfrc_ext
        int main_body
    cdef cppclass StepOutcome:
        double reward
        cbool terminated, unstable
    cdef cppclass Locomotor:
        Locomotor(const mjModel* model, Robot robot, const LocomotorOptions& options) except +
        int nobs()
        int nq()
        int nv()
        int nu()
        void reset(const double* qpos, const double* qvel, double* obs)
        StepOutcome step(const float* action, double* obs)
    mjModel* load_model(const string& path) except +
    cdef cppclass QuietMujoco:
        QuietMujoco()

cdef extern from "locomotor_batch.h" namespace "evo":
    cdef cppclass LocomotorJob:
        const double* params
        uint64_t seed
        int ntrials
        const double* qpos
        const double* qvel
        const uint8_t* gather
    cdef cppclass LocomotorJobResult:
        double fitness
        long steps
        int unstable
        cbool gathered
        vector[double] sum, sumsq
        double count
    cdef cppclass LocomotorBatch:
        LocomotorBatch(const mjModel* model, Robot robot, const LocomotorOptions& options,
                       const EvonetDef& definition, int slots) except +
        int slots()
        int nparams()
        void run(const LocomotorJob* jobs, int njobs, int maxsteps, double* normvector,
                 LocomotorJobResult* results) except + nogil

ROBOTS = {"Hopper": Robot.Hopper, "HalfCheetah": Robot.HalfCheetah, "Walker2d": Robot.Walker2d,
          "Ant": Robot.Ant, "Humanoid": Robot.Humanoid}
BUILT_FOR = mjVERSION_HEADER   # the MuJoCo version whose headers this module was compiled with


def library_version():
    """The version of the libmujoco this module runs with (4.2.0 is 4002000)."""
    return mj_version()


cdef int _set_range(double* field, dict values, str name) except -1:
    """(low, high) of option `name` into field[0], field[1]; (0, 0) for a robot without it."""
    low, high = values.get(name, (0.0, 0.0))
    field[0], field[1] = low, high
    return 0


cdef LocomotorOptions _options(dict values) except *:
    cdef LocomotorOptions o
    o.frame_skip = values["frame_skip"]
    o.forward_reward_weight = values["forward_reward_weight"]
    o.ctrl_cost_weight = values["ctrl_cost_weight"]
    o.contact_cost_weight = values.get("contact_cost_weight", 0.0)
    o.healthy_reward = values.get("healthy_reward", 0.0)
    o.terminate_when_unhealthy = values.get("terminate_when_unhealthy", False)
    _set_range(&o.healthy_state_range[0], values, "healthy_state_range")
    _set_range(&o.healthy_z_range[0], values, "healthy_z_range")
    _set_range(&o.healthy_angle_range[0], values, "healthy_angle_range")
    _set_range(&o.contact_force_range[0], values, "contact_force_range")
    _set_range(&o.contact_cost_range[0], values, "contact_cost_range")
    o.exclude_current_positions = values["exclude_current_positions_from_observation"]
    o.include_cinert = values.get("include_cinert_in_observation", True)
    o.include_cvel = values.get("include_cvel_in_observation", True)
    o.include_qfrc_actuator = values.get("include_qfrc_actuator_in_observation", True)
    o.include_cfrc_ext = values.get("include_cfrc_ext_in_observation", True)
    o.main_body = values.get("main_body", 1)
    return o


cdef cnp.ndarray _rows(values, int width, dtype, str what):
    """`values` as a C-contiguous (n, width) array of `dtype`: ValueError otherwise."""
    array = np.asarray(values)
    if array.dtype != dtype or array.ndim != 2 or array.shape[1] != width or not array.flags.c_contiguous:
        raise ValueError(f"{what}: expected a C-contiguous {np.dtype(dtype).name} array of "
                         f"{width} columns, got {array.dtype} {array.shape}")
    return array


cdef class LocomotorTwin:
    """LocomotorTwin(robot, xml_path, options): the twin of Gymnasium's `robot`-v5 (a key
    of ROBOTS) built from the model file Gymnasium loads and its keyword options (a dict
    of every option of the robot, evorobotpy.mujoco_tasks). reset/step play one robot step
    by step (the tests hold them against Gymnasium); run_jobs plays many candidates'
    episodes in one call."""
    cdef mjModel* model
    cdef Locomotor* robot
    cdef LocomotorBatch* batch
    cdef LocomotorOptions opts
    cdef Robot kind
    cdef dict batch_key
    cdef readonly str name
    cdef cnp.ndarray _obs

    def __cinit__(self, str robot, str xml_path, dict options):
        if robot not in ROBOTS:
            raise ValueError(f"LocomotorTwin: no twin of {robot!r} (there are: {', '.join(ROBOTS)})")
        self.kind = ROBOTS[robot]
        self.opts = _options(options)
        if self.opts.frame_skip < 1:
            raise ValueError("LocomotorTwin: frame_skip must be >= 1")
        self.model = load_model(xml_path.encode())
        self.robot = new Locomotor(self.model, self.kind, self.opts)
        self.name = robot
        self._obs = np.zeros(self.robot.nobs(), dtype=np.float64)

    def __dealloc__(self):
        del self.batch
        del self.robot
        if self.model != NULL:
            mj_deleteModel(self.model)

    @property
    def nobs(self):
        return self.robot.nobs()

    @property
    def nq(self):
        return self.robot.nq()

    @property
    def nv(self):
        return self.robot.nv()

    @property
    def nu(self):
        return self.robot.nu()

    def reset(self, qpos, qvel):
        """Starts from (qpos, qvel) as Gymnasium's reset does; returns the observation."""
        cdef double[::1] q = np.ascontiguousarray(qpos, dtype=np.float64).reshape(-1)
        cdef double[::1] v = np.ascontiguousarray(qvel, dtype=np.float64).reshape(-1)
        if q.shape[0] != self.robot.nq() or v.shape[0] != self.robot.nv():
            raise ValueError(f"reset: expected {self.robot.nq()} positions and {self.robot.nv()} "
                             f"velocities, got {q.shape[0]} and {v.shape[0]}")
        cdef double[::1] o = self._obs
        self.robot.reset(&q[0], &v[0], &o[0])
        return self._obs.copy()

    def step(self, action):
        """One env step with `action` (float32, as es.py's network gives it): (observation,
        reward, terminated, unstable)."""
        cdef float[::1] a = np.ascontiguousarray(action, dtype=np.float32).reshape(-1)
        if a.shape[0] != self.robot.nu():
            raise ValueError(f"step: expected {self.robot.nu()} actions, got {a.shape[0]}")
        cdef double[::1] o = self._obs
        cdef StepOutcome r
        cdef QuietMujoco* quiet = new QuietMujoco()
        r = self.robot.step(&a[0], &o[0])
        del quiet
        return self._obs.copy(), r.reward, bool(r.terminated), bool(r.unstable)

    def run_jobs(self, dict definition, int slots, params, seeds, ntrials, qpos, qvel, gather,
                 int maxsteps, normvector=None):
        """Plays njobs jobs with `slots` slots: row j of `params` (float64, njobs x nparams)
        is job j's network, seeds[j] its noise seed, ntrials[j] its episodes, whose start
        states are the next rows of qpos and qvel (float64, in job order) and whose gather
        flags are the next entries of `gather` (uint8). `definition`: the network
        (PyEvonet.definition() of one network); `normvector` its means and stds.
        Returns (fitness, steps, unstable episodes, [(sum, sumsq, count) or None])."""
        cdef EvonetDef d = definition
        if d.nnetworks != 1 or d.heterogeneous != 0:
            raise ValueError("run_jobs: the definition must be of one network")
        key = dict(definition, slots=slots)
        if self.batch == NULL or key != self.batch_key:
            del self.batch
            self.batch = NULL
            self.batch = new LocomotorBatch(self.model, self.kind, self.opts, d, slots)
            self.batch_key = key
        seeds = np.ascontiguousarray(seeds, dtype=np.uint64).reshape(-1)
        counts = np.ascontiguousarray(ntrials, dtype=np.int64).reshape(-1)
        cdef int njobs = counts.shape[0]
        cdef long episodes = int(counts.sum()) if njobs else 0
        if njobs == 0:
            return np.zeros(0), np.zeros(0, dtype=np.int64), np.zeros(0, dtype=np.int64), []
        if seeds.shape[0] != njobs or (counts < 1).any():
            raise ValueError("run_jobs: one seed and at least one episode per job")
        cdef cnp.ndarray p = _rows(params, self.batch.nparams(), np.float64, "run_jobs params")
        if p.shape[0] != njobs:
            raise ValueError(f"run_jobs: {njobs} jobs but {p.shape[0]} parameter rows")
        cdef cnp.ndarray q = _rows(qpos, self.robot.nq(), np.float64, "run_jobs qpos")
        cdef cnp.ndarray v = _rows(qvel, self.robot.nv(), np.float64, "run_jobs qvel")
        cdef cnp.ndarray g = np.ascontiguousarray(gather, dtype=np.uint8).reshape(-1)
        if q.shape[0] != episodes or v.shape[0] != episodes or g.shape[0] != episodes:
            raise ValueError(f"run_jobs: {episodes} episodes but {q.shape[0]} qpos, {v.shape[0]} "
                             f"qvel and {g.shape[0]} gather rows")
        cdef cnp.ndarray norm = None
        cdef double* norm_ptr = NULL
        if d.normalize:
            if normvector is None:
                raise ValueError("run_jobs: a normalising network needs its normvector")
            norm = np.ascontiguousarray(normvector, dtype=np.float64).reshape(-1).copy()
            if norm.shape[0] != 2 * d.ninputs:
                raise ValueError(f"run_jobs: normvector of {norm.shape[0]} values, expected {2 * d.ninputs}")
            norm_ptr = <double*>cnp.PyArray_DATA(norm)
        cdef vector[LocomotorJob] jobs = vector[LocomotorJob](njobs)
        cdef vector[LocomotorJobResult] results = vector[LocomotorJobResult](njobs)
        cdef long first = 0
        cdef int j
        cdef int nparams = p.shape[1]
        cdef double* pp = <double*>cnp.PyArray_DATA(p)
        cdef double* qp = <double*>cnp.PyArray_DATA(q)
        cdef double* vp = <double*>cnp.PyArray_DATA(v)
        cdef uint8_t* gp = <uint8_t*>cnp.PyArray_DATA(g)
        for j in range(njobs):
            jobs[j].params = pp + <long>j * nparams
            jobs[j].seed = seeds[j]
            jobs[j].ntrials = counts[j]
            jobs[j].qpos = qp + first * self.robot.nq()
            jobs[j].qvel = vp + first * self.robot.nv()
            jobs[j].gather = gp + first
            first += counts[j]
        with nogil:
            self.batch.run(jobs.data(), njobs, maxsteps, norm_ptr, results.data())
        fitness = np.array([results[j].fitness for j in range(njobs)], dtype=np.float64)
        steps = np.array([results[j].steps for j in range(njobs)], dtype=np.int64)
        unstable = np.array([results[j].unstable for j in range(njobs)], dtype=np.int64)
        stats = [(np.array(results[j].sum), np.array(results[j].sumsq), results[j].count)
                 if results[j].gathered else None for j in range(njobs)]
        return fitness, steps, unstable, stats
