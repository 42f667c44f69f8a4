// What the sensors and the collision test see in one episode: the arena's fixed objects
// (a World, read-only and shared by every episode of a task) followed by the objects the
// episode placed (its own, e.g. ErDiscrim's cylinder). Object i of the scene is the
// arena's i-th, then the placed ones in order; collision codes use this numbering.
#pragma once
#include "world.h"

namespace evo {

struct Scene {
    const World* arena;
    const Object* placed = nullptr;
    int nplaced = 0;

    Scene(const World& world) : arena(&world) {}  // a world alone (nothing placed)
    Scene(const World& world, const Object* placed_, int nplaced_)
        : arena(&world), placed(placed_), nplaced(nplaced_) {}

    int size() const { return static_cast<int>(arena->objects.size()) + nplaced; }
    // f(index, object) for every object, in scene order
    template <class F>
    void for_each(F&& f) const {
        const int nfixed = static_cast<int>(arena->objects.size());
        for (int i = 0; i < nfixed; ++i) f(i, arena->objects[i]);
        for (int j = 0; j < nplaced; ++j) f(nfixed + j, placed[j]);
    }
};

}  // namespace evo
