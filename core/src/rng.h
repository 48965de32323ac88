// Seeded random numbers shared by the input generators (tests/support/scenarios.cpp,
// motion/crowd.cpp).
//
// Every number comes from splitmix64 and becomes a float by exact integer steps, so that the
// same seed gives the same numbers on every machine and compiler.
#pragma once

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>

#include <cmath>
#include <cstdint>

namespace crowdik::detail {

inline std::uint64_t Mix64(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

// splitmix64 (Steele, Lea, Flood, "Fast splittable pseudorandom number generators", 2014).
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : state_(seed) {}

  std::uint64_t Next() { return Mix64(state_ += 0x9E3779B97F4A7C15ull); }
  // [0, 1) in steps of 2^-24, so that every value is exact in a float.
  float Unit() { return static_cast<float>(Next() >> 40) * 0x1p-24f; }
  float Range(float lo, float hi) { return lo + (hi - lo) * Unit(); }
  // Uniform in [lo, hi]; the modulo bias is below 2^-32.
  std::uint32_t Between(std::uint32_t lo, std::uint32_t hi) {
    return lo + static_cast<std::uint32_t>(Next() % (std::uint64_t{hi} - lo + 1));
  }
  bool Chance(float p) { return Unit() < p; }

  // Every draw is named before it is combined with another: the order in which a call's
  // arguments or an operator's operands are evaluated is unspecified (GCC and Clang differ), so
  // `f(Range(), Range())` would give different batches on different compilers.
  glm::vec3 InCube() {
    const float x = Range(-1.0f, 1.0f);
    const float y = Range(-1.0f, 1.0f);
    const float z = Range(-1.0f, 1.0f);
    return glm::vec3(x, y, z);
  }
  // Uniform in the unit ball, by rejection (no trigonometry, so no libm differences).
  glm::vec3 InBall() {
    for (;;) {
      const glm::vec3 v = InCube();
      if (glm::dot(v, v) <= 1.0f) return v;
    }
  }
  glm::vec3 OnSphere() {
    for (;;) {
      const glm::vec3 v = InBall();
      const float l2 = glm::dot(v, v);
      if (l2 > 1e-4f) return v / std::sqrt(l2);
    }
  }
  // A uniformly random rotation: a point of the 4-ball, normalised.
  glm::quat Rotation() {
    for (;;) {
      const glm::vec3 xyz = InCube();
      const float w = Range(-1.0f, 1.0f);
      const glm::quat q(w, xyz.x, xyz.y, xyz.z);
      const float l2 = glm::dot(q, q);
      if (l2 > 1e-4f && l2 <= 1.0f) return q / std::sqrt(l2);
    }
  }
  // A rotation about +Y by a uniformly random angle: (cos, sin) of the half angle drawn as a
  // point of the unit circle.
  glm::quat TwistAboutUp() {
    for (;;) {
      const float c = Range(-1.0f, 1.0f), s = Range(-1.0f, 1.0f);
      const float l2 = c * c + s * s;
      if (l2 > 1e-4f && l2 <= 1.0f) {
        const float l = std::sqrt(l2);
        return glm::quat(c / l, 0.0f, s / l, 0.0f);
      }
    }
  }

 private:
  std::uint64_t state_;
};

}  // namespace crowdik::detail
