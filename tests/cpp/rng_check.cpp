// Checks the random numbers of lib/common against their definitions; run by tests/test_rng.py.
//   mt64: the same outputs as std::mt19937_64 for the same seeds.
//   gaussians(out, n): the same numbers as n calls of gaussian(), for every n <= 12,
//   across refills and rejected draws.
// Prints one line per failure and exits 1 if there was any.
#include <cstdio>
#include <cstring>
#include <random>

#include "mt64.h"
#include "rng.h"

int main() {
    int failures = 0;
    for (uint64_t seed : {0ULL, 1ULL, 5489ULL, 123456789ULL, 0xFFFFFFFFFFFFFFFFULL}) {
        std::mt19937_64 reference(seed);
        evo::Mt64 ours(seed);
        for (int i = 0; i < 1000000; ++i) {
            if (reference() != ours()) {
                std::printf("mt64 seed %llu: draw %d differs\n", (unsigned long long)seed, i);
                ++failures;
                break;
            }
        }
    }
    long rejected = 0;
    for (uint64_t seed = 1; seed <= 4; ++seed) {
        evo::Rng one(seed), batch(seed);
        for (int k = 0; k < 200000; ++k) {
            const int n = 1 + k % 12;
            double expected[12], got[12];
            for (int j = 0; j < n; ++j) expected[j] = one.gaussian();
            batch.gaussians(got, n);
            if (std::memcmp(expected, got, sizeof(double) * n) != 0) {
                std::printf("gaussians seed %llu: batch %d of %d differs\n", (unsigned long long)seed, k, n);
                ++failures;
                break;
            }
            // the two must still be at the same place: compare the next uniform draw
            if (one.uniform() != batch.uniform()) {
                std::printf("gaussians seed %llu: out of step after batch %d\n", (unsigned long long)seed, k);
                ++failures;
                break;
            }
            for (int j = 0; j < n; ++j) rejected += std::fabs(expected[j]) > 3.4426;  // tail draws
        }
    }
    std::printf("%d failures (%ld tail draws seen)\n", failures, rejected);
    return failures ? 1 : 0;
}
