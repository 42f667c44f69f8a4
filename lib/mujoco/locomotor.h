// Compiled twins of Gymnasium's MuJoCo locomotors, v5: Hopper, HalfCheetah, Walker2d,
// Ant and Humanoid. A twin loads the same model file (Gymnasium's own XML), makes the
// same MuJoCo calls in the same order (mj_resetData, mj_forward on reset; frame_skip
// mj_step and, where the task reads contact forces, mj_rnePostConstraint on a step),
// and computes the observation, reward and termination with the operations and
// precisions of Gymnasium's NumPy code:
// - the control cost of the hopper, walker, half-cheetah and ant squares and sums the
//   action as es.py hands it over (float32), so it is float32 arithmetic, as NumPy does
//   it on a float32 array with a Python weight; the humanoid's reads data.ctrl (float64);
// - np.sum adds up to 128 numbers with eight interleaved partial sums (pairwise_sum
//   below); np.einsum, in the humanoid's centre of mass, adds them one after another.
// The start state comes from Gymnasium's own reset (its generator), handed in.
// A step after which MuJoCo has found the simulation unstable (it raises its bad qpos,
// qvel or qacc warning and resets the data) or that leaves a non-finite observation or
// reward is flagged `unstable`: es.py ends the episode there and that step earns nothing.
// tests/test_mujoco_twins.py compares steps and episodes with Gymnasium's.
#pragma once
#include <mujoco/mujoco.h>

#include <string>
#include <vector>

namespace evo {

enum class Robot { Hopper, HalfCheetah, Walker2d, Ant, Humanoid };

// Gymnasium's v5 keyword options, all set by the caller (evorobotpy.mujoco_tasks holds
// their names and defaults). The fields a robot does not have are ignored.
struct LocomotorOptions {
    int frame_skip = 1;
    double forward_reward_weight = 1.0;
    double ctrl_cost_weight = 0.0;
    double contact_cost_weight = 0.0;
    double healthy_reward = 0.0;
    bool terminate_when_unhealthy = true;
    double healthy_state_range[2] = {0.0, 0.0};
    double healthy_z_range[2] = {0.0, 0.0};
    double healthy_angle_range[2] = {0.0, 0.0};
    double contact_force_range[2] = {0.0, 0.0};
    double contact_cost_range[2] = {0.0, 0.0};
    bool exclude_current_positions = true;
    bool include_cinert = true, include_cvel = true, include_qfrc_actuator = true;
    bool include_cfrc_ext = true;
    int main_body = 1;
};

struct StepOutcome {
    double reward;
    bool terminated;   // unhealthy, with terminate_when_unhealthy
    bool unstable;     // see above: the episode ends, the reward does not count
};

// One robot: its own mjData on a model shared with other Locomotors.
class Locomotor {
public:
    Locomotor(const mjModel* model, Robot robot, const LocomotorOptions& options);
    ~Locomotor();
    Locomotor(const Locomotor&) = delete;
    Locomotor& operator=(const Locomotor&) = delete;

    int nobs() const { return nobs_; }
    int nq() const { return model_->nq; }
    int nv() const { return model_->nv; }
    int nu() const { return model_->nu; }
    const mjData* data() const { return data_; }

    // Gymnasium's reset once its generator has drawn qpos and qvel: mj_resetData, the
    // state, mj_forward; then the first observation into `obs` (nobs values).
    void reset(const double* qpos, const double* qvel, double* obs);
    // One env step with `action` (nu values): the next observation into `obs`.
    StepOutcome step(const float* action, double* obs);

private:
    const mjModel* model_;
    mjData* data_;
    Robot robot_;
    LocomotorOptions o_;
    int nobs_;
    bool needs_rne_;     // contact forces enter the observation or the reward
    double dt_;
    double total_mass_;  // the humanoid's np.sum(body_mass)

    void observe(double* obs) const;
    bool healthy() const;
    double x_position() const;   // what the task's forward velocity differentiates
    double control_cost(const float* action) const;
    double contact_cost() const;
};

// Throws std::runtime_error with MuJoCo's message if the file does not load.
mjModel* load_model(const std::string& path);

// While an instance lives, MuJoCo's warnings go nowhere (the counters in mjData still
// count them: a run would otherwise print one and write MUJOCO_LOG.TXT into the
// experiment's folder each time a candidate makes the simulation unstable) and its
// profiling timer is off (the Python bindings install one that reads the clock some
// twenty times a step: 17% of a half-cheetah's step). Neither changes a number.
class QuietMujoco {
public:
    QuietMujoco();
    ~QuietMujoco();
private:
    void (*warning_)(const char*);
    mjfTime timer_;
};

}  // namespace evo
