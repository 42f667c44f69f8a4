// Numerical kernels of the network step: dot products, exp and the activation functions
// over whole arrays. Everything is branch-free and inlined so gcc can vectorise the loops
// without -ffast-math; the summation and rounding order is fixed, so results are
// deterministic on every machine with IEEE doubles.
#pragma once
#include <cstdint>
#include <cstring>

namespace evo {
namespace kernels {

enum Activation { kCopy = 0, kLogistic = 1, kTanh = 2, kLinear = 3, kBinary = 4 };

// Pairs of doubles (GCC/Clang vector extensions: SSE2 on x86-64, NEON on ARM).
typedef double v2d __attribute__((vector_size(16)));
typedef int64_t v2i __attribute__((vector_size(16)));

inline v2d load2(const double* p) { v2d v; std::memcpy(&v, p, sizeof v); return v; }
inline v2d load1(const double* p) { v2d v = {p[0], 0.0}; return v; }
inline void store2(double* p, v2d v) { std::memcpy(p, &v, sizeof v); }
inline v2d splat(double a) { v2d v = {a, a}; return v; }
inline v2d select(v2i mask, v2d a, v2d b) { return (v2d)(((v2i)a & mask) | ((v2i)b & ~mask)); }

// Dot product with a fixed order: even and odd indices summed separately, added, then
// the last element of an odd length. Every row of every block uses this same order.
inline double dot(const double* w, const double* x, int n) {
    v2d acc = splat(0.0);
    int i = 0;
    for (; i + 2 <= n; i += 2) acc += load2(w + i) * load2(x + i);
    double s = acc[0] + acc[1];
    if (i < n) s += w[i] * x[i];
    return s;
}

// Four consecutive rows of W (row-major, `cols` wide) dotted with x, sharing the loads
// of x; each row is summed exactly as dot() does.
inline void dot4(const double* w, const double* x, int cols, double out[4]) {
    const double* w0 = w;
    const double* w1 = w0 + cols;
    const double* w2 = w1 + cols;
    const double* w3 = w2 + cols;
    v2d a0 = splat(0.0), a1 = a0, a2 = a0, a3 = a0;
    int s = 0;
    for (; s + 2 <= cols; s += 2) {
        const v2d xv = load2(x + s);
        a0 += load2(w0 + s) * xv;
        a1 += load2(w1 + s) * xv;
        a2 += load2(w2 + s) * xv;
        a3 += load2(w3 + s) * xv;
    }
    out[0] = a0[0] + a0[1];
    out[1] = a1[0] + a1[1];
    out[2] = a2[0] + a2[1];
    out[3] = a3[0] + a3[1];
    if (s < cols) {
        out[0] += w0[s] * x[s];
        out[1] += w1[s] * x[s];
        out[2] += w2[s] * x[s];
        out[3] += w3[s] * x[s];
    }
}

// net[r] += W[r, :] . x for r < rows (W row-major, rows x cols).
inline void matvecAdd(const double* w, const double* x, int rows, int cols, double* net) {
    int r = 0;
    for (; r + 4 <= rows; r += 4) {
        double t[4];
        dot4(w + static_cast<long>(r) * cols, x, cols, t);
        net[r] += t[0];
        net[r + 1] += t[1];
        net[r + 2] += t[2];
        net[r + 3] += t[3];
    }
    for (; r < rows; ++r) net[r] += dot(w + static_cast<long>(r) * cols, x, cols);
}

// exp(x) of both lanes: x = k ln2 + r with |r| <= ln2/2 (Cody-Waite split of ln2; k by
// the 1.5*2^52 rounding trick), exp(r) by the degree-12 Taylor polynomial evaluated in
// Estrin's scheme (truncation error below 3e-16 relative), times 2^k built in the
// exponent bits. Arguments are clamped to [-708, 708], where the result is still a
// normal double; beyond, logistic and tanh give the same values to far below 1e-300.
inline v2d expClamped(v2d x) {
    const v2d lo = splat(-708.0), hi = splat(708.0);
    const double kShift = 6755399441055744.0;          // 1.5 * 2^52
    x = select((v2i)(x < lo), lo, x);
    x = select((v2i)(x > hi), hi, x);
    const v2d kd = x * 1.4426950408889634 + kShift;    // k sits in the low mantissa bits
    const v2d k = kd - kShift;
    const v2d r = (x - k * 6.93147180369123816490e-01) - k * 1.90821492927058770002e-10;
    const v2d r2 = r * r, r4 = r2 * r2, r8 = r4 * r4;
    const v2d q0 = 1.0 + r, q1 = 0.5 + r * (1.0 / 6.0);
    const v2d q2 = (1.0 / 24.0) + r * (1.0 / 120.0), q3 = (1.0 / 720.0) + r * (1.0 / 5040.0);
    const v2d q4 = (1.0 / 40320.0) + r * (1.0 / 362880.0);
    const v2d q5 = (1.0 / 3628800.0) + r * (1.0 / 39916800.0);
    const v2d s0 = q0 + q1 * r2, s1 = q2 + q3 * r2, s2 = q4 + q5 * r2;
    const v2d t0 = s0 + s1 * r4, t1 = s2 + r4 * (1.0 / 479001600.0);
    v2i bits = (v2i)kd;
    bits = (bits << 52) + (int64_t(1023) << 52);        // (k + 1023) << 52 = 2^k
    return (t0 + t1 * r8) * (v2d)bits;
}

inline v2d logistic(v2d a) { return 1.0 / (1.0 + expClamped(-a)); }

// tanh written as in the original, (1 - e^-2a) / (1 + e^-2a), exactly +-1 beyond |a| > 10.
inline v2d tanhRef(v2d a) {
    const v2d e = expClamped(-2.0 * a);
    v2d t = (1.0 - e) / (1.0 + e);
    t = select((v2i)(a > 10.0), splat(1.0), t);
    return select((v2i)(a < -10.0), splat(-1.0), t);
}

inline double logistic(double a) { return logistic(splat(a))[0]; }
inline double tanhRef(double a) { return tanhRef(splat(a))[0]; }

// out[i] = f(in[i]) for i < n, two at a time; an odd last element goes alone.
template <class F>
inline void mapPairs(const double* in, double* out, int n, F f) {
    int i = 0;
    for (; i + 2 <= n; i += 2) store2(out + i, f(load2(in + i)));
    if (i < n) out[i] = f(load1(in + i))[0];
}

// out[r] = f(net[r]) for r < n; out may equal net.
inline void activate(int code, const double* net, double* out, int n) {
    switch (code) {
    case kLogistic:
        mapPairs(net, out, n, [](v2d a) { return logistic(a); });
        break;
    case kTanh:
        mapPairs(net, out, n, [](v2d a) { return tanhRef(a); });
        break;
    case kBinary:
        mapPairs(net, out, n, [](v2d a) { return select((v2i)(a >= 0.5), splat(1.0), splat(-1.0)); });
        break;
    default:  // copy, linear
        if (out != net) std::memmove(out, net, sizeof(double) * n);
    }
}

}  // namespace kernels
}  // namespace evo
