// Vector and quaternion helpers of docs/ALGORITHM.md ("Helpers"), written out operation by
// operation so that shaders/fabrik_math.glsl computes the same bits. GLM supplies the types
// and the component-wise + - * /, never a builtin with its own evaluation order.
#pragma once

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include <cmath>

namespace crowdik::detail {

using Vec3 = glm::vec3;
using Quat = glm::vec4;  // (x, y, z, w), as in the kernel

inline constexpr float kTiny = 1e-12f;
inline const Quat kIdentity{0.0f, 0.0f, 0.0f, 1.0f};

inline Vec3 Xyz(Quat q) { return Vec3(q.x, q.y, q.z); }
inline Quat ToQuat(glm::quat q) { return Quat(q.x, q.y, q.z, q.w); }
inline glm::quat ToGlm(Quat q) { return glm::quat(q.w, q.x, q.y, q.z); }

// min and max as selects, the same in GLSL: its builtins may return either zero of -0 and +0.
inline float Min(float a, float b) { return b < a ? b : a; }
inline float Max(float a, float b) { return a < b ? b : a; }

inline float Dot3(Vec3 a, Vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }

// The z of the cross product of 2D vectors (a hinge's angles are 2D: cosine, sine).
inline float Cross2(float ax, float ay, float bx, float by) { return ax * by - ay * bx; }

inline Vec3 Cross3(Vec3 a, Vec3 b) {
  return Vec3(a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x);
}

inline float Length3(Vec3 v) { return std::sqrt(Dot3(v, v)); }

inline Vec3 SafeNormalize(Vec3 v, Vec3 fallback) {
  const float l = Length3(v);
  return l > kTiny ? v / l : fallback;
}

inline Vec3 AnyPerpendicular(Vec3 a) {
  return std::abs(a.x) < 0.9f ? SafeNormalize(Cross3(a, Vec3(1, 0, 0)), Vec3(0, 1, 0))
                              : SafeNormalize(Cross3(a, Vec3(0, 1, 0)), Vec3(1, 0, 0));
}

inline float QuatDot(Quat a, Quat b) { return a.x * b.x + a.y * b.y + a.z * b.z + a.w * b.w; }

inline Quat QuatNormalize(Quat q) {
  const float l = std::sqrt(QuatDot(q, q));
  return l > kTiny ? q / l : kIdentity;
}

inline Quat QuatConjugate(Quat q) { return Quat(-q.x, -q.y, -q.z, q.w); }

inline Quat QuatMul(Quat a, Quat b) {
  const Vec3 v = (Xyz(b) * a.w + Xyz(a) * b.w) + Cross3(Xyz(a), Xyz(b));
  return Quat(v, a.w * b.w - Dot3(Xyz(a), Xyz(b)));
}

inline Vec3 QuatRotate(Quat q, Vec3 v) {
  const Vec3 t = Cross3(Xyz(q), v) * 2.0f;
  return v + t * q.w + Cross3(Xyz(q), t);
}

inline Quat QuatNlerp(Quat a, Quat b, float s) {
  const Quat near_b = QuatDot(a, b) < 0.0f ? -b : b;
  return QuatNormalize(a * (1.0f - s) + near_b * s);
}

// Past a quarter turn (Cross3(a, b), 1 + c) cancels as b nears -a: the same quaternion is
// built from a + b, exact there (docs/ALGORITHM.md, Helpers).
inline Quat SwingBetween(Vec3 a, Vec3 b) {
  const float c = Dot3(a, b);
  if (c >= 0.0f) return QuatNormalize(Quat(Cross3(a, b), 1.0f + c));
  const Vec3 v = Cross3(a, a + b);
  const float vv = Dot3(v, v);
  if (vv <= 1e-20f) return Quat(AnyPerpendicular(a), 0.0f);
  return QuatNormalize(Quat(v, vv / (1.0f - c)));
}

}  // namespace crowdik::detail
