#include "dpole.h"

#include <cmath>

#include "records.h"
#include "sincos.h"

// Forced inlining lets the compiler keep the RK4 stages in registers instead of passing
// them through memory: the step takes about 40% less time.
#if defined(__GNUC__)
#define DPOLE_INLINE __attribute__((always_inline)) inline
#else
#define DPOLE_INLINE inline
#endif

namespace evo {

namespace {
using M = DpoleModel;

// Drawing layout (pixels, y up): 50 px per metre, track centre at x = 200 px.
constexpr double kPixelsPerMetre = DpoleTask::kPixelsPerMetre;
constexpr double kCentreX = 200.0;
constexpr double kTrackY = 100.0;
constexpr double kCartHalfWidth = 12.0;
constexpr double kCartHeight = 10.0;
constexpr double kWheelRadius = 3.0;
using State = std::array<double, M::state_size>;
}  // namespace

// Per-pole constants of the equations, so a derivative evaluation has no division but one.
struct PoleTerms {
    double ml;            // m l
    double friction;      // mu_p / (m l)
    double m075;          // 0.75 m
    double minus075_l;    // -0.75 / l
};
constexpr PoleTerms kPole[2] = {
    {M::pole_mass[0] * M::pole_half_length[0], M::hinge_friction / (M::pole_mass[0] * M::pole_half_length[0]),
     0.75 * M::pole_mass[0], -0.75 / M::pole_half_length[0]},
    {M::pole_mass[1] * M::pole_half_length[1], M::hinge_friction / (M::pole_mass[1] * M::pole_half_length[1]),
     0.75 * M::pole_mass[1], -0.75 / M::pole_half_length[1]},
};

// One sin and one cos per pole; one division; no branches but the range test in sinCos.
DPOLE_INLINE void derivatives(const State& s, double force, State& ds) {
    double num = force;
    double den = M::cart_mass + M::pole_mass[0] + M::pole_mass[1];
    double sin_th[2], cos_th[2], fric[2];
    for (int i = 0; i < 2; ++i) {
        const double thd = s[3 + 2 * i];
        const PoleTerms& p = kPole[i];
        sinCos(s[2 + 2 * i], sin_th[i], cos_th[i]);
        fric[i] = p.friction * thd;
        num += p.ml * thd * thd * sin_th[i] + p.m075 * cos_th[i] * (fric[i] + M::gravity * sin_th[i]);
        den -= p.m075 * cos_th[i] * cos_th[i];      // m (1 - 0.75 cos^2)
    }
    const double xdd = num / den;
    ds[0] = s[1];
    ds[1] = xdd;
    for (int i = 0; i < 2; ++i) {
        ds[2 + 2 * i] = s[3 + 2 * i];
        ds[3 + 2 * i] = kPole[i].minus075_l * (xdd * cos_th[i] + M::gravity * sin_th[i] + fric[i]);
    }
}

DPOLE_INLINE void rk4(State& s, double force) {
    constexpr double h = M::tau, half = 0.5 * M::tau;
    State k1, k2, k3, k4, tmp;
    derivatives(s, force, k1);
    for (int j = 0; j < 6; ++j) tmp[j] = s[j] + half * k1[j];
    derivatives(tmp, force, k2);
    for (int j = 0; j < 6; ++j) tmp[j] = s[j] + half * k2[j];
    derivatives(tmp, force, k3);
    for (int j = 0; j < 6; ++j) tmp[j] = s[j] + h * k3[j];
    derivatives(tmp, force, k4);
    for (int j = 0; j < 6; ++j) s[j] += h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
}

// Written as "not inside" so that a NaN state (e.g. from a NaN action) counts as failure.
static bool failed(const State& x) {
    const bool inside = std::fabs(x[0]) <= M::track_limit &&
                        std::fabs(x[2]) <= M::angle_limit &&
                        std::fabs(x[4]) <= M::angle_limit;
    return !inside;
}

void DpoleTask::observe(const DpoleState& s, float* obs) {
    obs[0] = static_cast<float>(s.x[0] / M::x_scale);
    obs[1] = static_cast<float>(s.x[2] / M::angle_scale);
    obs[2] = static_cast<float>(s.x[4] / M::angle_scale);
}

// U(-r, r) from the top 53 bits of one draw (Rng::uniform): the same numbers on every
// platform, and those std::mt19937_64 gave before (Rng's engine is that generator).
void DpoleTask::reset(DpoleState& s, float* obs) {
    for (int j = 0; j < M::state_size; ++j) s.x[j] = M::init_range[j] * (2.0 * s.rng.uniform() - 1.0);
    s.done = false;
    observe(s, obs);
}

void DpoleTask::set_state(DpoleState& s, const State& x, float* obs) {
    s.x = x;
    s.done = false;
    observe(s, obs);
}

double DpoleTask::step(DpoleState& s, const float* act, float* obs) {
    // The reference applied F = 10 * action without clipping; we clip to [-1, 1]
    // (a NaN action stays NaN and ends the episode through failed()).
    double a = act[0];
    if (a > 1.0) a = 1.0;
    if (a < -1.0) a = -1.0;
    const double force = M::force_magnitude * a;
    for (int k = 0; k < M::rk4_steps_per_action; ++k) rk4(s.x, force);
    s.done = failed(s.x);
    observe(s, obs);
    return s.done ? 0.0 : 1.0;
}

bool DpoleTask::render(const DpoleState& s, double* out, int capacity_doubles) {
    const double cx = kCentreX + kPixelsPerMetre * s.x[0];
    const double left = kCentreX - kPixelsPerMetre * M::track_limit;
    const double right = kCentreX + kPixelsPerMetre * M::track_limit;
    const double top = kTrackY + kWheelRadius + kCartHeight;
    RecordWriter w(out, capacity_doubles);
    // track and its two end stops (grey, black)
    w.put(2, left, kTrackY, right, kTrackY, 0.5, 0.5, 0.5);
    w.put(2, left, kTrackY - 5, left, kTrackY + 25, 0.0, 0.0, 0.0);
    w.put(2, right, kTrackY - 5, right, kTrackY + 25, 0.0, 0.0, 0.0);
    // cart body (blue) and wheels (black)
    w.put(4, cx - kCartHalfWidth, kTrackY + kWheelRadius, cx + kCartHalfWidth, top, 0.2, 0.3, 0.8);
    w.put(3, cx - 0.6 * kCartHalfWidth, kTrackY + kWheelRadius, kWheelRadius, 0, 0.0, 0.0, 0.0);
    w.put(3, cx + 0.6 * kCartHalfWidth, kTrackY + kWheelRadius, kWheelRadius, 0, 0.0, 0.0, 0.0);
    // poles from the hinge on top of the cart; positive angles lean right (red long, green short)
    const double colours[2][3] = {{0.8, 0.1, 0.1}, {0.1, 0.6, 0.1}};
    for (int i = 0; i < 2; ++i) {
        const double th = s.x[2 + 2 * i];
        const double len = 2.0 * M::pole_half_length[i] * kPixelsPerMetre;
        w.put(2, cx, top, cx + len * std::sin(th), top + len * std::cos(th),
              colours[i][0], colours[i][1], colours[i][2]);
    }
    return w.finish();
}

}  // namespace evo
