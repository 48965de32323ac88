// Vector and quaternion helpers of docs/ALGORITHM.md ("Helpers"), operation for operation the
// same as core/src/fabrik_math.h. No GLSL builtin with its own evaluation order
// (length, normalize, dot, cross, mix) is used: their lowering differs between drivers.
// Quaternions are vec4 (x, y, z, w). Every result is `precise` so that a GPU compiler neither
// fuses multiply-adds nor reorders (lavapipe does neither anyway).

const float kTiny = 1e-12;
const vec4 kIdentity = vec4(0.0, 0.0, 0.0, 1.0);

// min and max as selects, the same in C++: the builtins may return either zero of -0 and +0.
float Min(float a, float b) { return b < a ? b : a; }
float Max(float a, float b) { return a < b ? b : a; }

float Dot3(vec3 a, vec3 b) {
  precise float r = a.x * b.x + a.y * b.y + a.z * b.z;
  return r;
}

// The z of the cross product of 2D vectors (a hinge's angles are 2D: cosine, sine).
float Cross2(float ax, float ay, float bx, float by) {
  precise float r = ax * by - ay * bx;
  return r;
}

vec3 Cross3(vec3 a, vec3 b) {
  precise vec3 r = vec3(a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x);
  return r;
}

float Length3(vec3 v) {
  precise float r = sqrt(Dot3(v, v));
  return r;
}

vec3 SafeNormalize(vec3 v, vec3 fallback) {
  precise float l = Length3(v);
  precise vec3 r = l > kTiny ? v / l : fallback;
  return r;
}

vec3 AnyPerpendicular(vec3 a) {
  return abs(a.x) < 0.9 ? SafeNormalize(Cross3(a, vec3(1, 0, 0)), vec3(0, 1, 0))
                        : SafeNormalize(Cross3(a, vec3(0, 1, 0)), vec3(1, 0, 0));
}

float QuatDot(vec4 a, vec4 b) {
  precise float r = a.x * b.x + a.y * b.y + a.z * b.z + a.w * b.w;
  return r;
}

vec4 QuatNormalize(vec4 q) {
  precise float l = sqrt(QuatDot(q, q));
  precise vec4 r = l > kTiny ? q / l : kIdentity;
  return r;
}

vec4 QuatConjugate(vec4 q) { return vec4(-q.x, -q.y, -q.z, q.w); }

vec4 QuatMul(vec4 a, vec4 b) {
  precise vec3 v = (b.xyz * a.w + a.xyz * b.w) + Cross3(a.xyz, b.xyz);
  precise float w = a.w * b.w - Dot3(a.xyz, b.xyz);
  return vec4(v, w);
}

vec3 QuatRotate(vec4 q, vec3 v) {
  precise vec3 t = Cross3(q.xyz, v) * 2.0;
  precise vec3 r = v + t * q.w + Cross3(q.xyz, t);
  return r;
}

vec4 QuatNlerp(vec4 a, vec4 b, float s) {
  vec4 near_b = QuatDot(a, b) < 0.0 ? -b : b;
  precise vec4 r = a * (1.0 - s) + near_b * s;
  return QuatNormalize(r);
}

vec4 SwingBetween(vec3 a, vec3 b) {
  precise float c = Dot3(a, b);
  if (c >= 0.0) {
    precise float w = 1.0 + c;
    return QuatNormalize(vec4(Cross3(a, b), w));
  }
  precise vec3 h = a + b;
  precise vec3 v = Cross3(a, h);
  precise float vv = Dot3(v, v);
  if (vv <= 1e-20) return vec4(AnyPerpendicular(a), 0.0);
  precise float w = vv / (1.0 - c);
  return QuatNormalize(vec4(v, w));
}
