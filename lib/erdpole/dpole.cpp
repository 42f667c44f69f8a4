#include "dpole.h"

#include <cmath>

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
constexpr double kPixelsPerMetre = 50.0;
constexpr double kCentreX = 200.0;
constexpr double kTrackY = 100.0;
constexpr double kCartHalfWidth = 12.0;
constexpr double kCartHeight = 10.0;
constexpr double kWheelRadius = 3.0;

void put(double* rec, double type, double a, double b, double c, double d,
         double r, double g, double bl) {
    rec[0] = type; rec[1] = a; rec[2] = b; rec[3] = c; rec[4] = d;
    rec[5] = r; rec[6] = g; rec[7] = bl; rec[8] = 0.0; rec[9] = 0.0;
}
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
DPOLE_INLINE void Dpole::derivatives(const State& s, double force, State& ds) {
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

DPOLE_INLINE void Dpole::rk4(State& s, double force) {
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
bool Dpole::failed() const {
    const bool inside = std::fabs(state_[0]) <= M::track_limit &&
                        std::fabs(state_[2]) <= M::angle_limit &&
                        std::fabs(state_[4]) <= M::angle_limit;
    return !inside;
}

void Dpole::writeObservation() const {
    obs_[0] = static_cast<float>(state_[0] / M::x_scale);
    obs_[1] = static_cast<float>(state_[2] / M::angle_scale);
    obs_[2] = static_cast<float>(state_[4] / M::angle_scale);
}

// U(-r, r) from the top 53 bits of one draw: same numbers on every platform.
double Dpole::uniform(double half_range) {
    const double u = static_cast<double>(rng_() >> 11) * 0x1.0p-53;
    return half_range * (2.0 * u - 1.0);
}

void Dpole::reset() {
    for (int j = 0; j < M::state_size; ++j) state_[j] = uniform(M::init_range[j]);
    done_ = false;
    if (obs_) writeObservation();
    if (done_buf_) *done_buf_ = 0;
}

void Dpole::setState(const State& s) {
    state_ = s;
    done_ = false;
    if (obs_) writeObservation();
    if (done_buf_) *done_buf_ = 0;
}

double Dpole::step() {
    // The reference applied F = 10 * action without clipping; we clip to [-1, 1]
    // (a NaN action stays NaN and ends the episode through failed()).
    double a = act_[0];
    if (a > 1.0) a = 1.0;
    if (a < -1.0) a = -1.0;
    const double force = M::force_magnitude * a;
    for (int k = 0; k < M::rk4_steps_per_action; ++k) rk4(state_, force);
    done_ = failed();
    writeObservation();
    *done_buf_ = done_ ? 1 : 0;
    return done_ ? 0.0 : 1.0;
}

void Dpole::render(double* out) const {
    const double cx = kCentreX + kPixelsPerMetre * state_[0];
    const double left = kCentreX - kPixelsPerMetre * M::track_limit;
    const double right = kCentreX + kPixelsPerMetre * M::track_limit;
    const double top = kTrackY + kWheelRadius + kCartHeight;
    double* rec = out;
    // track and its two end stops (grey, black)
    put(rec, 2, left, kTrackY, right, kTrackY, 0.5, 0.5, 0.5); rec += record_size;
    put(rec, 2, left, kTrackY - 5, left, kTrackY + 25, 0.0, 0.0, 0.0); rec += record_size;
    put(rec, 2, right, kTrackY - 5, right, kTrackY + 25, 0.0, 0.0, 0.0); rec += record_size;
    // cart body (blue) and wheels (black)
    put(rec, 4, cx - kCartHalfWidth, kTrackY + kWheelRadius, cx + kCartHalfWidth, top, 0.2, 0.3, 0.8);
    rec += record_size;
    put(rec, 3, cx - 0.6 * kCartHalfWidth, kTrackY + kWheelRadius, kWheelRadius, 0, 0.0, 0.0, 0.0);
    rec += record_size;
    put(rec, 3, cx + 0.6 * kCartHalfWidth, kTrackY + kWheelRadius, kWheelRadius, 0, 0.0, 0.0, 0.0);
    rec += record_size;
    // poles from the hinge on top of the cart; positive angles lean right (red long, green short)
    const double colours[2][3] = {{0.8, 0.1, 0.1}, {0.1, 0.6, 0.1}};
    for (int i = 0; i < 2; ++i) {
        const double th = state_[2 + 2 * i];
        const double len = 2.0 * M::pole_half_length[i] * kPixelsPerMetre;
        put(rec, 2, cx, top, cx + len * std::sin(th), top + len * std::cos(th),
            colours[i][0], colours[i][1], colours[i][2]);
        rec += record_size;
    }
    put(rec, 0, 0, 0, 0, 0, 0, 0, 0);  // end of the list
}

}  // namespace evo
