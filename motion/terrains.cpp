// The built-in terrains of crowdik/terrains.h: heightfields that vary along x only (a plane,
// stairs, a slope, the demo course of stairs and slopes).
#include <crowdik/terrains.h>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace crowdik {

namespace {

constexpr float kDegree = std::numbers::pi_v<float> / 180.0f;

}  // namespace

Terrain ProfileTerrain(float length, float depth, float cell,
                       const std::function<float(float)>& height_at_x) {
  const auto samples = [cell](float extent) {
    return std::max(static_cast<std::uint32_t>(std::lround(extent / cell)) + 1u, 2u);
  };
  Terrain t;
  t.origin_ws = glm::vec3(0.0f, 0.0f, -0.5f * depth);
  t.cell = cell;
  t.samples_x = samples(length);
  t.samples_z = samples(depth);
  t.heights.resize(std::size_t{t.samples_x} * t.samples_z);
  for (std::uint32_t x = 0; x < t.samples_x; ++x) {
    const float h = height_at_x(static_cast<float>(x) * cell);
    for (std::uint32_t z = 0; z < t.samples_z; ++z) t.heights[std::size_t{z} * t.samples_x + x] = h;
  }
  return t;
}

namespace {

// Step k (1..steps) rises at approach + (k - 1) * run; the last tread is the top. Half a cell of
// slack puts a sample that lies on an edge, up to rounding, on the higher tread, so that every
// tread is the same number of samples deep whatever the rounding of x * cell.
float StairsHeight(float x, float cell, float approach, std::uint32_t steps, float rise,
                   float run) {
  const float climbed = std::floor((x - approach + 0.5f * cell) / run) + 1.0f;
  return rise * std::min(std::max(climbed, 0.0f), static_cast<float>(steps));
}

// The demo course, section by section along +x (metres, degrees).
constexpr float kCourseLength = 16.0f, kCourseDepth = 4.0f;
constexpr float kCourseApproach = 2.0f;
constexpr std::uint32_t kCourseSteps = 6;
constexpr float kCourseRise = 0.15f, kCourseRun = 0.30f;
constexpr float kCourseLanding = 1.5f;
constexpr float kCourseDownAngle = 12.0f, kCourseDownLength = 3.0f;
constexpr float kCourseFlat = 2.0f;
constexpr float kCourseUpAngle = 10.0f;

}  // namespace

Terrain PlaneTerrain(float length, float depth, float cell, float height) {
  return ProfileTerrain(length, depth, cell, [height](float) { return height; });
}

Terrain StairsTerrain(float length, float depth, float cell, float approach, std::uint32_t steps,
                      float rise, float run) {
  return ProfileTerrain(length, depth, cell,
                        [=](float x) { return StairsHeight(x, cell, approach, steps, rise, run); });
}

Terrain SlopeTerrain(float length, float depth, float cell, float approach, float angle_degrees) {
  const float tangent = std::tan(angle_degrees * kDegree);
  return ProfileTerrain(length, depth, cell,
                        [=](float x) { return std::max(x - approach, 0.0f) * tangent; });
}

Terrain CourseTerrain(float cell) {
  const float stairs_end = kCourseApproach + static_cast<float>(kCourseSteps) * kCourseRun;
  const float landing_end = stairs_end + kCourseLanding;
  const float down_end = landing_end + kCourseDownLength;
  const float flat_end = down_end + kCourseFlat;
  const float top = static_cast<float>(kCourseSteps) * kCourseRise;
  const float down = std::tan(kCourseDownAngle * kDegree);
  const float up = std::tan(kCourseUpAngle * kDegree);
  const float bottom = top - kCourseDownLength * down;
  return ProfileTerrain(kCourseLength, kCourseDepth, cell, [=](float x) {
    if (x < stairs_end)
      return StairsHeight(x, cell, kCourseApproach, kCourseSteps, kCourseRise, kCourseRun);
    if (x < landing_end) return top;
    if (x < down_end) return top - (x - landing_end) * down;
    if (x < flat_end) return bottom;
    return bottom + (x - flat_end) * up;
  });
}

}  // namespace crowdik
