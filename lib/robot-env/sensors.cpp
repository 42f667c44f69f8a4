#include "sensors.h"

#include <algorithm>
#include <cmath>

namespace evo {

void ground_gradient(const World& world, const Robot& r, float out[5]) {
    const double offsets[4] = {-0.0872, 0.0872, kPi - 0.0872, kPi + 0.0872};
    const double cx = world.width / 2.0, cy = world.height / 2.0;
    const double half_diagonal = std::hypot(world.width, world.height) / 2.0;
    double v[4], mean = 0.0;
    for (int k = 0; k < 4; ++k) {
        const double a = r.theta + offsets[k];
        const double sx = r.x + 0.9 * r.radius * std::cos(a);
        const double sy = r.y + 0.9 * r.radius * std::sin(a);
        v[k] = std::hypot(sx - cx, sy - cy) / half_diagonal;
        mean += v[k];
    }
    mean /= 4.0;
    for (int k = 0; k < 4; ++k) out[k] = static_cast<float>(0.5 + 10.0 * (v[k] - mean));
    out[4] = static_cast<float>(mean);
}

void camera_sectors(const Robot& r, const Robot& target, float out[8]) {
    const double sector = kPi / 4.0;
    const double rho = wrap_angle_2pi(std::atan2(target.y - r.y, target.x - r.x) - r.theta);
    for (int k = 0; k < 8; ++k) {
        const double centre = sector / 2.0 + k * sector;
        const double diff = std::fabs(wrap_angle_pi(rho - centre));
        out[k] = diff < sector ? static_cast<float>(1.0 - diff / sector) : 0.0f;
    }
}

double blob_size(const Robot& r, const Robot& target) {
    const double d = std::hypot(target.x - r.x, target.y - r.y);
    return 2.0 * (kPi / 2.0 - std::atan(d / r.radius));
}

void laser(const Scene& scene, const std::vector<Robot>& robots, int index, int n, float* out) {
    const Robot& me = robots[index];
    const double width = 2.0 * kPi / n, reach = 100.0;
    std::vector<double> nearest(n, reach);
    auto consider = [&](double dx, double dy, double gap) {
        if (gap >= reach) return;
        const double rel = wrap_angle_pi(std::atan2(dy, dx) - me.theta);
        int s = static_cast<int>((rel + kPi) / width);
        s = std::min(std::max(s, 0), n - 1);
        nearest[s] = std::min(nearest[s], std::max(gap, 0.0));
    };
    scene.for_each([&](int, const Object& o) {
        if (o.shape != Shape::Wall) return;
        const Point p = closest_point_on_segment(me.x, me.y, o.x, o.y, o.x2, o.y2);
        consider(p.x - me.x, p.y - me.y, std::hypot(p.x - me.x, p.y - me.y) - me.radius);
    });
    for (size_t j = 0; j < robots.size(); ++j) {
        if (static_cast<int>(j) == index) continue;
        const Robot& o = robots[j];
        consider(o.x - me.x, o.y - me.y,
                 std::hypot(o.x - me.x, o.y - me.y) - me.radius - o.radius);
    }
    for (int s = 0; s < n; ++s) {
        const double f = (reach - nearest[s]) / reach;
        out[s] = static_cast<float>(f * f * f);
    }
}

}  // namespace evo
