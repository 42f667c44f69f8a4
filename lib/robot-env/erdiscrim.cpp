#include "erdiscrim.h"

#include <cmath>
#include <cstring>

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
    double a0 = buf_.act[0], a1 = buf_.act[1];
    if (options_.clip_actions) {
        a0 = clip(a0, kLow, kHigh);
        a1 = clip(a1, kLow, kHigh);
    }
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

// The capped IR plus Gaussian noise, which the reference leaves unclipped: readings run
// a little below 0 and above 1. The noise is drawn even at ir_noise = 0, so the start
// states of a seed do not depend on the noise level.
// The optional clip is done four lanes at a time with blends: written as scalar code GCC
// turns it into branches, and with the IR mostly 0 the lower bound is hit at random.
void ErDiscrim::observe() {
    typedef double v4d __attribute__((vector_size(32)));
    typedef float v4f __attribute__((vector_size(16)));
    double noisy[8], noise[8];
    infrared(world_, robots_, 0, noisy, options_.ir_rows);
    rng_.gaussians(noise, 8);
    for (int s = 0; s < 8; ++s) noisy[s] += options_.ir_noise * noise[s];
    const v4d zero = {0.0, 0.0, 0.0, 0.0}, one = {1.0, 1.0, 1.0, 1.0};
    for (int s = 0; s < 8; s += 4) {
        v4d v;
        std::memcpy(&v, noisy + s, sizeof v);
        if (options_.clip_observations) {
            v = v < zero ? zero : v;  // exactly clip(v, 0, 1) = min(max(v, 0), 1)
            v = one < v ? one : v;
        }
        const v4f f = __builtin_convertvector(v, v4f);
        std::memcpy(buf_.obs + s, &f, sizeof f);
    }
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
