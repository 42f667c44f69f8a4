// MT19937-64, the 64-bit Mersenne Twister: the same generator as std::mt19937_64 (same
// seeding, same outputs to the bit), with a faster refill of its state.
//
// libstdc++ refills the 312 words with a branch on a random bit of each word, which the
// CPU mispredicts half the time; this refill selects the twist constant with a mask and
// is written in loops the compiler vectorises. A network or task draws a few numbers per
// step, so the refill was most of their random-number cost.
// It is a UniformRandomBitGenerator, so the <random> distributions accept it.
#pragma once
#include <cstdint>

namespace evo {

class Mt64 {
public:
    using result_type = uint64_t;
    static constexpr int kWords = 312, kShift = 156;
    static constexpr result_type default_seed = 5489u;

    explicit Mt64(result_type s = default_seed) { seed(s); }

    // std::mersenne_twister_engine::seed(value): x0 = s, x_i = f (x_{i-1} ^ x_{i-1} >> 62) + i
    void seed(result_type s) {
        x_[0] = s;
        for (int i = 1; i < kWords; ++i)
            x_[i] = 6364136223846793005ULL * (x_[i - 1] ^ (x_[i - 1] >> 62)) + static_cast<uint64_t>(i);
        next_ = kWords;
    }

    static constexpr result_type min() { return 0; }
    static constexpr result_type max() { return ~result_type(0); }

    result_type operator()() {
        if (next_ >= kWords) refill();
        return temper(x_[next_++]);
    }

    // The words of the next n outputs, left in place (temper(word) is the output), or
    // null when fewer than n remain before a refill; skip(k <= n) then takes k of them.
    // For callers that compute several draws at once and may keep only the first ones.
    const uint64_t* peek(int n) const { return next_ + n <= kWords ? x_ + next_ : nullptr; }
    void skip(int k) { next_ += k; }

    static uint64_t temper(uint64_t z) {
        z ^= (z >> 29) & 0x5555555555555555ULL;
        z ^= (z << 17) & 0x71D67FFFEDA60000ULL;
        z ^= (z << 37) & 0xFFF7EEE000000000ULL;
        return z ^ (z >> 43);
    }

private:
    // The top 33 bits of `word` joined to the low 31 of `next`, shifted, the twist
    // constant xor-ed when the joined value is odd, all xor-ed onto `far`.
    static uint64_t twist(uint64_t word, uint64_t next, uint64_t far) {
        const uint64_t upper = ~uint64_t(0) << 31;
        const uint64_t y = (word & upper) | (next & ~upper);
        return far ^ (y >> 1) ^ ((uint64_t(0) - (y & 1)) & 0xB5026F5AA96619E9ULL);
    }

    void refill() {
        // In place, in index order as the standard defines it: word i reads word i + 1
        // (not yet renewed) and word i + 156 (i < 156: old; otherwise renewed, i - 156).
        for (int i = 0; i < kWords - kShift; ++i) x_[i] = twist(x_[i], x_[i + 1], x_[i + kShift]);
        for (int i = kWords - kShift; i < kWords - 1; ++i)
            x_[i] = twist(x_[i], x_[i + 1], x_[i + kShift - kWords]);
        x_[kWords - 1] = twist(x_[kWords - 1], x_[0], x_[kShift - 1]);
        next_ = 0;
    }

    uint64_t x_[kWords];
    int next_;
};

}  // namespace evo
