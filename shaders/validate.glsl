// The input checks of docs/ALGORITHM.md ("Validate", "ValidateHumanoid") that both kernels
// share, the same as core/src/validate.h, its twin. Included by chain_solver.glsl;
// the includer defines V3 (a record's float[3] as a vec3).

// By the bits (exponent not all ones): isnan/isinf may be folded away by a driver that assumes
// finite math.
bool Finite(float v) { return (floatBitsToUint(v) & 0x7f800000u) != 0x7f800000u; }
bool Finite(vec3 v) { return Finite(v.x) && Finite(v.y) && Finite(v.z); }
// A position or direction whose squared length cannot overflow: |component| <= 1e9.
bool Coordinate(vec3 v) {
  return Finite(v) && abs(v.x) <= 1e9 && abs(v.y) <= 1e9 && abs(v.z) <= 1e9;
}
bool Finite(vec4 v) { return Finite(v.xyz) && Finite(v.w); }
bool Weight(float w) { return Finite(w) && w >= 0.0 && w <= 1.0; }
bool Unit(vec3 v) { return abs(Dot3(v, v) - 1.0) <= 1e-3; }
bool Unit(vec4 q) { return abs(QuatDot(q, q) - 1.0) <= 1e-3; }
bool UnitPair(float c, float s) {
  precise float r = c * c + s * s - 1.0;
  return abs(r) <= 1e-3;
}

// Equal hinge ends lock the joint; different but nearly equal ends are refused.
bool AmbiguousHingeEnds(JointLimit l) {
  float mx = l.hinge_min_cos, my = l.hinge_min_sin;
  float Mx = l.hinge_max_cos, My = l.hinge_max_sin;
  if (mx == Mx && my == My) return false;
  precise float along = mx * Mx + my * My;
  return abs(Cross2(mx, my, Mx, My)) < 1e-6 && along > 0.0;
}

bool ValidLimit(JointLimit l) {
  const uint known = CROWDIK_LIMIT_HINGE | CROWDIK_LIMIT_CONE | CROWDIK_LIMIT_TWIST;
  bool hinge = (l.type & CROWDIK_LIMIT_HINGE) != 0u;
  bool cone = (l.type & CROWDIK_LIMIT_CONE) != 0u;
  bool twist = (l.type & CROWDIK_LIMIT_TWIST) != 0u;
  if ((l.type & ~known) != 0u || (hinge && cone)) return false;
  if (!Finite(V3(l.axis_ls)) || !Finite(V3(l.reference_ls)) ||
      !Finite(vec4(l.hinge_min_cos, l.hinge_min_sin, l.hinge_max_cos, l.hinge_max_sin)) ||
      !Finite(vec4(l.cone_cos, l.cone_sin, l.twist_min_half_cos, l.twist_min_half_sin)) ||
      !Finite(l.twist_max_half_cos) || !Finite(l.twist_max_half_sin))
    return false;
  if ((hinge || cone) && !Unit(V3(l.axis_ls))) return false;
  if (hinge && (!Unit(V3(l.reference_ls)) || abs(Dot3(V3(l.axis_ls), V3(l.reference_ls))) > 1e-3 ||
                !UnitPair(l.hinge_min_cos, l.hinge_min_sin) ||
                !UnitPair(l.hinge_max_cos, l.hinge_max_sin) || AmbiguousHingeEnds(l)))
    return false;
  if (cone && !UnitPair(l.cone_cos, l.cone_sin)) return false;
  if (twist && (!UnitPair(l.twist_min_half_cos, l.twist_min_half_sin) ||
                !UnitPair(l.twist_max_half_cos, l.twist_max_half_sin) ||
                l.twist_min_half_cos < 0.0 || l.twist_max_half_cos < 0.0))
    return false;
  return true;
}
