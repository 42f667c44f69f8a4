#include "erpredprey.h"

#include "ir_model.h"
#include "render.h"
#include "sensors.h"

namespace robotenv {

ErPredprey::ErPredprey(int steps)
    : robots_(2, Robot(Model::MarXbot)), steps_(steps) {
    world_.add_arena(3000.0, 3000.0);
    robots_[0].vmax = 400.0;
    robots_[0].red = 1.0;
    robots_[1].vmax = 500.0;
    robots_[1].green = 1.0;
}

void ErPredprey::reset() {
    robots_[0].place(1000.0, 1500.0, 0.0);
    robots_[1].place(2000.0, 1500.0, kPi);
    t_ = 0;
    done_ = false;
    observe();
    *buf_.done = 0;
}

// As in the reference, done is cleared at each step and set only by a catch: the episode
// loop, not the task, stops at the time limit.
double ErPredprey::step() {
    ++t_;
    done_ = false;
    bool caught = false;
    for (int i = 0; i < kRobots; ++i) {
        const float* a = buf_.act + kOutputs * i;
        double a0 = a[0], a1 = a[1];
        if (options_.clip_actions) {
            a0 = clip(a0, kLow, kHigh);
            a1 = clip(a1, kLow, kHigh);
        }
        const int hit = move_robot(world_, robots_, i, a0, a1);
        if (hit > 0) caught = true;  // touched the other robot (wall hits just cancel the move)
    }
    double reward = 0.0;
    if (caught) {
        done_ = true;
        reward = 1.0 - static_cast<double>(t_) / steps_;
    }
    observe();
    *buf_.done = done_ ? 1 : 0;
    return reward;
}

void ErPredprey::observe() {
    for (int i = 0; i < kRobots; ++i) observe_robot(i, buf_.obs + kInputs * i);
}

// IR 8, camera 8, blob size 1, ground 5, time 1, bias 1.
void ErPredprey::observe_robot(int i, float* out) const {
    const Robot& me = robots_[i];
    const Robot& other = robots_[1 - i];
    double ir[8];
    infrared(world_, robots_, i, ir, options_.ir_rows);
    for (int s = 0; s < 8; ++s) out[s] = static_cast<float>(ir[s]);
    camera_sectors(me, other, out + 8);
    out[16] = static_cast<float>(blob_size(me, other));
    ground_gradient(world_, me, out + 17);
    out[22] = static_cast<float>(static_cast<double>(t_) / steps_);
    out[23] = 1.0f;
}

int ErPredprey::render_records_needed() const {
    return RecordWriter::needed(world_, kRobots);
}

bool ErPredprey::render(double* dobj, int capacity_doubles) const {
    RecordWriter w(dobj, capacity_doubles, 0.12);  // 0.12 px per mm
    w.world(world_);
    for (const Robot& r : robots_) w.robot(r);
    return w.finish();
}

}  // namespace robotenv
