#!/usr/bin/env python3
"""Coefficients of the exp polynomial in evonet_kernels.h (expClamped), by the Remez
exchange algorithm: the degree-11 polynomial p that minimises max |p(r) - e^r| / e^r on
|r| <= ln2/2, the range left after exp(x) = 2^k e^r. It needs mpmath, which the toolkit
does not depend on; the kernel holds its output:

    python3 lib/evonet/fit_exp.py [degree]

It prints the coefficients as doubles (the first two round to exactly 1) and the relative
error of the exact polynomial; evaluating it in double arithmetic adds about an ulp.
"""
import sys

import mpmath as mp

mp.mp.dps = 50


def remez(degree, half_width, iterations=30, grid=4000):
    n = degree + 2                                   # unknowns: coefficients and the error
    nodes = [half_width * mp.cos(mp.pi * (n - 1 - i) / (n - 1)) for i in range(n)]
    for _ in range(iterations):
        # p(x_i) - e^x_i = (-1)^i E e^x_i: the relative error alternates on the nodes
        a = mp.matrix(n, n)
        b = mp.matrix(n, 1)
        for i, x in enumerate(nodes):
            for j in range(degree + 1):
                a[i, j] = x ** j
            a[i, degree + 1] = (-1) ** i * mp.e ** x
            b[i] = mp.e ** x
        solution = mp.lu_solve(a, b)
        coeffs = [solution[j] for j in range(degree + 1)]
        error = abs(solution[degree + 1])

        def rel(x, coeffs=coeffs):
            return (mp.polyval(coeffs[::-1], x) - mp.e ** x) / mp.e ** x

        xs = [-half_width + 2 * half_width * k / grid for k in range(grid + 1)]
        vs = [rel(x) for x in xs]
        extrema = [xs[0]] + [xs[k] for k in range(1, grid)
                             if (vs[k] - vs[k - 1]) * (vs[k + 1] - vs[k]) <= 0] + [xs[-1]]
        if len(extrema) != n:                        # converged to the grid's resolution
            break
        nodes = extrema
    return coeffs, error


def main():
    degree = int(sys.argv[1]) if len(sys.argv) > 1 else 11
    coeffs, error = remez(degree, mp.log(2) / 2)
    print(f"degree {degree}: max relative error {mp.nstr(error, 3)}")
    for j, c in enumerate(coeffs):
        print(f"  c{j} = {float(c)!r}")


if __name__ == "__main__":
    main()
