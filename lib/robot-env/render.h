// The robot worlds as display records (lib/common/records.h), `scale` pixels per mm.
#pragma once
#include <cmath>

#include "records.h"
#include "robot.h"
#include "scene.h"

namespace evo {

inline void draw_robot(RecordWriter& w, const Robot& r, double scale) {
    const double s = scale;
    w.put(1, r.x * s, r.y * s, r.radius * s, 0.0, r.red, r.green, r.blue,
          (r.x + r.radius * std::cos(r.theta)) * s, (r.y + r.radius * std::sin(r.theta)) * s);
}

inline void draw_object(RecordWriter& w, const Object& o, double scale) {
    const double s = scale;
    if (o.shape == Shape::Wall)
        w.put(2, o.x * s, o.y * s, o.x2 * s, o.y2 * s, o.red, o.green, o.blue);
    else
        w.put(3, o.x * s, o.y * s, o.radius * s, 0.0, o.red, o.green, o.blue);
}

inline void draw_scene(RecordWriter& w, const Scene& scene, double scale) {
    scene.for_each([&](int, const Object& o) { draw_object(w, o, scale); });
}

// records (terminator included) a buffer must hold to draw a scene and its robots
inline int records_needed(const Scene& scene, int nrobots) { return scene.size() + nrobots + 1; }

}  // namespace evo
