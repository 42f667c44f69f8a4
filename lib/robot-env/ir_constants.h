// Infrared model constants, fitted by lib/robot-env/calibrate_ir.py to the tables measured
// on real robots (see doc/infrared.md). Generated file: re-run the script, do not edit.
#pragma once

namespace evo {

struct IrClassConstants {
    double gain, range, dist_p, dist_q, aperture, angle_m, angle_n, mount;
};

// The measured tables' rows: row d holds the readings at a gap of initdist + d * interval mm.
struct IrTableRows {
    double initdist, interval;
    int ndist;
};

struct IrRobotConstants {
    double sensor_angle[8];          // rad, counter-clockwise from the heading
    double sensitivity[8];           // factor on each sensor's range
    IrClassConstants object[3];      // wall, cylinder, small cylinder
    IrTableRows rows;                // of the wall and cylinder tables
};

// fit error (RMS / max abs) per table:
//   khepera-wall: 0.0317 / 0.4647
//   khepera-cylinder: 0.0236 / 0.5229
//   khepera-scylinder: 0.0236 / 0.5229
inline constexpr IrRobotConstants kIr_khepera = {
    {-1.20824674, -0.733475829, -0.147103973, 0.276361573, 0.770908206, 1.29550587, 2.94124886, -2.90049273},
    {1, 0.981233501, 0.912374463, 0.799585569, 1.02685597, 1.17794676, 0.936517981, 1.18808424},
    {
        {10, 60.0338516, 7.99268871, 1.26510961, 1.40069765, 1.60874214, 1.8397856, 1},  // wall
        {10, 76.2017128, 29.9999864, 1.7096558, 1.41665984, 1.12172067, 0.929490139, 1},  // cylinder
        {10, 76.2017128, 29.9999864, 1.7096558, 1.41665984, 1.12172067, 0.929490139, 1},  // scylinder
    },
    {5, 2, 20},
};

// fit error (RMS / max abs) per table:
//   marxbot-wall: 0.0140 / 0.1622
//   marxbot-cylinder: 0.0067 / 0.0450
//   marxbot-scylinder: 0.0078 / 0.0579
inline constexpr IrRobotConstants kIr_marxbot = {
    {-2.74858592, -1.96380306, -1.1777896, -0.393006731, 0.393009422, 1.17778691, 1.96380575, 2.74858323},
    {1, 0.999999987, 0.999999987, 0.999999987, 1.0034497, 1.0034497, 1.0034497, 1.0034497},
    {
        {1.00924968, 105.964029, 2.36538232, 1.10317441, 1.38643427, 27.1861768, 12, 0.0924181036},  // wall
        {0.967512492, 99.1730726, 2.17536863, 1.14398522, 1.44104816, 2.99722314, 0.814248259, 1},  // cylinder
        {0.989704652, 59.5553023, 0.939765676, 0.963730975, 1.56609321, 2.80654336, 0.925338317, 0.697355267},  // scylinder
    },
    {4, 2, 50},
};

}  // namespace evo
