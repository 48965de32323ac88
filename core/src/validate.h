// The input checks both CPU solvers share (docs/ALGORITHM.md, "Validate" and
// "ValidateHumanoid"). The kernels have the same ones in
// shaders/validate.glsl, its twin.
#pragma once

#include "fabrik_math.h"

#include <algorithm>
#include <cmath>
#include <iterator>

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

// Hinge ends that are equal lock the joint; ends that are different but nearly equal could be a
// tiny arc or nearly a full turn, depending on a rounding, and are refused (HingeLimit never
// makes them).
inline bool AmbiguousHingeEnds(const JointLimit& l) {
  const float mx = l.hinge_min_cos, my = l.hinge_min_sin;
  const float Mx = l.hinge_max_cos, My = l.hinge_max_sin;
  if (mx == Mx && my == My) return false;
  return std::abs(mx * My - my * Mx) < 1e-6f && mx * Mx + my * My > 0.0f;
}

// A limit record the solvers can apply: known type bits, finite, unit axes and angle pairs.
inline bool ValidLimit(const JointLimit& l) {
  const std::uint32_t known = CROWDIK_LIMIT_HINGE | CROWDIK_LIMIT_CONE | CROWDIK_LIMIT_TWIST;
  const bool hinge = (l.type & CROWDIK_LIMIT_HINGE) != 0;
  const bool cone = (l.type & CROWDIK_LIMIT_CONE) != 0;
  const bool twist = (l.type & CROWDIK_LIMIT_TWIST) != 0;
  if ((l.type & ~known) != 0 || (hinge && cone)) return false;
  const float all[] = {l.hinge_min_cos,      l.hinge_min_sin,      l.hinge_max_cos,
                       l.hinge_max_sin,      l.cone_cos,           l.cone_sin,
                       l.twist_min_half_cos, l.twist_min_half_sin, l.twist_max_half_cos,
                       l.twist_max_half_sin};
  if (!Finite(l.axis_ls) || !Finite(l.reference_ls) ||
      !std::all_of(std::begin(all), std::end(all), [](float v) { return Finite(v); }))
    return false;
  if ((hinge || cone) && !Unit(l.axis_ls)) return false;
  if (hinge && (!Unit(l.reference_ls) || std::abs(Dot3(l.axis_ls, l.reference_ls)) > 1e-3f ||
                !UnitPair(l.hinge_min_cos, l.hinge_min_sin) ||
                !UnitPair(l.hinge_max_cos, l.hinge_max_sin) || AmbiguousHingeEnds(l)))
    return false;
  if (cone && !UnitPair(l.cone_cos, l.cone_sin)) return false;
  if (twist && (!UnitPair(l.twist_min_half_cos, l.twist_min_half_sin) ||
                !UnitPair(l.twist_max_half_cos, l.twist_max_half_sin) ||
                l.twist_min_half_cos < 0.0f || l.twist_max_half_cos < 0.0f))
    return false;
  return true;
}

}  // namespace crowdik::detail
