// Compiled twins of four Gymnasium classic-control environments, CartPole-v1,
// Acrobot-v1, Pendulum-v1 and MountainCarContinuous-v0, for es.py's episodes that
// nothing watches: the network and the physics advance in one C++ loop instead of a
// Python call per step.
//
// A twin must give Gymnasium's numbers to the last bit, so each expression below is
// evaluated in the order and precision that Gymnasium's NumPy code uses:
// - float64 throughout, except Pendulum's torque, which NumPy keeps in float32 (the
//   action buffer's type) wherever it meets a Python constant, and MountainCarContinuous,
//   whose types change from step to step (see numpy_scalar below);
// - x**2 on a NumPy scalar calls the C library's pow (powf in float32), which does not
//   always round like x*x; the compiler would turn pow(x, 2) into x*x, so the calls go
//   through pointers it cannot see through (numpy.square, in CartPole, is x*x);
// - the constants are Gymnasium's defaults (the Python side uses a twin only when the
//   environment has them) and their products are folded as Python folds them.
// The episode's start comes from Gymnasium's own reset (its generator), handed in.
// tests/test_classic_twins.py compares steps and whole episodes with Gymnasium's.
#pragma once
#include <cmath>
#include <string>

#include "episode.h"
#include "task_buffers.h"

namespace evo {

namespace libm {
// volatile: the compiler may not fold these into multiplications
inline double (*volatile pow)(double, double) = ::pow;
inline float (*volatile powf)(float, float) = ::powf;
inline double sq(double x) { return pow(x, 2.0); }
inline float sqf(float x) { return powf(x, 2.0f); }
}  // namespace libm

// What every twin holds besides its state: whether the episode has ended. A twin whose
// numbers depend on having just been reset says so in its own start_episode().
struct TwinEnv {
    bool terminated = false;
    void start_episode() {}
};

// numpy.argmax: the first NaN, else the first of the largest
inline int argmax(const float* out, int n) {
    int best = 0;
    for (int i = 0; i < n; ++i) {
        if (std::isnan(out[i])) return i;
        if (out[i] > out[best]) best = i;
    }
    return best;
}

// CartPole-v1: push the cart left or right (the larger of the two outputs, the first on
// a tie) with 10 N; Euler steps of 0.02 s; +1 a step until the pole leans beyond 12
// degrees or the cart leaves [-2.4, 2.4].
struct CartPole : TwinEnv {
    static constexpr int ninputs = 4, noutputs = 2;
    static constexpr double gravity = 9.8, masscart = 1.0, masspole = 0.1;
    static constexpr double total_mass = masspole + masscart;
    static constexpr double length = 0.5;   // half the pole's length
    static constexpr double polemass_length = masspole * length;
    static constexpr double force_mag = 10.0, tau = 0.02;
    static constexpr double theta_threshold = 12 * 2 * M_PI / 360, x_threshold = 2.4;

    double s[4] = {0, 0, 0, 0};   // x, x_dot, theta, theta_dot

    void write_obs(float* obs) const {
        for (int j = 0; j < 4; ++j) obs[j] = static_cast<float>(s[j]);
    }

    double step(const float* act, float* obs) {
        const double force = argmax(act, noutputs) == 1 ? force_mag : -force_mag;
        const double x = s[0], x_dot = s[1], theta = s[2], theta_dot = s[3];
        const double costheta = std::cos(theta), sintheta = std::sin(theta);
        const double temp = (force + polemass_length * (theta_dot * theta_dot) * sintheta) / total_mass;
        const double thetaacc = (gravity * sintheta - costheta * temp)
            / (length * (4.0 / 3.0 - masspole * (costheta * costheta) / total_mass));
        const double xacc = temp - polemass_length * thetaacc * costheta / total_mass;
        s[0] = x + tau * x_dot;
        s[1] = x_dot + tau * xacc;
        s[2] = theta + tau * theta_dot;
        s[3] = theta_dot + tau * thetaacc;
        terminated = s[0] < -x_threshold || s[0] > x_threshold || s[2] < -theta_threshold
                     || s[2] > theta_threshold;
        write_obs(obs);
        return 1.0;   // the step that ends the episode scores too
    }
};

// Acrobot-v1: two links, torque -1, 0 or +1 at the middle joint (the largest of the three
// outputs, the first one on a tie), RK4 over 0.2 s, -1 per step until the tip rises
// above the base by one link length.
struct Acrobot : TwinEnv {
    static constexpr int ninputs = 6, noutputs = 3;
    static constexpr double pi = M_PI;
    static constexpr double max_vel1 = 4 * pi, max_vel2 = 9 * pi;
    static constexpr double dt = 0.2;

    double s[4] = {0, 0, 0, 0};   // theta1, theta2, dtheta1, dtheta2

    // d/dt of (theta1, theta2, dtheta1, dtheta2) under torque a (Sutton and Barto's book
    // equations; unit masses and lengths, centres of mass at 0.5, inertia 1, g 9.8)
    static void derivatives(const double* y, double a, double* dy) {
        const double theta1 = y[0], theta2 = y[1], dtheta1 = y[2], dtheta2 = y[3];
        const double c2 = std::cos(theta2), s2 = std::sin(theta2);
        const double d1 = ((0.25 + (1.25 + 1.0 * c2)) + 1.0) + 1.0;
        const double d2 = (0.25 + 0.5 * c2) + 1.0;
        const double phi2 = 4.9 * std::cos((theta1 + theta2) - pi / 2.0);
        const double phi1 = (((-0.5 * libm::sq(dtheta2)) * s2 - ((1.0 * dtheta2) * dtheta1) * s2)
                             + (1.5 * 9.8) * std::cos(theta1 - pi / 2)) + phi2;
        const double ddtheta2 = (((a + d2 / d1 * phi1) - (0.5 * libm::sq(dtheta1)) * s2) - phi2)
                                / (1.25 - libm::sq(d2) / d1);
        const double ddtheta1 = -(d2 * ddtheta2 + phi1) / d1;
        dy[0] = dtheta1;
        dy[1] = dtheta2;
        dy[2] = ddtheta1;
        dy[3] = ddtheta2;
    }

    static double wrap(double x, double lo, double hi) {
        const double range = hi - lo;
        while (x > hi) x = x - range;
        while (x < lo) x = x + range;
        return x;
    }

    // Python's min(max(x, lo), hi): a NaN stays NaN
    static double bound(double x, double lo, double hi) {
        double r = x;
        if (lo > r) r = lo;
        if (hi < r) r = hi;
        return r;
    }

    void write_obs(float* obs) const {
        obs[0] = static_cast<float>(std::cos(s[0]));
        obs[1] = static_cast<float>(std::sin(s[0]));
        obs[2] = static_cast<float>(std::cos(s[1]));
        obs[3] = static_cast<float>(std::sin(s[1]));
        obs[4] = static_cast<float>(s[2]);
        obs[5] = static_cast<float>(s[3]);
    }

    double step(const float* act, float* obs) {
        const double torque = argmax(act, noutputs) - 1.0;
        const double h = dt, h2 = h / 2.0, h6 = h / 6.0;   // one RK4 step over [0, dt]
        double k1[4], k2[4], k3[4], k4[4], y[4];
        derivatives(s, torque, k1);
        for (int j = 0; j < 4; ++j) y[j] = s[j] + h2 * k1[j];
        derivatives(y, torque, k2);
        for (int j = 0; j < 4; ++j) y[j] = s[j] + h2 * k2[j];
        derivatives(y, torque, k3);
        for (int j = 0; j < 4; ++j) y[j] = s[j] + h * k3[j];
        derivatives(y, torque, k4);
        double next[4];
        for (int j = 0; j < 4; ++j) next[j] = s[j] + h6 * (((k1[j] + 2 * k2[j]) + 2 * k3[j]) + k4[j]);
        s[0] = wrap(next[0], -pi, pi);
        s[1] = wrap(next[1], -pi, pi);
        s[2] = bound(next[2], -max_vel1, max_vel1);
        s[3] = bound(next[3], -max_vel2, max_vel2);
        terminated = -std::cos(s[0]) - std::cos(s[1] + s[0]) > 1.0;
        write_obs(obs);
        return terminated ? 0.0 : -1.0;
    }
};

// Pendulum-v1: swing a pendulum up with a torque clipped to [-2, 2]; each step costs
// angle^2 + 0.1 speed^2 + 0.001 torque^2 (the angle from upright in [-pi, pi)), g 10,
// unit mass and length, speed clipped to [-8, 8], 0.05 s per step, never terminates.
struct Pendulum : TwinEnv {
    static constexpr int ninputs = 3, noutputs = 1;
    static constexpr double pi = M_PI;
    static constexpr double dt = 0.05;
    static constexpr float max_torque = 2.0f;
    static constexpr double max_speed = 8;

    double s[2] = {0, 0};   // theta, dtheta

    // NumPy's % on floats: the sign of the divisor
    static double remainder(double a, double b) {
        double mod = std::fmod(a, b);
        if (mod != 0) {
            if ((b < 0) != (mod < 0)) mod += b;
        } else {
            mod = std::copysign(0.0, b);
        }
        return mod;
    }

    static double angle_normalize(double x) { return remainder(x + pi, 2 * pi) - pi; }

    // numpy.clip: a NaN stays NaN
    template <class T>
    static T clip(T x, T lo, T hi) { return std::isnan(x) ? x : std::min(std::max(x, lo), hi); }

    void write_obs(float* obs) const {
        obs[0] = static_cast<float>(std::cos(s[0]));
        obs[1] = static_cast<float>(std::sin(s[0]));
        obs[2] = static_cast<float>(s[1]);
    }

    double step(const float* act, float* obs) {
        const double th = s[0], thdot = s[1];
        const float u = clip(act[0], -max_torque, max_torque);
        const double costs = (libm::sq(angle_normalize(th)) + 0.1 * libm::sq(thdot))
                             + static_cast<double>(0.001f * libm::sqf(u));
        double newthdot = thdot + ((15.0 * std::sin(th)) + static_cast<double>(3.0f * u)) * dt;
        newthdot = clip(newthdot, -max_speed, max_speed);
        s[0] = th + newthdot * dt;
        s[1] = newthdot;
        write_obs(obs);
        return -costs;
    }
};

// Python and NumPy scalars as NumPy 2 combines them: an operation with a numpy.float64
// is done in float64; one between a numpy.float32 and a Python float (or int) is done in
// float32, the Python number rounded to float32 first; two Python floats give a Python
// float. Comparisons follow the same rule. Gymnasium's MountainCarContinuous computes
// with such a mix, and which types meet depends on the step, so the twin carries each
// value with its type.
namespace numpy_scalar {
enum class Kind { python, f32, f64 };
struct Scalar {
    double v;   // a float32 value is held exactly
    Kind kind;
};
inline Scalar py(double v) { return {v, Kind::python}; }
inline Kind promote(Kind a, Kind b) {
    if (a == Kind::f64 || b == Kind::f64) return Kind::f64;
    if (a == Kind::f32 || b == Kind::f32) return Kind::f32;
    return Kind::python;
}
template <class Op>
Scalar apply(Scalar a, Scalar b, Op op) {
    const Kind kind = promote(a.kind, b.kind);
    if (kind == Kind::f32) return {op(static_cast<float>(a.v), static_cast<float>(b.v)), kind};
    return {op(a.v, b.v), kind};
}
template <class Compare>
bool compare(Scalar a, Scalar b, Compare cmp) {
    if (promote(a.kind, b.kind) == Kind::f32) return cmp(static_cast<float>(a.v), static_cast<float>(b.v));
    return cmp(a.v, b.v);
}
inline Scalar add(Scalar a, Scalar b) { return apply(a, b, [](auto x, auto y) { return x + y; }); }
inline Scalar sub(Scalar a, Scalar b) { return apply(a, b, [](auto x, auto y) { return x - y; }); }
inline Scalar mul(Scalar a, Scalar b) { return apply(a, b, [](auto x, auto y) { return x * y; }); }
inline bool gt(Scalar a, Scalar b) { return compare(a, b, [](auto x, auto y) { return x > y; }); }
inline bool lt(Scalar a, Scalar b) { return compare(a, b, [](auto x, auto y) { return x < y; }); }
inline bool ge(Scalar a, Scalar b) { return compare(a, b, [](auto x, auto y) { return x >= y; }); }
inline bool eq(Scalar a, Scalar b) { return compare(a, b, [](auto x, auto y) { return x == y; }); }
}  // namespace numpy_scalar

// MountainCarContinuous-v0: a car in a valley pushes with a force in [-1, 1] (x 0.0015
// against gravity's 0.0025 cos(3 x)); speed within [-0.07, 0.07], position within
// [-1.2, 0.6] (stopped at the left wall); done on reaching x 0.45; each step costs
// 0.1 a^2 of the unclipped action, and reaching the flag gives 100.
// The state Gymnasium's reset draws is a float64 array, the one its steps leave is
// float32: the first step of an episode computes in other types than the next ones.
struct MountainCarContinuous : TwinEnv {
    static constexpr int ninputs = 2, noutputs = 1;
    static constexpr double min_action = -1.0, max_action = 1.0;
    static constexpr double min_position = -1.2, max_position = 0.6, max_speed = 0.07;
    static constexpr double goal_position = 0.45, goal_velocity = 0, power = 0.0015;

    double s[2] = {0, 0};   // position, velocity
    bool from_reset = false;   // s is what reset drew (float64), not what a step left (float32)

    void start_episode() { from_reset = true; }

    double step(const float* act, float* obs) {
        using namespace numpy_scalar;
        const Kind held = from_reset ? Kind::f64 : Kind::f32;
        Scalar position{s[0], held}, velocity{s[1], held};
        const Scalar action{act[0], Kind::f32};
        Scalar force = action;   // Python's min(max(action, -1.0), 1.0)
        if (gt(py(min_action), force)) force = py(min_action);
        if (lt(py(max_action), force)) force = py(max_action);

        const Scalar gravity = mul(py(0.0025), py(std::cos(mul(py(3), position).v)));
        velocity = add(velocity, sub(mul(force, py(power)), gravity));
        if (gt(velocity, py(max_speed))) velocity = py(max_speed);
        if (lt(velocity, py(-max_speed))) velocity = py(-max_speed);
        position = add(position, velocity);
        if (gt(position, py(max_position))) position = py(max_position);
        if (lt(position, py(min_position))) position = py(min_position);
        if (eq(position, py(min_position)) && lt(velocity, py(0))) velocity = py(0);

        terminated = ge(position, py(goal_position)) && ge(velocity, py(goal_velocity));
        const double reward = (terminated ? 100.0 : 0.0) - libm::sq(act[0]) * 0.1;
        // the new state is float32 (Gymnasium's array); GCC 12's SLP vectorizer drops the
        // rounding if the doubles are rounded where they are stored, so round them first
        const float next[2] = {static_cast<float>(position.v), static_cast<float>(velocity.v)};
        for (int j = 0; j < 2; ++j) {
            s[j] = next[j];
            obs[j] = next[j];
        }
        from_reset = false;
        return reward;
    }
};

// What the Python wrapper holds of any twin: one step from a state (for the tests), or a
// whole episode with a network from the state and first observation of Gymnasium's reset
// (which draws the state with its generator and may compute that observation in float32).
struct ClassicTask {
    TaskBuffers buf;
    virtual ~ClassicTask() = default;
    virtual int ninputs() const = 0;
    virtual int noutputs() const = 0;
    virtual int nstate() const = 0;
    virtual double* state() = 0;
    virtual void clear_done() = 0;
    virtual double step() = 0;
    virtual bool done() const = 0;
    virtual EpisodeResult run(Evonet& net, const double* state, const float* obs, int maxsteps) = 0;
};

// A twin as a task of episode.h's run_episode: reset() goes back to the start.
template <class Env>
struct ClassicTwin final : ClassicTask {
    static constexpr int state_size = sizeof(Env::s) / sizeof(double);
    Env env;
    double start_state[state_size] = {};
    float start_obs[Env::ninputs] = {};

    int ninputs() const override { return Env::ninputs; }
    int noutputs() const override { return Env::noutputs; }
    int nstate() const override { return state_size; }
    double* state() override { return env.s; }
    void clear_done() override { env.terminated = false; }
    bool done() const override { return env.terminated; }
    double step() override {
        const double reward = env.step(buf.act, buf.obs);
        *buf.done = env.terminated;
        return reward;
    }
    void reset() {
        env.start_episode();
        for (int j = 0; j < state_size; ++j) env.s[j] = start_state[j];
        for (int j = 0; j < Env::ninputs; ++j) buf.obs[j] = start_obs[j];
        env.terminated = false;
        *buf.done = 0;
    }
    EpisodeResult run(Evonet& net, const double* state, const float* obs, int maxsteps) override {
        for (int j = 0; j < state_size; ++j) start_state[j] = state[j];
        for (int j = 0; j < Env::ninputs; ++j) start_obs[j] = obs[j];
        return run_episode(net, *this, maxsteps);
    }
};

// The twin of a Gymnasium id, or nullptr if there is none.
inline ClassicTask* make_classic_twin(const std::string& name) {
    if (name == "CartPole-v1") return new ClassicTwin<CartPole>();
    if (name == "Acrobot-v1") return new ClassicTwin<Acrobot>();
    if (name == "Pendulum-v1") return new ClassicTwin<Pendulum>();
    if (name == "MountainCarContinuous-v0") return new ClassicTwin<MountainCarContinuous>();
    return nullptr;
}

}  // namespace evo
