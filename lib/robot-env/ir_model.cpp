#include "ir_model.h"

#include <algorithm>
#include <cmath>

namespace robotenv {

const IrRobotConstants& ir_constants(Model m) {
    return m == Model::MarXbot ? kIr_marxbot : kIr_khepera;
}

namespace {

double max_range(const IrRobotConstants& c, IrClass cls) {
    double s = 0.0;
    for (double v : c.sensitivity) s = std::max(s, v);
    return c.object[cls].range * s;
}

// gain * (1 - x^q)^p * (1 - y^m)^n for x = seen/range, y = |off|/aperture, 0 outside.
inline double response(const IrClassConstants& k, double range, double seen, double off) {
    const double y = std::fabs(off) / k.aperture;
    if (y >= 1.0) return 0.0;
    const double x = std::max(seen, 0.0) / range;
    if (x >= 1.0) return 0.0;
    return k.gain * std::pow(1.0 - std::pow(x, k.dist_q), k.dist_p) *
           std::pow(1.0 - std::pow(y, k.angle_m), k.angle_n);
}

}  // namespace

void add_ir_response(const IrRobotConstants& c, double body_radius, IrClass cls,
                     double obj_radius, double gap, double bearing, double out[8]) {
    const IrClassConstants& k = c.object[cls];
    if (gap >= max_range(c, cls)) return;  // the sensed gap is never shorter than the body gap
    const double rs = k.mount * body_radius;
    if (cls == kIrWall) {
        for (int s = 0; s < 8; ++s) {
            const double off = wrap_angle_pi(c.sensor_angle[s] - bearing);
            if (std::fabs(off) >= k.aperture) continue;
            const double seen = gap + rs * (1.0 - std::cos(off));
            out[s] += response(k, k.range * c.sensitivity[s], seen, off);
        }
        return;
    }
    const double dc = body_radius + gap + obj_radius;
    const double cx = dc * std::cos(bearing), cy = dc * std::sin(bearing);
    for (int s = 0; s < 8; ++s) {
        const double phi = c.sensor_angle[s];
        const double vx = cx - rs * std::cos(phi), vy = cy - rs * std::sin(phi);
        const double off = wrap_angle_pi(std::atan2(vy, vx) - phi);
        if (std::fabs(off) >= k.aperture) continue;
        const double seen = std::hypot(vx, vy) - obj_radius - (body_radius - rs);
        out[s] += response(k, k.range * c.sensitivity[s], seen, off);
    }
}

void infrared(const World& world, const std::vector<Robot>& robots, int index, double out[8]) {
    const Robot& me = robots[index];
    const IrRobotConstants& c = ir_constants(me.model);
    for (int s = 0; s < 8; ++s) out[s] = 0.0;
    const double reach_wall = max_range(c, kIrWall);
    for (const Object& o : world.objects) {
        double dx, dy, gap, radius = 0.0;
        IrClass cls;
        if (o.shape == Shape::Wall) {
            const Point p = closest_point_on_segment(me.x, me.y, o.x, o.y, o.x2, o.y2);
            dx = p.x - me.x;
            dy = p.y - me.y;
            gap = std::hypot(dx, dy) - me.radius;
            if (gap >= reach_wall) continue;
            cls = kIrWall;
        } else if (o.shape == Shape::Cylinder || o.shape == Shape::SmallCylinder) {
            dx = o.x - me.x;
            dy = o.y - me.y;
            radius = o.radius;
            gap = std::hypot(dx, dy) - me.radius - radius;
            cls = o.shape == Shape::Cylinder ? kIrCylinder : kIrSmallCylinder;
        } else {
            continue;  // light bulbs are not seen by the proximity sensors
        }
        add_ir_response(c, me.radius, cls, radius, gap, std::atan2(dy, dx) - me.theta, out);
    }
    for (size_t j = 0; j < robots.size(); ++j) {
        if (static_cast<int>(j) == index) continue;
        const Robot& o = robots[j];
        const double dx = o.x - me.x, dy = o.y - me.y;
        const double gap = std::hypot(dx, dy) - me.radius - o.radius;
        add_ir_response(c, me.radius, kIrCylinder, o.radius, gap, std::atan2(dy, dx) - me.theta, out);
    }
    for (int s = 0; s < 8; ++s) out[s] = std::min(out[s], 1.0);
}

}  // namespace robotenv
