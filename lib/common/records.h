// Display records for the drawing code (evorobotpy.renderworld): 10 doubles each, in pixels,
// the list ended by a record of type 0. Layout: [type, a, b, c, d, red, green, blue, e, f]
// with type 1 robot (x, y, radius, -, colour, heading point), 2 line (x, y, x2, y2),
// 3 circle (x, y, radius), 4 rectangle (x, y, x2, y2), 5 infrared ray (sensor x, y, ray end
// x2, y2, colour, e = activation in [0, 1]), 6 scale (a = pixels per mm, b = 1 to label it in
// metres, 0 in millimetres). Types 5 and 6 came later and are written only when the buffer
// has room for all of them: a buffer sized for the shapes gets the shapes alone, as before.
// Every task writes through this one writer, which never writes past the buffer it was given.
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

    // True when n more records fit and the terminator still does.
    bool has_room(int n) const { return count_ + n + 1 <= capacity_; }

    // How many pixels a millimetre is, for the drawing's scale bar.
    void scale(double pixels_per_mm, bool in_metres) {
        put(6, pixels_per_mm, in_metres ? 1.0 : 0.0, 0, 0, 0, 0, 0);
    }

private:
    double* buf_;
    int capacity_;
    int count_ = 0;
    bool overflow_ = false;
};

}  // namespace evo
