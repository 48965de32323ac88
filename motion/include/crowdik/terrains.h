// crowdik/terrains.h: the built-in terrains (crowdik::motion), heightfields whose height
// depends on x only, for a crowd to walk along +x: a plane, stairs, a slope, the demo course,
// and any other profile, each a crowdik::Terrain (crowdik/humanoid.h).
#pragma once

#include <crowdik/humanoid.h>

#include <cstdint>
#include <functional>

namespace crowdik {

// Every built-in terrain spans x in [0, length] and z in [-depth/2, depth/2], sampled every
// `cell` metres (round(extent / cell) + 1 samples each way, at least 2), its origin at
// (0, 0, -depth/2).

// Any terrain whose height depends on x only: `height_at_x` is sampled at every sample's x.
Terrain ProfileTerrain(float length, float depth, float cell,
                       const std::function<float(float)>& height_at_x);
// Flat at `height`.
Terrain PlaneTerrain(float length, float depth, float cell, float height = 0.0f);
// Flat for `approach` metres, then `steps` steps of `rise` up and `run` deep, then flat.
Terrain StairsTerrain(float length, float depth, float cell, float approach, std::uint32_t steps,
                      float rise, float run);
// Flat for `approach` metres, then rising at `angle_degrees` until `length`.
Terrain SlopeTerrain(float length, float depth, float cell, float approach, float angle_degrees);
// The demo course, 16 m along +x and 4 m deep: flat, stairs up, a landing, a slope down, flat,
// a slope up.
Terrain CourseTerrain(float cell = 0.01f);

}  // namespace crowdik
