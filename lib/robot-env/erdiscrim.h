// ErDiscrim: a Khepera in a 400 x 400 mm arena must find a small cylinder and stay
// within 100 mm of its centre; any collision ends the episode.
#pragma once
#include <cstdint>
#include <vector>

#include "ir_model.h"
#include "rng.h"
#include "robot.h"
#include "task_buffers.h"
#include "world.h"

namespace robotenv {

// What an experiment may change ([TASK] options; the defaults are the reference's task).
struct ErDiscrimOptions {
    double ir_noise = 0.03;             // std of the Gaussian noise added to each reading
    IrRows ir_rows = IrRows::Original;  // how the infrared tables are read
    bool clip_observations = false;     // clip the noisy readings to [0, 1]
    bool clip_actions = false;          // clip the wheel commands to [low, high]
};

class ErDiscrim {
public:
    static constexpr int kInputs = 8, kOutputs = 2, kRobots = 1;
    static constexpr double kLow = -1.0, kHigh = 1.0;
    static constexpr double kNearDistance = 27.5 + 12.5 + 60.0;  // mm between centres

    ErDiscrim();
    ErDiscrimOptions& options() { return options_; }
    // Every observation lies within these bounds (the noise of the Gaussian generator is
    // bounded, evo::Rng::kGaussianBound).
    double observation_low() const {
        return options_.clip_observations ? 0.0 : -options_.ir_noise * evo::Rng::kGaussianBound;
    }
    double observation_high() const {
        return options_.clip_observations ? 1.0 : 1.0 + options_.ir_noise * evo::Rng::kGaussianBound;
    }
    void seed(uint64_t s) { rng_.seed(s); }
    TaskBuffers& buffers() { return buf_; }

    void reset();
    double step();
    bool done() const { return done_; }
    int render_records_needed() const;
    bool render(double* dobj, int capacity_doubles) const;

    // direct access, for tests that place things by hand
    World& world() { return world_; }
    std::vector<Robot>& robots() { return robots_; }
    int cylinder_index() const { return cylinder_; }
    void observe();

private:

    World world_;
    int cylinder_;
    std::vector<Robot> robots_;
    evo::Rng rng_;
    TaskBuffers buf_;
    ErDiscrimOptions options_;
    bool done_ = false;
};

}  // namespace robotenv
