// ErPredprey: two MarXbots in a 3000 x 3000 mm arena; robot 0 (predator, 400 mm/s)
// earns 1 - t/steps when it touches robot 1 (prey, 500 mm/s) at step t.
#pragma once
#include <cstdint>
#include <vector>

#include "ir_model.h"
#include "robot.h"
#include "task_buffers.h"
#include "world.h"

namespace robotenv {

// What an experiment may change ([TASK] options; the defaults are the reference's task).
struct ErPredpreyOptions {
    IrRows ir_rows = IrRows::Original;  // how the infrared tables are read
    bool clip_actions = false;          // clip the wheel commands to [low, high]
};

class ErPredprey {
public:
    static constexpr int kInputs = 24, kOutputs = 2, kRobots = 2;
    static constexpr double kLow = -1.0, kHigh = 1.0;

    explicit ErPredprey(int steps = 1000);
    ErPredpreyOptions& options() { return options_; }
    void seed(uint64_t) {}  // the task has no randomness: reset is deterministic
    TaskBuffers& buffers() { return buf_; }

    int steps() const { return steps_; }
    void set_steps(int n) { steps_ = n; }

    void reset();
    double step();
    bool done() const { return done_; }
    int time() const { return t_; }
    int render_records_needed() const;
    bool render(double* dobj, int capacity_doubles) const;

    std::vector<Robot>& robots() { return robots_; }
    const World& world() const { return world_; }
    void observe();  // public so tests can place the robots by hand and look

private:
    void observe_robot(int i, float* out) const;

    World world_;
    std::vector<Robot> robots_;
    TaskBuffers buf_;
    ErPredpreyOptions options_;
    int steps_;
    int t_ = 0;
    bool done_ = false;
};

}  // namespace robotenv
