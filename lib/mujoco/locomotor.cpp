#include "locomotor.h"

#include <cmath>
#include <stdexcept>

namespace evo {

namespace {

// numpy's add.reduce of a contiguous array of up to 128 numbers (its pairwise_sum):
// fewer than eight one after another from 0; else eight partial sums taken in strides
// of eight, combined as a tree, then the remainder one after another.
template <class T>
T pairwise_sum(const T* a, int n) {
    if (n < 8) {
        T s = 0;
        for (int i = 0; i < n; ++i) s += a[i];
        return s;
    }
    T r[8];
    for (int k = 0; k < 8; ++k) r[k] = a[k];
    int i = 8;
    for (; i < n - n % 8; i += 8)
        for (int k = 0; k < 8; ++k) r[k] += a[i + k];
    T s = ((r[0] + r[1]) + (r[2] + r[3])) + ((r[4] + r[5]) + (r[6] + r[7]));
    for (; i < n; ++i) s += a[i];
    return s;
}

// np.clip for one number: NaN stays NaN
inline double clip(double x, double lo, double hi) {
    if (x != x) return x;
    return x < lo ? lo : (x > hi ? hi : x);
}

constexpr int kMaxSum = 128;   // pairwise_sum's one block: every sum here is shorter

void quiet(const char*) {}

}  // namespace

mjModel* load_model(const std::string& path) {
    QuietMujoco quiet;   // Gymnasium, which loaded the same file, has said them already
    char error[1000] = "";
    mjModel* m = mj_loadXML(path.c_str(), nullptr, error, sizeof(error));
    if (!m) throw std::runtime_error("MuJoCo could not load " + path + ": " + error);
    return m;
}

QuietMujoco::QuietMujoco() : warning_(mju_user_warning), timer_(mjcb_time) {
    mju_user_warning = quiet;
    mjcb_time = nullptr;
}

QuietMujoco::~QuietMujoco() {
    mju_user_warning = warning_;
    mjcb_time = timer_;
}

Locomotor::Locomotor(const mjModel* model, Robot robot, const LocomotorOptions& options)
    : model_(model), data_(mj_makeData(model)), robot_(robot), o_(options) {
    if (!data_) throw std::runtime_error("MuJoCo could not allocate its data");
    const int nq = model->nq, nv = model->nv, nb = model->nbody;
    const bool ex = o_.exclude_current_positions;
    switch (robot_) {
    case Robot::Hopper:
    case Robot::HalfCheetah:
    case Robot::Walker2d:
        nobs_ = nq + nv - (ex ? 1 : 0);
        needs_rne_ = false;
        break;
    case Robot::Ant:
        nobs_ = nq + nv - (ex ? 2 : 0) + (o_.include_cfrc_ext ? 6 * (nb - 1) : 0);
        needs_rne_ = true;   // the contact cost reads cfrc_ext
        break;
    case Robot::Humanoid:
        nobs_ = nq + nv - (ex ? 2 : 0) + (o_.include_cinert ? 10 * (nb - 1) : 0)
              + (o_.include_cvel ? 6 * (nb - 1) : 0) + (o_.include_qfrc_actuator ? nv - 6 : 0)
              + (o_.include_cfrc_ext ? 6 * (nb - 1) : 0);
        needs_rne_ = true;
        break;
    }
    if (6 * nb > kMaxSum || model->nu > kMaxSum)
        throw std::runtime_error("model too large for the twin's sums");
    if (o_.main_body < 0 || o_.main_body >= nb) throw std::runtime_error("main_body out of range");
    dt_ = model->opt.timestep * o_.frame_skip;
    total_mass_ = pairwise_sum(model->body_mass, nb);
}

Locomotor::~Locomotor() { mj_deleteData(data_); }

void Locomotor::reset(const double* qpos, const double* qvel, double* obs) {
    mj_resetData(model_, data_);
    for (int i = 0; i < model_->nq; ++i) data_->qpos[i] = qpos[i];
    for (int i = 0; i < model_->nv; ++i) data_->qvel[i] = qvel[i];
    mj_forward(model_, data_);
    observe(obs);
}

double Locomotor::x_position() const {
    switch (robot_) {
    case Robot::Ant: return data_->xpos[3 * o_.main_body];
    case Robot::Humanoid: {
        // np.einsum("b,bj->j", body_mass, xipos)[0] / body_mass.sum()
        double num = 0.0;
        for (int b = 0; b < model_->nbody; ++b) num += model_->body_mass[b] * data_->xipos[3 * b];
        return num / total_mass_;
    }
    default: return data_->qpos[0];
    }
}

StepOutcome Locomotor::step(const float* action, double* obs) {
    const double before = x_position();
    for (int i = 0; i < model_->nu; ++i) data_->ctrl[i] = action[i];
    for (int k = 0; k < o_.frame_skip; ++k) mj_step(model_, data_);
    if (needs_rne_) mj_rnePostConstraint(model_, data_);
    const double x_velocity = (x_position() - before) / dt_;
    observe(obs);

    StepOutcome out{0.0, false, false};
    const bool alive = healthy();
    const double forward = o_.forward_reward_weight * x_velocity;
    // Python's bool * float: 0.0 * healthy_reward when unhealthy
    const double survive = static_cast<double>(alive) * o_.healthy_reward;
    switch (robot_) {
    case Robot::HalfCheetah:
        out.reward = forward - control_cost(action);
        break;
    case Robot::Hopper:
    case Robot::Walker2d:
        out.reward = (forward + survive) - control_cost(action);
        break;
    case Robot::Ant:
    case Robot::Humanoid:
        out.reward = (forward + survive) - (control_cost(action) + contact_cost());
        break;
    }
    out.terminated = robot_ != Robot::HalfCheetah && !alive && o_.terminate_when_unhealthy;

    const mjWarningStat* w = data_->warning;
    out.unstable = w[mjWARN_BADQPOS].number || w[mjWARN_BADQVEL].number || w[mjWARN_BADQACC].number
                || !std::isfinite(out.reward);
    for (int i = 0; i < nobs_ && !out.unstable; ++i) out.unstable = !std::isfinite(obs[i]);
    return out;
}

double Locomotor::control_cost(const float* action) const {
    const int nu = model_->nu;
    if (robot_ == Robot::Humanoid) {   // np.sum(np.square(data.ctrl)), float64
        double sq[kMaxSum];
        for (int i = 0; i < nu; ++i) sq[i] = data_->ctrl[i] * data_->ctrl[i];
        return o_.ctrl_cost_weight * pairwise_sum(sq, nu);
    }
    // a Python float times a float32 sum stays float32 (NumPy 2's promotion rules)
    float sq[kMaxSum];
    for (int i = 0; i < nu; ++i) sq[i] = action[i] * action[i];
    const float cost = static_cast<float>(o_.ctrl_cost_weight) * pairwise_sum(sq, nu);
    return static_cast<double>(cost);
}

double Locomotor::contact_cost() const {
    const int n = 6 * model_->nbody;
    double sq[kMaxSum];
    const mjtNum* f = data_->cfrc_ext;
    if (robot_ == Robot::Ant) {   // forces clipped to contact_force_range, then squared
        for (int i = 0; i < n; ++i) {
            const double c = clip(f[i], o_.contact_force_range[0], o_.contact_force_range[1]);
            sq[i] = c * c;
        }
        return o_.contact_cost_weight * pairwise_sum(sq, n);
    }
    for (int i = 0; i < n; ++i) sq[i] = f[i] * f[i];   // the humanoid: the cost is clipped
    return clip(o_.contact_cost_weight * pairwise_sum(sq, n), o_.contact_cost_range[0],
                o_.contact_cost_range[1]);
}

bool Locomotor::healthy() const {
    const double* q = data_->qpos;
    const double* v = data_->qvel;
    const int nq = model_->nq, nv = model_->nv;
    switch (robot_) {
    case Robot::Hopper: {
        // every entry of (qpos, qvel) after the first two strictly inside the state range
        const double lo = o_.healthy_state_range[0], hi = o_.healthy_state_range[1];
        for (int i = 2; i < nq + nv; ++i) {
            const double s = i < nq ? q[i] : v[i - nq];
            if (!(lo < s && s < hi)) return false;
        }
        return o_.healthy_z_range[0] < q[1] && q[1] < o_.healthy_z_range[1]
            && o_.healthy_angle_range[0] < q[2] && q[2] < o_.healthy_angle_range[1];
    }
    case Robot::Walker2d:
        return o_.healthy_z_range[0] < q[1] && q[1] < o_.healthy_z_range[1]
            && o_.healthy_angle_range[0] < q[2] && q[2] < o_.healthy_angle_range[1];
    case Robot::Ant:
        for (int i = 0; i < nq; ++i)
            if (!std::isfinite(q[i])) return false;
        for (int i = 0; i < nv; ++i)
            if (!std::isfinite(v[i])) return false;
        return o_.healthy_z_range[0] <= q[2] && q[2] <= o_.healthy_z_range[1];
    case Robot::Humanoid:
        return o_.healthy_z_range[0] < q[2] && q[2] < o_.healthy_z_range[1];
    case Robot::HalfCheetah:
        return true;
    }
    return true;
}

void Locomotor::observe(double* obs) const {
    const mjData* d = data_;
    const int nq = model_->nq, nv = model_->nv, nb = model_->nbody;
    int k = 0;
    switch (robot_) {
    case Robot::Hopper:
    case Robot::Walker2d:   // positions, velocities clipped to [-10, 10]
        for (int i = o_.exclude_current_positions ? 1 : 0; i < nq; ++i) obs[k++] = d->qpos[i];
        for (int i = 0; i < nv; ++i) obs[k++] = clip(d->qvel[i], -10.0, 10.0);
        break;
    case Robot::HalfCheetah:
        for (int i = o_.exclude_current_positions ? 1 : 0; i < nq; ++i) obs[k++] = d->qpos[i];
        for (int i = 0; i < nv; ++i) obs[k++] = d->qvel[i];
        break;
    case Robot::Ant:
        for (int i = o_.exclude_current_positions ? 2 : 0; i < nq; ++i) obs[k++] = d->qpos[i];
        for (int i = 0; i < nv; ++i) obs[k++] = d->qvel[i];
        if (o_.include_cfrc_ext)   // of every body but the world, clipped
            for (int i = 6; i < 6 * nb; ++i)
                obs[k++] = clip(d->cfrc_ext[i], o_.contact_force_range[0], o_.contact_force_range[1]);
        break;
    case Robot::Humanoid:
        for (int i = o_.exclude_current_positions ? 2 : 0; i < nq; ++i) obs[k++] = d->qpos[i];
        for (int i = 0; i < nv; ++i) obs[k++] = d->qvel[i];
        if (o_.include_cinert)
            for (int i = 10; i < 10 * nb; ++i) obs[k++] = d->cinert[i];
        if (o_.include_cvel)
            for (int i = 6; i < 6 * nb; ++i) obs[k++] = d->cvel[i];
        if (o_.include_qfrc_actuator)
            for (int i = 6; i < nv; ++i) obs[k++] = d->qfrc_actuator[i];
        if (o_.include_cfrc_ext)
            for (int i = 6; i < 6 * nb; ++i) obs[k++] = d->cfrc_ext[i];
        break;
    }
}

}  // namespace evo
