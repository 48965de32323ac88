// Helpers shared by the test files.
#pragma once

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdlib>

namespace crowdik::test {

// Off lavapipe a kernel may round `/` and `sqrt` differently or fuse operations
// (docs/ALGORITHM.md): the bound the kernels must meet there against the CPU reference is 1 mm
// of joint position and 1e-3 of a rotation component. Not yet measured on a GPU.
inline constexpr float kOtherDevicePositionBound = 1e-3f;
inline constexpr float kOtherDeviceRotationBound = 1e-3f;

// A test's crowd size n scaled by the environment's CROWDIK_TEST_SCALE (a number in (0, 1];
// unset or anything else: 1), at least 1: the sanitizer run of scripts/dev.sh test solves
// smaller crowds through the same test cases.
inline std::size_t Scaled(std::size_t n) {
  const char* text = std::getenv("CROWDIK_TEST_SCALE");
  const double scale = text ? std::atof(text) : 1.0;
  if (!(scale > 0.0 && scale <= 1.0)) return n;
  return std::max<std::size_t>(1, static_cast<std::size_t>(static_cast<double>(n) * scale));
}

inline bool Finite(glm::vec3 v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}
inline bool Finite(glm::quat q) {
  return std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z) && std::isfinite(q.w);
}

// Largest component difference of two rotations, either sign of b.
inline float QuatDifference(glm::quat a, glm::quat b) {
  const glm::vec4 d1 = glm::vec4(a.x, a.y, a.z, a.w) - glm::vec4(b.x, b.y, b.z, b.w);
  const glm::vec4 d2 = glm::vec4(a.x, a.y, a.z, a.w) + glm::vec4(b.x, b.y, b.z, b.w);
  const auto max_abs = [](glm::vec4 v) {
    return std::max({std::abs(v.x), std::abs(v.y), std::abs(v.z), std::abs(v.w)});
  };
  return std::min(max_abs(d1), max_abs(d2));
}

// How far a joint's change of rotation (its output rotation times the inverse of its input one,
// read normalised) carries its input bone (from the joint to the next) off its output bone: the
// distance of the two unit directions, in double. The solvers build every rotation so that it is
// 0 up to float rounding (docs/ALGORITHM.md, Rotations, CarryTail and BlendWithInput).
inline double BoneSwingError(glm::vec3 in_from, glm::vec3 in_to, glm::quat in_rotation,
                             glm::vec3 out_from, glm::vec3 out_to, glm::quat out_rotation) {
  const glm::dvec3 a = glm::normalize(glm::dvec3(in_to) - glm::dvec3(in_from));
  const glm::dvec3 b = glm::normalize(glm::dvec3(out_to) - glm::dvec3(out_from));
  const glm::dquat change =
      glm::dquat(out_rotation) * glm::conjugate(glm::normalize(glm::dquat(in_rotation)));
  return glm::length(change * a - b);
}

}  // namespace crowdik::test
