// The NumPy buffers a task shares with the network (observations, actions, done flag).
// The Cython wrapper checks their dtype and length and keeps the arrays alive.
#pragma once
#include <algorithm>
#include <cstdint>

namespace evo {

struct TaskBuffers {
    float* obs = nullptr;
    const float* act = nullptr;
    int32_t* done = nullptr;
    bool ready() const { return obs && act && done; }
};

inline double clip(double v, double lo, double hi) { return std::min(std::max(v, lo), hi); }

}  // namespace evo
