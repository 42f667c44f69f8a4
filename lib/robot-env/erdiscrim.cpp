#include "erdiscrim.h"

#include <cmath>

#include "ir_model.h"
#include "render.h"

namespace robotenv {

ErDiscrim::ErDiscrim() : robots_(1, Robot(Model::Khepera)) {
    world_.add_arena(400.0, 400.0);
    cylinder_ = world_.add_cylinder(200.0, 150.0, 12.5, true);
    robots_[0].red = 1.0;
}

void ErDiscrim::reset() {
    Object& cyl = world_.objects[cylinder_];
    cyl.x = rng_.uniform(100.0, 300.0);
    cyl.y = rng_.uniform(100.0, 200.0);
    Robot& r = robots_[0];
    const double theta = rng_.uniform(0.0, 2.0 * kPi);
    const double x = 200.0 + rng_.uniform(-50.0, 50.0);
    const double y = 320.0 + rng_.uniform(-50.0, 50.0);
    r.place(x, y, theta);
    done_ = false;
    observe();
    *buf_.done = 0;
}

double ErDiscrim::step() {
    const double a0 = clip(buf_.act[0], kLow, kHigh), a1 = clip(buf_.act[1], kLow, kHigh);
    const int hit = move_robot(world_, robots_, 0, a0, a1);
    double reward = 0.0;
    if (hit != 0) {
        done_ = true;
    } else {
        const Object& cyl = world_.objects[cylinder_];
        const Robot& r = robots_[0];
        const double dx = r.x - cyl.x, dy = r.y - cyl.y;
        if (dx * dx + dy * dy < kNearDistance * kNearDistance) reward = 1.0;
    }
    observe();
    *buf_.done = done_ ? 1 : 0;
    return reward;
}

// IR plus Gaussian noise, clipped to [0, 1] after the noise (the reference clipped first).
void ErDiscrim::observe() {
    double ir[8];
    infrared(world_, robots_, 0, ir);
    for (int s = 0; s < 8; ++s)
        buf_.obs[s] = static_cast<float>(clip(ir[s] + kNoiseStd * rng_.gaussian(), 0.0, 1.0));
}

int ErDiscrim::render_records_needed() const {
    return RecordWriter::needed(world_, kRobots);
}

bool ErDiscrim::render(double* dobj, int capacity_doubles) const {
    RecordWriter w(dobj, capacity_doubles, 1.0);  // 1 px per mm
    w.world(world_);
    w.robot(robots_[0]);
    return w.finish();
}

}  // namespace robotenv
