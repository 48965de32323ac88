// The input checks both CPU solvers share (docs/ALGORITHM.md, "Validate" and
// "ValidateHumanoid"). The kernels have the same ones in chain_stages.glsl.
#pragma once

#include "fabrik_math.h"

#include <cmath>

namespace crowdik::detail {

inline bool Finite(float v) { return std::isfinite(v); }
inline bool Finite(Vec3 v) { return Finite(v.x) && Finite(v.y) && Finite(v.z); }
inline bool Finite(glm::quat q) { return Finite(q.x) && Finite(q.y) && Finite(q.z) && Finite(q.w); }
// A position or direction whose squared length cannot overflow: |component| <= 1e9.
inline bool Coordinate(Vec3 v) {
  return Finite(v) && std::abs(v.x) <= 1e9f && std::abs(v.y) <= 1e9f && std::abs(v.z) <= 1e9f;
}
inline bool Weight(float w) { return Finite(w) && w >= 0.0f && w <= 1.0f; }
inline bool Unit(Vec3 v) { return std::abs(Dot3(v, v) - 1.0f) <= 1e-3f; }
inline bool Unit(glm::quat q) {
  const Quat v = ToQuat(q);
  return std::abs(QuatDot(v, v) - 1.0f) <= 1e-3f;
}
inline bool UnitPair(float c, float s) { return std::abs(c * c + s * s - 1.0f) <= 1e-3f; }

}  // namespace crowdik::detail
