// Standard normal draws by the Marsaglia polar method, written out: the same algorithm
// and the same operations as libstdc++'s std::normal_distribution<double>(0, 1) over a
// 64-bit engine, so a seed gives the same numbers as before, to the bit.
//
// Written out because the library version was a tenth of an ErDiscrim step: it is not
// inlined, and converting an unsigned 64-bit draw to double branches on its top bit,
// which is random (a mispredicted branch per uniform). Here the conversion is exact and
// branch-free, and the whole draw inlines into the network step.
#pragma once
#include <cmath>
#include <cstdint>

#include "mt64.h"

namespace evo {

class PolarNormal {
public:
    void reset() { saved_available_ = false; }

    double operator()(Mt64& engine) {
        double ret;
        if (saved_available_) {
            saved_available_ = false;
            ret = saved_;
        } else {
            double x, y, r2;
            do {
                x = 2.0 * uniform(engine) - 1.0;
                y = 2.0 * uniform(engine) - 1.0;
                r2 = x * x + y * y;
            } while (r2 > 1.0 || r2 == 0.0);
            const double mult = std::sqrt(-2 * std::log(r2) / r2);
            saved_ = x * mult;
            saved_available_ = true;
            ret = y * mult;
        }
        return ret * 1.0 + 0.0;  // stddev 1, mean 0: as the library, which turns -0 into +0
    }

private:
    // std::generate_canonical<double, 53>: the draw rounded to double, over 2^64, and the
    // largest double below 1 when the rounding reached 1.
    static double uniform(Mt64& engine) {
        const uint64_t u = engine();
        // (double)u correctly rounded without the unsigned conversion's branch: both
        // halves convert exactly, and their sum is rounded once.
        const double d = static_cast<double>(static_cast<int64_t>(u >> 32)) * 0x1p32 +
                         static_cast<double>(static_cast<int64_t>(u & 0xffffffffu));
        const double v = d * 0x1p-64;  // exact: a power of two
        return v >= 1.0 ? 0x1.fffffffffffffp-1 : v;
    }

    double saved_ = 0.0;
    bool saved_available_ = false;
};

}  // namespace evo
