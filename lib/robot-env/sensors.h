// The robots' non-infrared senses: floor gradient, omnidirectional camera sectors with
// the blob size of another robot, and a simple laser range finder.
#pragma once
#include <vector>

#include "robot.h"
#include "scene.h"
#include "world.h"

namespace evo {

// Floor white at the arena's centre, darker outwards. Four sensors at 0.9 radius, at
// headings theta -/+ 0.0872 (front pair) and theta + pi -/+ 0.0872 (rear pair); each
// reads its distance from the centre over the half diagonal. Writes 5 values: the four
// deviations from their mean, 0.5 + 10 (v_k - mean), then the mean.
void ground_gradient(const World& world, const Robot& r, float out[5]);

// Eight 45-degree sectors centred at 22.5 + 45 k degrees of the bearing (counter-clockwise,
// relative to the heading) under which robot r sees `target`: a sector's activation falls
// linearly from 1 at its centre to 0 at 45 degrees away. Writes 8 values.
void camera_sectors(const Robot& r, const Robot& target, float out[8]);

// Apparent size of `target`: 2 (pi/2 - atan(d / r.radius)), d the centre distance.
double blob_size(const Robot& r, const Robot& target);

// n <= 8 sectors of 2 pi / n starting at -pi (relative to the heading); each reports the
// nearest wall or robot whose gap is under 100 mm as ((100 - gap) / 100)^3, else 0.
void laser(const Scene& scene, const std::vector<Robot>& robots, int index, int n, float* out);

}  // namespace evo
