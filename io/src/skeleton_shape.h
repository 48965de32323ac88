// The shapes of a skeleton that the automatic role map reads (role_map.cpp): what a joint's
// name says (its side and kind), the skin's joints as a tree with their extents, and legs and
// arms found by name or by shape. Internal to crowdik::io.
#pragma once

#include "role_map_internal.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <initializer_list>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace crowdik::gltf::skeleton {

// ---- Names ----

enum class Kind {
  kOther,
  kPelvis,
  kSpine,
  kNeck,
  kHead,
  kUpLeg,
  kKnee,
  kFoot,
  kToe,
  kShoulder,
  kUpperArm,
  kForeArm,
  kHand,
  kTwist,   // twist and roll bones: never in a chain
  kFinger,  // never in a chain
};
enum class Side { kNone, kLeft, kRight };

struct Label {
  Kind kind = Kind::kOther;
  Side side = Side::kNone;
};

inline std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

inline bool EndsWith(const std::string& s, const std::string& end) {
  return s.size() >= end.size() && s.compare(s.size() - end.size(), end.size(), end) == 0;
}

// What a joint's name says: its side (Left/Right, L/R, .L/_l, l_/r_) and kind, after a
// namespace ("mixamorig:") and a deform prefix ("DEF-") are dropped.
inline Label LabelOf(const std::string& full) {
  std::string s = full;
  if (const auto colon = s.find_last_of(":|"); colon != std::string::npos) s = s.substr(colon + 1);
  for (const char* prefix : {"DEF-", "DEF_", "def_", "def-"})
    if (s.rfind(prefix, 0) == 0) s = s.substr(std::strlen(prefix));
  Label label;
  bool segment = false;  // Rigify's "thigh.L.001": a further segment of a bone
  if (s.size() > 4 && s[s.size() - 4] == '.' && std::isdigit(static_cast<unsigned char>(s.back())))
    segment = true, s = s.substr(0, s.size() - 4);
  std::string lower = Lower(s);
  const auto take = [&](Side side, std::size_t from, std::size_t length) {
    label.side = side;
    s = s.substr(from, length);
    lower = Lower(s);
  };
  if (lower.rfind("left", 0) == 0) {
    take(Side::kLeft, 4, std::string::npos);
  } else if (lower.rfind("right", 0) == 0) {
    take(Side::kRight, 5, std::string::npos);
  } else if (EndsWith(lower, "_left") || EndsWith(lower, ".left")) {
    take(Side::kLeft, 0, s.size() - 5);
  } else if (EndsWith(lower, "_right") || EndsWith(lower, ".right")) {
    take(Side::kRight, 0, s.size() - 6);
  } else if (lower.size() > 2 && (EndsWith(lower, ".l") || EndsWith(lower, "_l") ||
                                  EndsWith(lower, "-l") || EndsWith(lower, " l"))) {
    take(Side::kLeft, 0, s.size() - 2);
  } else if (lower.size() > 2 && (EndsWith(lower, ".r") || EndsWith(lower, "_r") ||
                                  EndsWith(lower, "-r") || EndsWith(lower, " r"))) {
    take(Side::kRight, 0, s.size() - 2);
  } else if (lower.size() > 2 && (lower.rfind("l_", 0) == 0 || lower.rfind("l.", 0) == 0 ||
                                  lower.rfind("l ", 0) == 0)) {
    take(Side::kLeft, 2, std::string::npos);
  } else if (lower.size() > 2 && (lower.rfind("r_", 0) == 0 || lower.rfind("r.", 0) == 0 ||
                                  lower.rfind("r ", 0) == 0)) {
    take(Side::kRight, 2, std::string::npos);
  } else if (s.size() > 2 && (s[0] == 'L' || s[0] == 'R') &&
             std::isupper(static_cast<unsigned char>(s[1])) &&
             std::islower(static_cast<unsigned char>(s[2]))) {
    take(s[0] == 'L' ? Side::kLeft : Side::kRight, 1, std::string::npos);
  }
  std::string base;  // letters only: "Spine_01" and "spine.002" are "spine"
  for (const char c : lower)
    if (std::isalpha(static_cast<unsigned char>(c))) base += c;
  const auto has = [&](const char* part) { return base.find(part) != std::string::npos; };
  if (has("twist") || has("roll")) return {Kind::kTwist, label.side};
  for (const char* finger : {"thumb", "index", "middle", "ring", "pinky", "little", "finger"})
    if (has(finger)) return {Kind::kFinger, label.side};
  if (has("end") || has("nub") || has("tip")) return {Kind::kOther, label.side};
  const bool sided = label.side != Side::kNone;
  const auto is = [&](std::initializer_list<const char*> names) {
    return std::any_of(names.begin(), names.end(), [&](const char* n) { return base == n; });
  };
  if (segment && sided) return {Kind::kTwist, label.side};
  if (!sided) {
    if (is({"hips", "pelvis", "hip"})) label.kind = Kind::kPelvis;
    if (is({"spine", "chest", "upperchest", "torso", "abdomen", "stomach"}))
      label.kind = Kind::kSpine;
    if (is({"neck"})) label.kind = Kind::kNeck;
    if (is({"head"})) label.kind = Kind::kHead;
    return label;
  }
  if (is({"upleg", "upperleg", "thigh", "hip", "femur"})) label.kind = Kind::kUpLeg;
  if (is({"leg", "lowerleg", "calf", "shin", "knee"})) label.kind = Kind::kKnee;
  if (is({"foot", "ankle"})) label.kind = Kind::kFoot;
  if (is({"toebase", "toe", "toes", "ball"})) label.kind = Kind::kToe;
  if (is({"shoulder", "clavicle", "collar"})) label.kind = Kind::kShoulder;
  if (is({"arm", "upperarm"})) label.kind = Kind::kUpperArm;
  if (is({"forearm", "lowerarm", "elbow"})) label.kind = Kind::kForeArm;
  if (is({"hand", "wrist"})) label.kind = Kind::kHand;
  return label;
}

// ---- The skeleton as a tree of skin joints ----

// The skin's joints as a tree: each joint's nearest joint above (helpers walked through).
struct Tree {
  const tinygltf::Model* m;
  const RestPose* pose;
  std::vector<int> up;                  // per node: the nearest skin joint above, -1 for none
  std::vector<std::vector<int>> below;  // per node: the skin joints whose `up` it is
  std::vector<Label> labels;            // per node
  std::vector<double> lowest, highest;  // per node: the extremes of y in its subtree (joints)
  std::vector<std::size_t> size;        // per node: the joints in its subtree

  std::string Name(int node) const { return NodeName(*m, static_cast<std::size_t>(node)); }
  glm::dvec3 At(int node) const { return Position(pose->world[static_cast<std::size_t>(node)]); }
  bool Below(int node, int ancestor) const {  // node is ancestor or below it
    for (int k = node; k >= 0; k = up[static_cast<std::size_t>(k)])
      if (k == ancestor) return true;
    return false;
  }
  const Label& LabelAt(int node) const { return labels[static_cast<std::size_t>(node)]; }
};

inline Tree MakeTree(const tinygltf::Model& m, const RestPose& pose) {
  const std::size_t n = m.nodes.size();
  Tree t{&m,
         &pose,
         std::vector<int>(n, -1),
         std::vector<std::vector<int>>(n),
         std::vector<Label>(n),
         std::vector<double>(n),
         std::vector<double>(n),
         std::vector<std::size_t>(n, 0)};
  for (std::size_t i = 0; i < n; ++i) {
    if (!pose.in_skin[i]) continue;
    t.labels[i] = LabelOf(NodeName(m, i));
    int k = pose.parent[i];
    while (k >= 0 && !pose.in_skin[static_cast<std::size_t>(k)])
      k = pose.parent[static_cast<std::size_t>(k)];
    t.up[i] = k;
    if (k >= 0) t.below[static_cast<std::size_t>(k)].push_back(static_cast<int>(i));
    t.lowest[i] = t.highest[i] = Position(pose.world[i]).y;
  }
  // Extremes and sizes, children before parents: walk up from every joint.
  for (std::size_t i = 0; i < n; ++i) {
    if (!pose.in_skin[i]) continue;
    const double y = t.lowest[i];
    std::size_t steps = 0;
    for (int k = static_cast<int>(i); k >= 0 && steps <= n;
         k = t.up[static_cast<std::size_t>(k)], ++steps) {
      const auto ku = static_cast<std::size_t>(k);
      t.lowest[ku] = std::min(t.lowest[ku], y);
      t.highest[ku] = std::max(t.highest[ku], y);
      t.size[ku] += 1;
    }
  }
  return t;
}

// The joint of `kind` and `side` at or below `from` (any joint of the skin when from < 0),
// the nearest to `from` by depth when there are several; -1 when none.
inline int FindNamed(const Tree& t, Kind kind, Side side, int from) {
  int best = -1;
  std::size_t best_depth = std::numeric_limits<std::size_t>::max();
  for (std::size_t i = 0; i < t.labels.size(); ++i) {
    if (!t.pose->in_skin[i] || t.labels[i].kind != kind || t.labels[i].side != side) continue;
    std::size_t depth = 0;
    int k = static_cast<int>(i);
    for (; k >= 0 && k != from; k = t.up[static_cast<std::size_t>(k)]) ++depth;
    if (from >= 0 && k != from) continue;
    if (depth < best_depth) best = static_cast<int>(i), best_depth = depth;
  }
  return best;
}

// The joints from `top` down to `bottom` (bottom below top), top first.
inline std::vector<int> PathDown(const Tree& t, int top, int bottom) {
  std::vector<int> path;
  for (int k = bottom; k >= 0; k = t.up[static_cast<std::size_t>(k)]) {
    path.push_back(k);
    if (k == top) break;
  }
  std::reverse(path.begin(), path.end());
  return path;
}

// From `from`, the child joint whose subtree `better` prefers, as long as there is one.
template <class Better>
inline std::vector<int> Follow(const Tree& t, int from, Better better) {
  std::vector<int> path = {from};
  for (int k = from;;) {
    int next = -1;
    for (const int c : t.below[static_cast<std::size_t>(k)]) {
      const Kind kind = t.LabelAt(c).kind;
      if (kind == Kind::kTwist || kind == Kind::kFinger) continue;
      if (next < 0 || better(c, next)) next = c;
    }
    if (next < 0 || path.size() > 64) return path;
    path.push_back(next);
    k = next;
  }
}

// ---- Legs, spine, arms ----

struct Leg {
  std::vector<int> chain;  // hip first, to the ankle and the toe where there is one
  int knee = -1, ankle = -1, toe = -1;
  bool named = false;
};

// A leg by name on `side`: its up-leg, knee and foot (the toe where there is one).
inline std::optional<Leg> NamedLeg(const Tree& t, Side side) {
  const int hip = FindNamed(t, Kind::kUpLeg, side, -1);
  if (hip < 0) return std::nullopt;
  const int knee = FindNamed(t, Kind::kKnee, side, hip);
  if (knee < 0) return std::nullopt;
  const int ankle = FindNamed(t, Kind::kFoot, side, knee);
  if (ankle < 0) return std::nullopt;
  const int toe = FindNamed(t, Kind::kToe, side, ankle);
  Leg leg;
  leg.named = true;
  leg.knee = knee, leg.ankle = ankle, leg.toe = toe;
  leg.chain = PathDown(t, hip, toe >= 0 ? toe : ankle);
  return leg;
}

// A leg by shape from the joint `top` that starts a branch going down: the path toward the
// lowest point; the hip where the first bone that goes down starts, the ankle where the first
// bone that goes more forward than down starts (low in the leg), the knee between them.
inline std::optional<Leg> ShapedLeg(const Tree& t, int top) {
  const std::vector<int> path = Follow(t, top, [&](int a, int b) {
    return t.lowest[static_cast<std::size_t>(a)] < t.lowest[static_cast<std::size_t>(b)];
  });
  const double top_y = t.At(top).y, low = t.lowest[static_cast<std::size_t>(top)];
  std::size_t hip = 0;
  while (hip + 1 < path.size()) {
    const glm::dvec3 bone = t.At(path[hip + 1]) - t.At(path[hip]);
    if (-bone.y > glm::length(glm::dvec2(bone.x, bone.z))) break;
    ++hip;
  }
  std::size_t ankle = path.size() - 1;
  for (std::size_t i = hip + 1; i + 1 < path.size(); ++i) {
    const glm::dvec3 bone = t.At(path[i + 1]) - t.At(path[i]);
    if (t.At(path[i]).y < top_y - 0.6 * (top_y - low) &&
        -bone.y < glm::length(glm::dvec2(bone.x, bone.z))) {
      ankle = i;
      break;
    }
  }
  if (ankle < hip + 2) return std::nullopt;  // a leg needs a knee between hip and ankle
  Leg leg;
  leg.chain.assign(path.begin() + static_cast<std::ptrdiff_t>(hip),
                   path.begin() + static_cast<std::ptrdiff_t>(std::min(ankle + 2, path.size())));
  leg.ankle = path[ankle];
  leg.toe = ankle + 1 < path.size() ? path[ankle + 1] : -1;
  const double mid = 0.5 * (t.At(path[hip]).y + t.At(path[ankle]).y);
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = hip + 1; i < ankle; ++i)
    if (std::abs(t.At(path[i]).y - mid) < best)
      best = std::abs(t.At(path[i]).y - mid), leg.knee = path[i];
  return leg;
}

// The lowest common joint above (or at) a and b.
inline int CommonAbove(const Tree& t, int a, int b) {
  for (int k = a; k >= 0; k = t.up[static_cast<std::size_t>(k)])
    if (t.Below(b, k)) return k;
  return -1;
}

struct Arm {
  std::vector<int> chain;  // upper arm, forearm, hand
  bool named = false;
};

// An arm by name on `side`, hanging below `chest`.
inline std::optional<Arm> NamedArm(const Tree& t, Side side, int chest) {
  const int upper = FindNamed(t, Kind::kUpperArm, side, chest);
  if (upper < 0 || upper == chest) return std::nullopt;
  const int fore = FindNamed(t, Kind::kForeArm, side, upper);
  if (fore < 0) return std::nullopt;
  const int hand = FindNamed(t, Kind::kHand, side, fore);
  if (hand < 0) return std::nullopt;
  return Arm{PathDown(t, upper, hand), true};
}

// An arm by shape from the branch `top` below the chest: toward the largest subtree (the
// fingers), the hand where the path ends or splits, the chain its last three joints.
inline std::optional<Arm> ShapedArm(const Tree& t, int top) {
  const std::vector<int> path = Follow(t, top, [&](int a, int b) {
    return t.size[static_cast<std::size_t>(a)] > t.size[static_cast<std::size_t>(b)];
  });
  std::size_t hand = path.size() - 1;
  for (std::size_t i = 0; i < path.size(); ++i)
    if (t.below[static_cast<std::size_t>(path[i])].size() >= 2) {
      hand = i;
      break;
    }
  if (hand < 2) return std::nullopt;
  return Arm{{path[hand - 2], path[hand - 1], path[hand]}, false};
}

}  // namespace crowdik::gltf::skeleton
