// Display records for the drawing code (evorobotpy.renderworld): 10 doubles each, in pixels,
// the list ended by a record of type 0. Layout: [type, a, b, c, d, red, green, blue, e, f]
// with type 1 robot (x, y, radius, -, colour, heading point), 2 line (x, y, x2, y2),
// 3 circle (x, y, radius), 4 rectangle (x, y, x2, y2). Every task writes through this one
// writer, which never writes past the buffer it was given.
#pragma once

namespace evo {

class RecordWriter {
public:
    static constexpr int kRecordSize = 10;

    RecordWriter(double* buffer, int capacity_doubles)
        : buf_(buffer), capacity_(capacity_doubles / kRecordSize) {}

    void put(double type, double a, double b, double c, double d, double red, double green,
             double blue, double e = 0.0, double f = 0.0) {
        if (count_ >= capacity_) { overflow_ = true; return; }
        double* p = buf_ + kRecordSize * count_++;
        p[0] = type; p[1] = a; p[2] = b; p[3] = c; p[4] = d;
        p[5] = red; p[6] = green; p[7] = blue; p[8] = e; p[9] = f;
    }
    // Writes the terminator (always, the last record being overwritten when the buffer
    // is full); false if the buffer was too small for everything.
    bool finish() {
        if (count_ >= capacity_) {
            overflow_ = true;
            count_ = capacity_ - 1;
        }
        if (count_ >= 0) put(0, 0, 0, 0, 0, 0, 0, 0);
        return !overflow_;
    }

private:
    double* buf_;
    int capacity_;
    int count_ = 0;
    bool overflow_ = false;
};

}  // namespace evo
