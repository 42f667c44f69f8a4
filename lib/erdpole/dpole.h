// Double-pole balancing on a cart (non-Markovian: the network sees positions only).
//
// The physics follows the classical Wieland equations as used by evorobotpy's ErDpole:
// two poles hinged on one cart, integrated with classical Runge-Kutta (two steps of
// 0.01 s per control step). `DpoleModel` holds the constants of the system, `Dpole`
// holds one episode's state, its own random generator and views of the caller's
// buffers; nothing is shared between instances.
#pragma once
#include <array>
#include <cstdint>
#include <random>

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

class Dpole {
public:
    using State = std::array<double, DpoleModel::state_size>;  // x, xd, th1, th1d, th2, th2d

    // Records written by render(): 8 drawing records and the closing type-0 record.
    static constexpr int render_records = 9;
    static constexpr int record_size = 10;

    explicit Dpole(uint64_t seed = 0) : rng_(seed) {}

    void seed(uint64_t s) { rng_.seed(s); }

    // Caller-owned buffers (sizes are checked by the wrapper): observation 3 floats,
    // action 1 float, done 1 int32.
    void setObservationBuffer(float* obs) { obs_ = obs; }
    void setActionBuffer(const float* act) { act_ = act; }
    void setDoneBuffer(int32_t* done) { done_buf_ = done; }
    bool buffersReady() const { return obs_ && act_ && done_buf_; }

    // Draws a new initial state and writes the first observation; done = 0.
    void reset();
    // Reads the action, advances one control step, writes observation and done.
    // Returns 1 while balancing, 0 on the step that fails.
    double step();
    bool done() const { return done_; }

    // Direct access to the state, for tests and for starting from chosen states.
    const State& state() const { return state_; }
    void setState(const State& s);

    // Fills `out` (at least render_records * record_size doubles) with drawing records.
    void render(double* out) const;

private:
    static void derivatives(const State& s, double force, State& ds);
    static void rk4(State& s, double force);
    bool failed() const;
    void writeObservation() const;
    double uniform(double half_range);

    std::mt19937_64 rng_;
    State state_{};
    bool done_ = false;
    float* obs_ = nullptr;
    const float* act_ = nullptr;
    int32_t* done_buf_ = nullptr;
};

}  // namespace evo
