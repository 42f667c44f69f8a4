// Double-pole balancing on a cart (non-Markovian: the network sees positions only).
//
// The physics follows the classical Wieland equations as used by evorobotpy's ErDpole:
// two poles hinged on one cart, integrated with classical Runge-Kutta (two steps of
// 0.01 s per control step). As in the robot tasks, the description (`DpoleModel`: the
// constants of the system) is apart from one episode (`DpoleState`: the state, its
// random generator, done); `DpoleTask` holds the functions on an episode and `Dpole`
// pairs one episode with the caller's buffers.
#pragma once
#include <array>
#include <cstdint>

#include "evonet.h"
#include "rng.h"
#include "task_buffers.h"

namespace evo {

// Constants of the physical system and of the task (never change during a run).
struct DpoleModel {
    static constexpr double gravity = -9.8;        // sign convention of the equations
    static constexpr double cart_mass = 1.0;       // kg
    static constexpr double pole_mass[2] = {0.1, 0.05};     // kg
    static constexpr double pole_half_length[2] = {0.5, 0.25};  // m
    static constexpr double hinge_friction = 2e-6;
    // The reference defines a cart friction of 5e-4 but never uses it; neither do we.
    static constexpr double force_magnitude = 10.0; // N for action 1
    static constexpr double tau = 0.01;             // s per RK4 step
    static constexpr int rk4_steps_per_action = 2;

    static constexpr double track_limit = 2.4;      // m, |x| beyond it fails
    static constexpr double angle_limit = 0.628329; // rad (36 degrees)
    // Half-widths of the uniform initial-state distribution, in state order.
    static constexpr double init_range[6] = {1.944, 1.215, 0.10472, 0.135088, 0.10472, 0.135088};
    // Observation scaling: x / 4.8, theta / 0.52.
    static constexpr double x_scale = 4.8;
    static constexpr double angle_scale = 0.52;

    static constexpr int ninputs = 3;
    static constexpr int noutputs = 1;
    static constexpr int state_size = 6;
};

// One episode: the state, the random generator that draws the starts, done.
struct DpoleState {
    std::array<double, DpoleModel::state_size> x{};  // x, xd, th1, th1d, th2, th2d
    Rng rng;
    bool done = false;
};

// The task's functions on an episode; DpoleModel holds everything they read.
struct DpoleTask {
    static constexpr double kPixelsPerMetre = 50.0;
    // Records written by render(): 8 drawing records and the closing type-0 record.
    static constexpr int render_records = 9;  // 8 shapes and the end (the scale when room)

    // A start state from `rng` (6 uniform draws), as reset draws it.
    static void draw_start(Rng& rng, std::array<double, DpoleModel::state_size>& x);
    // Draws a new initial state and writes the first observation.
    static void reset(DpoleState& s, float* obs);
    // Reads the action, advances one control step, writes the observation. Returns 1
    // while balancing, 0 on the step that fails (which sets s.done).
    static double step(DpoleState& s, const float* act, float* obs);
    static void set_state(DpoleState& s, const std::array<double, DpoleModel::state_size>& x,
                          float* obs);
    static void observe(const DpoleState& s, float* obs);
    static bool render(const DpoleState& s, double* out, int capacity_doubles);
};

struct EpisodeResult;

// n episodes of one network in lock-step: the same numbers as n episodes one after the
// other (run_episode), with the starts drawn from `rng` in episode order. `nets` holds n
// networks sharing one parameter set, without action noise or normalisation (their
// outputs depend on their own episode only); its input and output buffers are set here.
// The physics of four episodes advances at once on the lanes of a v4d; the network of a
// finished episode is no longer updated. `last` and `last_done` receive the last
// episode's final state.
void run_dpole_lockstep(Evonet& nets, Rng& rng, int maxsteps, EpisodeResult* out,
                        std::array<double, DpoleModel::state_size>& last, bool& last_done);

// One episode with the caller's buffers: the task object of the Python module and of
// run_episode.
class Dpole {
public:
    using State = std::array<double, DpoleModel::state_size>;
    static constexpr int kInputs = DpoleModel::ninputs, kOutputs = DpoleModel::noutputs,
                         kRobots = 1;

    explicit Dpole(uint64_t seed = 0) { state_.rng.seed(seed); }

    void seed(uint64_t s) { state_.rng.seed(s); }
    TaskBuffers& buffers() { return buf_; }

    void reset() {
        DpoleTask::reset(state_, buf_.obs);
        *buf_.done = 0;
    }
    double step() {
        const double reward = DpoleTask::step(state_, buf_.act, buf_.obs);
        *buf_.done = state_.done ? 1 : 0;
        return reward;
    }
    bool done() const { return state_.done; }

    // Direct access to the state, for tests and for starting from chosen states.
    const State& state() const { return state_.x; }
    // Sets the state, clears done, writes observation and done flag (those registered).
    void set_state(const State& x) {
        state_.x = x;
        state_.done = false;
        if (buf_.obs) DpoleTask::observe(state_, buf_.obs);
        if (buf_.done) *buf_.done = 0;
    }
    // n = nets.nnetworks() episodes in lock-step (run_dpole_lockstep), the starts drawn
    // from this task's generator; afterwards the task holds the last episode's final
    // state and observation, as after n calls of run_episode (the action buffer is not
    // written: the networks write their own).
    void run_lockstep(Evonet& nets, int maxsteps, EpisodeResult* out) {
        run_dpole_lockstep(nets, state_.rng, maxsteps, out, state_.x, state_.done);
        if (buf_.obs) DpoleTask::observe(state_, buf_.obs);
        if (buf_.done) *buf_.done = state_.done ? 1 : 0;
    }
    int render_records_needed() const { return DpoleTask::render_records; }
    bool render(double* out, int capacity_doubles) const {
        return DpoleTask::render(state_, out, capacity_doubles);
    }

private:
    DpoleState state_;
    TaskBuffers buf_;
};

}  // namespace evo
