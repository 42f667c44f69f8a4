// Standard normal draws for the action noise, by the ziggurat method (Marsaglia & Tsang,
// 128 layers) on the network's own std::mt19937_64. std::normal_distribution's polar
// method costs a log and a sqrt per pair and dominated the noise cost of a small network;
// here ~99% of draws take one 64-bit engine output, a table read and one comparison.
// The algorithm is written out, so a seed gives the same draws with every C++ library.
#pragma once
#include <cmath>
#include <cstdint>
#include <random>

namespace evo {

class ZigguratNormal {
public:
    double operator()(std::mt19937_64& engine) const {
        const Tables& t = tables();
        for (;;) {
            const uint64_t bits = engine();
            const int i = static_cast<int>(bits & 127);         // layer
            const double u = static_cast<double>(bits >> 11) * 0x1.0p-53;
            const double x = u * t.x[i];
            const double sign = (bits & 128) ? -1.0 : 1.0;
            if (x < t.x[i + 1]) return sign * x;                // inside the layer's core
            if (i == 0) return sign * tail(engine);             // beyond the last layer
            const double y = t.f[i] + uniform(engine) * (t.f[i + 1] - t.f[i]);
            if (y < std::exp(-0.5 * x * x)) return sign * x;    // under the curve's wedge
        }
    }

private:
    static constexpr int kLayers = 128;
    static constexpr double kTail = 3.442619855899;       // abscissa where the tail starts
    static constexpr double kArea = 9.91256303526217e-3;  // area of every layer
    struct Tables {
        double x[kLayers + 1];  // layer i spans widths x[i] (bottom) .. x[i + 1] (top)
        double f[kLayers + 1];  // the density's shape exp(-x^2 / 2) at those widths
        Tables() {
            x[0] = kArea / std::exp(-0.5 * kTail * kTail);  // base: rectangle plus tail
            x[1] = kTail;
            for (int i = 1; i < kLayers - 1; ++i)
                x[i + 1] = std::sqrt(-2.0 * std::log(std::exp(-0.5 * x[i] * x[i]) + kArea / x[i]));
            x[kLayers] = 0.0;
            for (int i = 0; i <= kLayers; ++i) f[i] = std::exp(-0.5 * x[i] * x[i]);
        }
    };
    static const Tables& tables() {
        static const Tables t;  // read-only once built (thread-safe initialisation)
        return t;
    }
    static double uniform(std::mt19937_64& e) {
        return static_cast<double>(e() >> 11) * 0x1.0p-53;
    }
    static double tail(std::mt19937_64& e) {  // Marsaglia's exponential rejection
        double a, b;
        do {
            a = -std::log(1.0 - uniform(e)) / kTail;
            b = -std::log(1.0 - uniform(e));
        } while (b + b < a * a);
        return kTail + a;
    }
};

}  // namespace evo
