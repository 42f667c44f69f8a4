// Display records for bin/renderWorld.py: 10 doubles each, in pixels, the list ended by
// a record of type 0. Layout: [type, x, y, r or x2, y2, red, green, blue, hx, hy].
#pragma once
#include <cmath>

#include "robot.h"
#include "world.h"

namespace robotenv {

class RecordWriter {
public:
    RecordWriter(double* buffer, int capacity_doubles, double scale)
        : buf_(buffer), capacity_(capacity_doubles / 10), scale_(scale) {}

    void robot(const Robot& r) {
        const double s = scale_;
        put(1, r.x * s, r.y * s, r.radius * s, 0.0, r.red, r.green, r.blue,
            (r.x + r.radius * std::cos(r.theta)) * s, (r.y + r.radius * std::sin(r.theta)) * s);
    }
    void object(const Object& o) {
        const double s = scale_;
        if (o.shape == Shape::Wall)
            put(2, o.x * s, o.y * s, o.x2 * s, o.y2 * s, o.red, o.green, o.blue, 0.0, 0.0);
        else
            put(3, o.x * s, o.y * s, o.radius * s, 0.0, o.red, o.green, o.blue, 0.0, 0.0);
    }
    void world(const World& w) {
        for (const Object& o : w.objects) object(o);
    }
    // Writes the terminator; false if the buffer was too small for everything.
    bool finish() {
        put(0, 0, 0, 0, 0, 0, 0, 0, 0, 0);
        return !overflow_;
    }
    // records (terminator included) a buffer must hold
    static int needed(const World& w, int nrobots) {
        return static_cast<int>(w.objects.size()) + nrobots + 1;
    }

private:
    void put(double t, double a, double b, double c, double d, double r, double g, double bl,
             double e, double f) {
        if (count_ >= capacity_) { overflow_ = true; return; }
        double* p = buf_ + 10 * count_++;
        p[0] = t; p[1] = a; p[2] = b; p[3] = c; p[4] = d;
        p[5] = r; p[6] = g; p[7] = bl; p[8] = e; p[9] = f;
    }
    double* buf_;
    int capacity_;
    double scale_;
    int count_ = 0;
    bool overflow_ = false;
};

}  // namespace robotenv
