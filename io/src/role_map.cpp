// The automatic role map (crowdik/role_map.h, role_map_internal.h): a skin's rest pose from its
// inverse bind matrices, its size, and the pelvis, legs, spine and arms found by the joints'
// names (Mixamo, Unreal's mannequin, Rigify, plain names, either side's spellings) or, where
// names say nothing, by the skeleton's shape at rest (the pelvis where two legs that go down
// and a spine that goes up meet). Poles, limits and grounding are those of the committed tall
// test character's role map, lengths scaled by the leg; heel and toe come from the skinned
// mesh's foot vertices, or from the bones. Also what `crowdik inspect` reports of a file.
#include <crowdik/character.h>
#include <crowdik/role_map.h>
#include <crowdik/scene.h>

#include "gltf_checks.h"
#include "role_map_internal.h"

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <numbers>
#include <optional>

namespace crowdik {

namespace gltf {

using json_reader::ReadError;

namespace {

// ---- Accessors of any component type (inverse bind matrices, joints, weights) ----

// The elements of accessor `index`, `components` numbers each (1 SCALAR, 4 VEC4, 16 MAT4), of
// float or unsigned integer components (normalised when the accessor says so), every range
// checked.
std::vector<double> ReadNumbers(const tinygltf::Model& m, int index, int components,
                                const std::string& what) {
  if (index < 0 || static_cast<std::size_t>(index) >= m.accessors.size())
    throw ReadError(what + " names accessor " + std::to_string(index) + ", which does not exist");
  const tinygltf::Accessor& a = m.accessors[static_cast<std::size_t>(index)];
  const int type = components == 1    ? TINYGLTF_TYPE_SCALAR
                   : components == 4  ? TINYGLTF_TYPE_VEC4
                   : components == 16 ? TINYGLTF_TYPE_MAT4
                                      : -1;
  std::size_t size = 0;
  if (a.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT) size = 4;
  if (a.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE) size = 1;
  if (a.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT) size = 2;
  if (a.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT) size = 4;
  if (a.type != type || size == 0)
    throw ReadError(what + ": accessor " + std::to_string(index) + " is not of the type it needs");
  if (a.sparse.isSparse) throw ReadError(what + ": sparse accessors are not read");
  if (a.bufferView < 0 || static_cast<std::size_t>(a.bufferView) >= m.bufferViews.size())
    throw ReadError(what + ": accessor " + std::to_string(index) + " has no buffer view");
  const tinygltf::BufferView& v = m.bufferViews[static_cast<std::size_t>(a.bufferView)];
  if (v.buffer < 0 || static_cast<std::size_t>(v.buffer) >= m.buffers.size())
    throw ReadError(what + ": buffer view " + std::to_string(a.bufferView) + " has no buffer");
  const std::vector<unsigned char>& buffer = m.buffers[static_cast<std::size_t>(v.buffer)].data;
  const std::size_t element = size * static_cast<std::size_t>(components);
  const std::size_t stride = v.byteStride != 0 ? v.byteStride : element;
  const std::uint64_t count = a.count;
  const std::uint64_t need =
      count == 0 ? 0 : static_cast<std::uint64_t>(a.byteOffset) + stride * (count - 1) + element;
  if (stride < element || count > (std::uint64_t{1} << 26) || need > v.byteLength ||
      v.byteOffset > buffer.size() || v.byteLength > buffer.size() - v.byteOffset)
    throw ReadError(what + ": accessor " + std::to_string(index) +
                    " reads past its buffer view or buffer");
  const unsigned char* data = buffer.data() + v.byteOffset + a.byteOffset;
  std::vector<double> out(static_cast<std::size_t>(count) * static_cast<std::size_t>(components));
  for (std::size_t i = 0; i < count; ++i)
    for (std::size_t k = 0; k < static_cast<std::size_t>(components); ++k) {
      const unsigned char* p = data + i * stride + k * size;
      double value = 0.0;
      if (a.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT) {
        float f;
        std::memcpy(&f, p, 4);
        value = f;
      } else {
        std::uint32_t u = 0;
        for (std::size_t b = 0; b < size; ++b) u |= static_cast<std::uint32_t>(p[b]) << (8 * b);
        value = u;
        if (a.normalized) value /= size == 1 ? 255.0 : size == 2 ? 65535.0 : 4294967295.0;
      }
      out[i * static_cast<std::size_t>(components) + k] = value;
    }
  return out;
}

glm::dvec3 Position(const glm::dmat4& m) { return glm::dvec3(m[3]); }

double UniformScale(const glm::dmat4& m) {
  const glm::dmat3 r(m);
  return (glm::length(r[0]) + glm::length(r[1]) + glm::length(r[2])) / 3.0;
}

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

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool EndsWith(const std::string& s, const std::string& end) {
  return s.size() >= end.size() && s.compare(s.size() - end.size(), end.size(), end) == 0;
}

// What a joint's name says: its side (Left/Right, L/R, .L/_l, l_/r_) and kind, after a
// namespace ("mixamorig:") and a deform prefix ("DEF-") are dropped.
Label LabelOf(const std::string& full) {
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

Tree MakeTree(const tinygltf::Model& m, const RestPose& pose) {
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
int FindNamed(const Tree& t, Kind kind, Side side, int from) {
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
std::vector<int> PathDown(const Tree& t, int top, int bottom) {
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
std::vector<int> Follow(const Tree& t, int from, Better better) {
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
std::optional<Leg> NamedLeg(const Tree& t, Side side) {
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
std::optional<Leg> ShapedLeg(const Tree& t, int top) {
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
int CommonAbove(const Tree& t, int a, int b) {
  for (int k = a; k >= 0; k = t.up[static_cast<std::size_t>(k)])
    if (t.Below(b, k)) return k;
  return -1;
}

struct Arm {
  std::vector<int> chain;  // upper arm, forearm, hand
  bool named = false;
};

// An arm by name on `side`, hanging below `chest`.
std::optional<Arm> NamedArm(const Tree& t, Side side, int chest) {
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
std::optional<Arm> ShapedArm(const Tree& t, int top) {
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

// ---- The skinned mesh ----

struct FootShape {
  double lowest = std::numeric_limits<double>::infinity();  // y of its lowest vertex
  double back = std::numeric_limits<double>::infinity();    // least, then most, forward
  double ahead = -std::numeric_limits<double>::infinity();
  bool any = false;
};

struct MeshShape {
  double lowest = std::numeric_limits<double>::infinity();
  double highest = -std::numeric_limits<double>::infinity();
  bool any = false;
};

// The skin's mesh vertices at the bind pose: their extent, and per foot (the joints below each
// leg's ankle) the lowest and the extent along `forward` of the vertices it moves most.
// A primitive that needs an extension crowdik does not decode (Draco) is skipped with a note.
MeshShape ReadMesh(const Tree& t, std::size_t skin, const glm::dvec3& forward,
                   const std::vector<const Leg*>& legs, std::vector<FootShape>& feet,
                   std::vector<std::string>& notes) {
  const tinygltf::Model& m = *t.m;
  MeshShape shape;
  feet.assign(legs.size(), FootShape{});
  const std::vector<int>& joints = m.skins[skin].joints;
  std::vector<int> foot_of(m.nodes.size(), -1);  // per node: which foot moves with it
  for (std::size_t l = 0; l < legs.size(); ++l)
    for (std::size_t i = 0; i < m.nodes.size(); ++i)
      if (t.pose->in_skin[i] && t.Below(static_cast<int>(i), legs[l]->ankle))
        foot_of[i] = static_cast<int>(l);
  for (std::size_t n = 0; n < m.nodes.size(); ++n) {
    const tinygltf::Node& node = m.nodes[n];
    if (node.skin != static_cast<int>(skin) || node.mesh < 0 ||
        static_cast<std::size_t>(node.mesh) >= m.meshes.size())
      continue;
    const tinygltf::Mesh& mesh = m.meshes[static_cast<std::size_t>(node.mesh)];
    for (const tinygltf::Primitive& p : mesh.primitives) {
      if (p.extensions.count("KHR_draco_mesh_compression")) {
        notes.push_back("mesh '" + (mesh.name.empty() ? NodeName(m, n) : mesh.name) +
                        "' is compressed with KHR_draco_mesh_compression, which crowdik does not "
                        "decode: it was skipped, and the skeleton alone was measured");
        continue;
      }
      const auto position = p.attributes.find("POSITION");
      const auto joint = p.attributes.find("JOINTS_0");
      const auto weight = p.attributes.find("WEIGHTS_0");
      if (position == p.attributes.end() || joint == p.attributes.end() ||
          weight == p.attributes.end())
        continue;
      const std::vector<glm::vec3> v = ReadVec3(m, position->second, "glTF mesh POSITION");
      const std::vector<double> j = ReadNumbers(m, joint->second, 4, "glTF mesh JOINTS_0");
      const std::vector<double> w = ReadNumbers(m, weight->second, 4, "glTF mesh WEIGHTS_0");
      if (j.size() != 4 * v.size() || w.size() != 4 * v.size())
        throw ReadError("glTF mesh '" + mesh.name +
                        "' has JOINTS_0 or WEIGHTS_0 of another count than its POSITION");
      for (std::size_t i = 0; i < v.size(); ++i) {
        const glm::dvec3 at =
            Position(t.pose->bind_space * glm::translate(glm::dmat4(1.0), glm::dvec3(v[i])));
        if (!std::isfinite(at.x) || !std::isfinite(at.y) || !std::isfinite(at.z)) continue;
        shape.any = true;
        shape.lowest = std::min(shape.lowest, at.y);
        shape.highest = std::max(shape.highest, at.y);
        std::size_t most = 0;
        for (std::size_t k = 1; k < 4; ++k)
          if (w[4 * i + k] > w[4 * i + most]) most = k;
        const double index = j[4 * i + most];
        if (!(w[4 * i + most] > 0.0) || index >= static_cast<double>(joints.size())) continue;
        const int node_of = joints[static_cast<std::size_t>(index)];
        if (node_of < 0 || static_cast<std::size_t>(node_of) >= m.nodes.size()) continue;
        const int foot = foot_of[static_cast<std::size_t>(node_of)];
        if (foot < 0) continue;
        FootShape& f = feet[static_cast<std::size_t>(foot)];
        const double along = glm::dot(at, forward);
        f.any = true;
        f.lowest = std::min(f.lowest, at.y);
        f.back = std::min(f.back, along);
        f.ahead = std::max(f.ahead, along);
      }
    }
  }
  return shape;
}

// The skeleton's height (the mesh's extent, or the joints' above the ground they stand on),
// its units (the scale of the node above its top joint), and the feet's shapes. Returns the
// floor's height. A mesh that cannot be read is noted and the joints alone measured.
double MeasureSize(const Tree& t, std::size_t skin, const glm::dvec3& forward,
                   const std::vector<const Leg*>& legs, std::vector<FootShape>& feet,
                   Measures& measures, std::vector<std::string>& notes) {
  const tinygltf::Model& m = *t.m;
  MeshShape mesh;
  try {
    mesh = ReadMesh(t, skin, forward, legs, feet, notes);
  } catch (const ReadError& e) {
    notes.push_back("the skin's mesh could not be read (" + e.error.message +
                    "): the skeleton alone was measured");
    mesh = MeshShape{};
    feet.assign(legs.size(), FootShape{});
  }
  double lowest = std::numeric_limits<double>::infinity(), highest = -lowest;
  for (const int j : m.skins[skin].joints)
    lowest = std::min(lowest, t.At(j).y), highest = std::max(highest, t.At(j).y);
  double floor = lowest;
  if (mesh.any) {
    floor = std::min(mesh.lowest, lowest), highest = std::max(highest, mesh.highest);
  } else if (lowest >= 0.0 && lowest < 0.1 * (highest - lowest)) {
    floor = 0.0;  // a skeleton standing on the file's ground, its toes' joints just above it
  }
  measures.height = highest - floor;
  measures.from_mesh = mesh.any;
  for (const int j : m.skins[skin].joints)
    if (t.up[static_cast<std::size_t>(j)] < 0) {
      const int above = t.pose->parent[static_cast<std::size_t>(j)];
      if (above >= 0) measures.units = UniformScale(t.pose->world[static_cast<std::size_t>(above)]);
      break;
    }
  return floor;
}

// ---- The committed tall character's role map, as defaults for a human ----

constexpr double kTallLeg = 0.94;  // tall.gltf's hip to ankle, metres: the lengths below are its

// Lengths and directions rounded to a millionth (of a metre, in the file's world) for the
// document a person reads; the reader takes them as written.
double Round(double x) { return std::round(x * 1e6) / 1e6 + 0.0; }

json Vec(const glm::dvec3& v) { return json::array({Round(v.x), Round(v.y), Round(v.z)}); }

}  // namespace

std::span<const std::uint8_t> WithoutDracoIndices(std::span<const std::uint8_t> file,
                                                  std::string& storage) {
  const std::string_view text(reinterpret_cast<const char*>(file.data()), file.size());
  if (text.find("KHR_draco_mesh_compression") == std::string_view::npos) return file;
  json doc;
  std::string_view chunk;
  try {
    chunk = GltfJson(file);
    CheckNesting(chunk);
    doc = json::parse(chunk);
  } catch (...) {
    return file;  // the reader that follows says what is wrong with it
  }
  bool changed = false;
  if (doc.contains("meshes") && doc["meshes"].is_array())
    for (json& mesh : doc["meshes"]) {
      if (!mesh.is_object() || !mesh.contains("primitives") || !mesh["primitives"].is_array())
        continue;
      for (json& p : mesh["primitives"])
        if (p.is_object() && p.contains("extensions") && p["extensions"].is_object() &&
            p["extensions"].contains("KHR_draco_mesh_compression") && p.contains("indices")) {
          p.erase("indices");
          changed = true;
        }
    }
  if (!changed) return file;
  std::string rebuilt = doc.dump(-1, ' ', false, json::error_handler_t::replace);
  const bool binary = file.size() >= 20 && text.substr(0, 4) == "glTF";
  if (!binary) {
    storage = std::move(rebuilt);
  } else {
    while (rebuilt.size() % 4 != 0) rebuilt += ' ';
    const std::size_t rest_at = 20 + chunk.size();  // the chunks after the JSON chunk, as they are
    const std::string_view rest =
        rest_at <= text.size() ? text.substr(rest_at) : std::string_view();
    const auto word = [](std::uint32_t v) {
      std::string w(4, '\0');
      for (int b = 0; b < 4; ++b) w[static_cast<std::size_t>(b)] = static_cast<char>(v >> (8 * b));
      return w;
    };
    storage =
        "glTF" + word(2) + word(static_cast<std::uint32_t>(20 + rebuilt.size() + rest.size())) +
        word(static_cast<std::uint32_t>(rebuilt.size())) + "JSON" + rebuilt + std::string(rest);
  }
  return {reinterpret_cast<const std::uint8_t*>(storage.data()), storage.size()};
}

glm::dquat ToCrowdik(const std::string& forward) {
  const double quarter = std::numbers::pi / 2.0;
  const glm::dvec3 up(0.0, 1.0, 0.0);
  if (forward == "+z") return glm::dquat(1.0, 0.0, 0.0, 0.0);
  if (forward == "-z") return glm::angleAxis(2.0 * quarter, up);
  if (forward == "+x") return glm::angleAxis(-quarter, up);
  if (forward == "-x") return glm::angleAxis(quarter, up);
  throw ReadError("role map forward must be +z, -z, +x or -x, not '" + forward + "'");
}

RestPose ReadRestPose(const tinygltf::Model& m, std::size_t skin_index, bool node_pose) {
  RestPose p;
  p.world = WorldMatrices(m, p.parent);
  p.in_skin.assign(m.nodes.size(), 0);
  const tinygltf::Skin& skin = m.skins[skin_index];
  for (const int j : skin.joints) {
    if (j < 0 || static_cast<std::size_t>(j) >= m.nodes.size())
      throw ReadError("glTF skin " + std::to_string(skin_index) + " names node " +
                      std::to_string(j) + ", which does not exist");
    p.in_skin[static_cast<std::size_t>(j)] = 1;
  }
  if (skin.inverseBindMatrices < 0 || skin.joints.empty()) return p;
  // A node pose whose joints are not turned and evenly scaled frames (an uneven or mirrored
  // scale, a joint beyond float) is kept: the reader refuses it, naming the joint, as it
  // refuses such a joint in a clip, which poses the nodes.
  for (const int j : skin.joints) {
    try {
      JointFrame(p.world[static_cast<std::size_t>(j)], "", "");
    } catch (const ReadError&) {
      return p;
    }
    if (!std::isfinite(Position(p.world[static_cast<std::size_t>(j)]).x) ||
        !std::isfinite(Position(p.world[static_cast<std::size_t>(j)]).y) ||
        !std::isfinite(Position(p.world[static_cast<std::size_t>(j)]).z))
      return p;
  }
  const std::vector<double> ibm =
      ReadNumbers(m, skin.inverseBindMatrices, 16,
                  "glTF skin " + std::to_string(skin_index) + " inverseBindMatrices");
  if (ibm.size() < 16 * skin.joints.size())
    throw ReadError("glTF skin " + std::to_string(skin_index) +
                    " has fewer inverse bind matrices than joints");
  std::vector<glm::dmat4> bind(skin.joints.size());
  for (std::size_t j = 0; j < skin.joints.size(); ++j) {
    glm::dmat4 inverse_bind;
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r)
        inverse_bind[c][r] = ibm[16 * j + static_cast<std::size_t>(c * 4 + r)];
    bind[j] = glm::inverse(inverse_bind);
  }
  // The space the matrices are in: the file's world, or the skeleton's parent's (the parent of
  // the first joint whose parent is no joint), whichever puts the joints nearer their nodes.
  glm::dmat4 space_parent(1.0);
  for (const int j : skin.joints) {
    const int up = p.parent[static_cast<std::size_t>(j)];
    if (up < 0 || !p.in_skin[static_cast<std::size_t>(up)]) {
      if (up >= 0) space_parent = p.world[static_cast<std::size_t>(up)];
      break;
    }
  }
  glm::dvec3 lo(std::numeric_limits<double>::infinity()), hi(-lo);
  for (const int j : skin.joints) {
    lo = glm::min(lo, Position(p.world[static_cast<std::size_t>(j)]));
    hi = glm::max(hi, Position(p.world[static_cast<std::size_t>(j)]));
  }
  const double size = std::isfinite(glm::length(hi - lo)) ? glm::length(hi - lo) : 0.0;
  const auto gap = [&](const glm::dmat4& space, int& where) {
    double most = 0.0;
    for (std::size_t j = 0; j < skin.joints.size(); ++j) {
      const double d = glm::length(Position(space * bind[j]) -
                                   Position(p.world[static_cast<std::size_t>(skin.joints[j])]));
      if (!std::isfinite(d)) return std::numeric_limits<double>::infinity();
      if (d > most) most = d, where = skin.joints[j];
    }
    return most;
  };
  int where_world = -1, where_parent = -1;
  const double in_world = gap(glm::dmat4(1.0), where_world);
  const double in_parent = gap(space_parent, where_parent);
  const bool world_space = !(in_parent < in_world);
  p.bind_space = world_space ? glm::dmat4(1.0) : space_parent;
  p.gap = world_space ? in_world : in_parent;
  p.gap_node = world_space ? where_world : where_parent;
  if (!std::isfinite(p.gap))
    throw ReadError("glTF skin " + std::to_string(skin_index) +
                    " has inverse bind matrices that cannot be inverted");
  // Joint frames compared as well as places: a joint turned in place is another pose.
  double turned = 0.0;
  for (std::size_t j = 0; j < skin.joints.size(); ++j) {
    const glm::dmat4 a = p.bind_space * bind[j];
    const glm::dmat4& b = p.world[static_cast<std::size_t>(skin.joints[j])];
    const double s = std::max(UniformScale(b), 1e-300);
    for (int c = 0; c < 3; ++c) turned = std::max(turned, glm::length(a[c] - b[c]) / s);
  }
  if (p.gap <= 1e-6 * size && turned <= 1e-6) {
    p.gap = 0.0, p.gap_node = -1;
    p.from_bind = true;
    return p;  // the same pose: the node pose's matrices, without the inverse's rounding
  }
  if (node_pose) return p;
  for (std::size_t j = 0; j < skin.joints.size(); ++j)
    p.world[static_cast<std::size_t>(skin.joints[j])] = p.bind_space * bind[j];
  p.from_bind = true;
  return p;
}

Inferred InferRoleMap(const tinygltf::Model& m, std::size_t skin, const RestPose& pose) {
  const Tree t = MakeTree(m, pose);
  Inferred out;
  std::vector<int> tops;  // joints with no joint above
  for (const int j : m.skins[skin].joints)
    if (t.up[static_cast<std::size_t>(j)] < 0) tops.push_back(j);

  // Legs: by name, else by shape from the pelvis (where two branches go down and one goes up).
  std::optional<Leg> legs[2] = {NamedLeg(t, Side::kLeft), NamedLeg(t, Side::kRight)};
  int pelvis = -1;
  if (legs[0] && legs[1]) pelvis = CommonAbove(t, legs[0]->chain[0], legs[1]->chain[0]);
  if (pelvis < 0 || pelvis == legs[0]->chain[0] || pelvis == legs[1]->chain[0]) {
    legs[0].reset(), legs[1].reset(), pelvis = -1;
    // The joint nearest the top with two branches going down past half the skeleton's
    // height and one going up.
    double height = 0.0;
    for (const int top : tops)
      height = std::max(height, t.highest[static_cast<std::size_t>(top)] -
                                    t.lowest[static_cast<std::size_t>(top)]);
    std::vector<int> queue = tops;
    for (std::size_t q = 0; q < queue.size() && pelvis < 0; ++q) {
      const int k = queue[q];
      const double y = t.At(k).y;
      std::vector<int> down;
      bool goes_up = false;
      for (const int c : t.below[static_cast<std::size_t>(k)]) {
        if (t.lowest[static_cast<std::size_t>(c)] < y - 0.3 * height) down.push_back(c);
        if (t.highest[static_cast<std::size_t>(c)] > y + 0.1 * height) goes_up = true;
      }
      if (down.size() == 2 && goes_up) {
        std::optional<Leg> a = ShapedLeg(t, down[0]), b = ShapedLeg(t, down[1]);
        if (a && b) legs[0] = a, legs[1] = b, pelvis = k;
      }
      for (const int c : t.below[static_cast<std::size_t>(k)]) queue.push_back(c);
    }
  }
  if (pelvis < 0)
    throw ReadError(
        "no pelvis with two legs was found in the skin (neither by the joints' names nor by "
        "the skeleton's shape): write the role map by hand (docs/CHARACTER_FORMAT.md)");

  // Facing: the left hip's side, or (legs found by shape) where the toes point.
  const glm::dvec3 up(0.0, 1.0, 0.0);
  glm::dvec3 forward(0.0, 0.0, 1.0);
  if (legs[0]->named) {
    const glm::dvec3 left = t.At(legs[0]->chain[0]) - t.At(legs[1]->chain[0]);
    forward = glm::cross(left, up);
  } else if (legs[0]->toe >= 0) {
    forward = t.At(legs[0]->toe) - t.At(legs[0]->ankle);
  }
  std::string facing = "+z";
  if (std::abs(forward.x) > std::abs(forward.z))
    facing = forward.x > 0 ? "+x" : "-x";
  else
    facing = forward.z < 0 ? "-z" : "+z";
  const glm::dquat turn = ToCrowdik(facing);
  const glm::dvec3 ahead = glm::inverse(turn) * glm::dvec3(0.0, 0.0, 1.0);  // file's forward
  const glm::dvec3 left_axis = glm::inverse(turn) * glm::dvec3(1.0, 0.0, 0.0);
  if (!legs[0]->named &&
      glm::dot(t.At(legs[0]->chain[0]) - t.At(legs[1]->chain[0]), left_axis) < 0.0)
    std::swap(legs[0], legs[1]);
  const auto crowdik = [&](const glm::dvec3& v) { return turn * v; };

  // Sizes: legs along their bones, the whole from the mesh or the joints.
  double leg_length = 0.0;
  for (const auto& leg : legs) {
    double length = 0.0;
    for (std::size_t i = 0; i + 1 < leg->chain.size() && leg->chain[i] != leg->ankle; ++i)
      length += glm::length(t.At(leg->chain[i + 1]) - t.At(leg->chain[i]));
    leg_length = std::max(leg_length, length);
  }
  std::vector<FootShape> feet;
  const double floor =
      MeasureSize(t, skin, ahead, {&*legs[0], &*legs[1]}, feet, out.measures, out.notes);
  out.measures.leg_length = leg_length;
  const double scale = leg_length / kTallLeg;  // the tall character's lengths, scaled

  json& roles = out.roles;
  roles = {{"name", "character"}, {"forward", facing}, {"skin", skin}, {"root", t.Name(pelvis)}};
  json chains = json::array();
  std::vector<int> in_chain;
  const auto names = [&](const std::vector<int>& joints) {
    json list = json::array();
    std::string line;
    for (const int j : joints) {
      list.push_back(t.Name(j));
      line += (line.empty() ? "" : " > ") + t.Name(j);
      in_chain.push_back(j);
    }
    return std::make_pair(list, line);
  };
  for (int s = 0; s < 2; ++s) {
    const Leg& leg = *legs[s];
    const std::string side = s == 0 ? "l" : "r";
    const glm::dvec3 ankle = t.At(leg.ankle);
    double ankle_height = ankle.y - floor, back = 0.0, front = 0.0;
    std::string how = "from the bones";
    const FootShape& f = feet[static_cast<std::size_t>(s)];
    if (f.any) {
      ankle_height = ankle.y - f.lowest;
      back = glm::dot(ankle, ahead) - f.back;
      front = f.ahead - glm::dot(ankle, ahead);
      how = "from the mesh";
    }
    if (!(front > 0.0)) {
      double toe_ahead = 0.0;
      if (leg.toe >= 0) {
        toe_ahead = glm::dot(t.At(leg.toe) - ankle, ahead);
        int end = -1;  // the toe's own end joint, where it has one
        for (const int c : t.below[static_cast<std::size_t>(leg.toe)]) end = c;
        toe_ahead = end >= 0 ? glm::dot(t.At(end) - ankle, ahead) : 1.35 * toe_ahead;
      }
      front = toe_ahead > 0.0 ? toe_ahead : 0.2 * leg_length;
      how = "from the bones";
    }
    // A heel behind the ankle by at least a fifth of the foot ahead of it (a mesh whose foot
    // starts at the ankle, a box, would otherwise stand on its toes).
    back = std::max(back, 0.2 * front);
    if (!(ankle_height > 0.0)) ankle_height = 0.09 * leg_length;
    auto [list, line] = names(leg.chain);
    const glm::dvec3 shin =
        glm::normalize(crowdik(t.At(leg.ankle) - t.At(leg.knee >= 0 ? leg.knee : leg.chain[0])));
    json limits = {{t.Name(leg.chain[0]),
                    {{"cone", {{"axis", {0, -1, 0}}, {"angle", 100}}}, {"twist", {-30, 30}}}}};
    if (leg.knee >= 0) {
      const glm::dvec3 axis = glm::normalize(glm::cross(glm::dvec3(0.0, 0.0, 1.0), shin));
      if (std::isfinite(axis.x))
        limits[t.Name(leg.knee)] = {
            {"hinge", {{"axis", Vec(axis)}, {"reference", Vec(shin)}, {"range", {3, 150}}}}};
    }
    chains.push_back({{"name", "leg_" + side},
                      {"role", "leg"},
                      {"joints", list},
                      {"effector", t.Name(leg.ankle)},
                      {"pole", {0, 0, 1}},
                      {"pole_weight", 1},
                      {"iterations", 32},
                      {"tolerance", Round(0.0002 * scale)},
                      {"heel", Vec({0.0, -ankle_height, -back})},
                      {"toe", Vec({0.0, -ankle_height, front})},
                      {"limits", limits}});
    out.lines.push_back("leg_" + side + ": " + line + " (" + (leg.named ? "by name" : "by shape") +
                        "; heel and toe " + how + ")");
  }

  // The spine: the pelvis's branch that goes up, toward the head; the chest where the arms
  // branch off it.
  int spine_top = -1;
  for (const int c : t.below[static_cast<std::size_t>(pelvis)]) {
    if (t.Below(legs[0]->chain[0], c) || t.Below(legs[1]->chain[0], c)) continue;
    if (spine_top < 0 ||
        t.highest[static_cast<std::size_t>(c)] > t.highest[static_cast<std::size_t>(spine_top)])
      spine_top = c;
  }
  int chest = -1;
  std::optional<Arm> arms[2];
  std::vector<int> spine;
  if (spine_top >= 0) {
    spine = Follow(t, spine_top, [&](int a, int b) {
      const int rank_a = t.LabelAt(a).side == Side::kNone,
                rank_b = t.LabelAt(b).side == Side::kNone;
      if (rank_a != rank_b) return rank_a > rank_b;  // the middle before a side's branch
      return t.highest[static_cast<std::size_t>(a)] > t.highest[static_cast<std::size_t>(b)];
    });
    const int head = FindNamed(t, Kind::kHead, Side::kNone, spine_top);
    if (head >= 0 && std::find(spine.begin(), spine.end(), head) != spine.end())
      spine.erase(std::find(spine.begin(), spine.end(), head) + 1, spine.end());
    // The chest: where both named arms meet, else the highest spine joint with two side
    // branches.
    for (const Side side : {Side::kLeft, Side::kRight}) {
      const int upper = FindNamed(t, Kind::kUpperArm, side, spine_top);
      const int other = FindNamed(t, Kind::kUpperArm,
                                  side == Side::kLeft ? Side::kRight : Side::kLeft, spine_top);
      if (upper >= 0 && other >= 0) chest = CommonAbove(t, upper, other);
    }
    if (chest < 0 || std::find(spine.begin(), spine.end(), chest) == spine.end()) {
      chest = -1;
      for (const int j : spine) {
        std::size_t branches = 0;
        for (const int c : t.below[static_cast<std::size_t>(j)])
          if (std::find(spine.begin(), spine.end(), c) == spine.end() &&
              t.size[static_cast<std::size_t>(c)] >= 3)
            ++branches;
        if (branches >= 2) chest = j;
      }
    }
  }
  if (chest >= 0) {
    arms[0] = NamedArm(t, Side::kLeft, chest), arms[1] = NamedArm(t, Side::kRight, chest);
    if (!arms[0] || !arms[1]) {
      std::vector<Arm> shaped;
      for (const int c : t.below[static_cast<std::size_t>(chest)])
        if (std::find(spine.begin(), spine.end(), c) == spine.end())
          if (std::optional<Arm> a = ShapedArm(t, c)) shaped.push_back(*a);
      if (shaped.size() == 2) {
        const bool first_left =
            glm::dot(t.At(shaped[0].chain[0]) - t.At(shaped[1].chain[0]), left_axis) > 0.0;
        arms[0] = shaped[first_left ? 0 : 1], arms[1] = shaped[first_left ? 1 : 0];
      } else {
        arms[0].reset(), arms[1].reset();
      }
    }
  }
  const auto chest_at = std::find(spine.begin(), spine.end(), chest);
  if (chest >= 0) roles["sub_base"] = t.Name(chest);
  if (chest >= 0 && chest_at != spine.begin() && spine.size() >= 2) {
    auto [list, line] = names(spine);
    json limits = json::object();
    for (auto j = spine.begin() + 1; j <= chest_at; ++j)
      if (j - spine.begin() <= 2)
        limits[t.Name(*j)] = {{"cone", {{"axis", {0, 1, 0}}, {"angle", 30}}}};
    json chain = {{"name", "spine"}, {"role", "spine"},
                  {"joints", list},  {"effector", t.Name(chest)},
                  {"iterations", 8}, {"tolerance", Round(0.001 * scale)}};
    if (!limits.empty()) chain["limits"] = limits;
    chains.push_back(chain);
    out.lines.push_back("spine: " + line + " (chest " + t.Name(chest) + ")");
  }
  for (int s = 0; s < 2 && chest >= 0; ++s) {
    if (!arms[s]) continue;
    const std::string side = s == 0 ? "l" : "r";
    const std::vector<int>& a = arms[s]->chain;
    auto [list, line] = names(a);
    const glm::dvec3 upper = glm::normalize(crowdik(t.At(a[1]) - t.At(a[0])));
    const glm::dvec3 fore = glm::normalize(crowdik(t.At(a.back()) - t.At(a[a.size() - 2])));
    json limits = {{t.Name(a[0]), {{"cone", {{"axis", Vec(upper)}, {"angle", 110}}}}}};
    const glm::dvec3 axis = glm::normalize(glm::cross(fore, glm::dvec3(0.0, 0.0, 1.0)));
    if (std::isfinite(axis.x))
      limits[t.Name(a[a.size() - 2])] = {
          {"hinge", {{"axis", Vec(axis)}, {"reference", Vec(fore)}, {"range", {3, 145}}}}};
    chains.push_back({{"name", "arm_" + side},
                      {"role", "arm"},
                      {"joints", list},
                      {"effector", t.Name(a.back())},
                      {"pole", {0, 0, -1}},
                      {"pole_weight", 1},
                      {"weight", 0.5},
                      {"iterations", 12},
                      {"tolerance", Round(0.001 * scale)},
                      {"limits", limits}});
    out.lines.push_back("arm_" + side + ": " + line + " (" +
                        (arms[s]->named ? "by name" : "by shape") + ")");
  }
  roles["grounding"] = {{"max_ankle_angle", 45},
                        {"max_step", Round(0.5 * scale)},
                        {"max_pelvis_drop", Round(0.45 * scale)},
                        {"max_offset_speed", Round(1.5 * scale)},
                        {"tilt_fade_height", Round(0.15 * scale)},
                        {"max_tilt_speed", 6},
                        {"soft_reach", 0.97}};
  roles["chains"] = chains;

  // Left out: the hands' fingers, twist and roll bones; then, past a rig's 64 joints, every
  // joint that neither is in a chain nor leads to one.
  std::vector<char> keep(m.nodes.size(), 0);  // in a chain or above one
  for (const int j : in_chain)
    for (int k = j; k >= 0 && !keep[static_cast<std::size_t>(k)];
         k = t.up[static_cast<std::size_t>(k)])
      keep[static_cast<std::size_t>(k)] = 1;
  json leave_out = json::array();
  std::vector<char> out_of_rig(m.nodes.size(), 0);
  const auto leave = [&](int j) {
    if (keep[static_cast<std::size_t>(j)] || out_of_rig[static_cast<std::size_t>(j)]) return;
    for (int k = t.up[static_cast<std::size_t>(j)]; k >= 0; k = t.up[static_cast<std::size_t>(k)])
      if (out_of_rig[static_cast<std::size_t>(k)]) return;
    out_of_rig[static_cast<std::size_t>(j)] = 1;
    leave_out.push_back(t.Name(j));
  };
  for (int s = 0; s < 2; ++s)
    if (arms[s])
      for (const int c : t.below[static_cast<std::size_t>(arms[s]->chain.back())]) leave(c);
  for (const int j : m.skins[skin].joints)
    if (t.Below(j, pelvis) &&
        (t.LabelAt(j).kind == Kind::kTwist || t.LabelAt(j).kind == Kind::kFinger))
      leave(j);
  const auto rig_joints = [&] {
    std::size_t count = 0;
    for (const int j : m.skins[skin].joints) {
      bool inside = t.Below(j, pelvis);
      for (int k = j; k >= 0 && inside; k = t.up[static_cast<std::size_t>(k)])
        if (out_of_rig[static_cast<std::size_t>(k)]) inside = false;
      count += inside;
    }
    return count;
  };
  if (rig_joints() > CROWDIK_MAX_RIG_JOINTS)
    for (const int j : m.skins[skin].joints)
      if (t.Below(j, pelvis) && j != pelvis &&
          keep[static_cast<std::size_t>(t.up[static_cast<std::size_t>(j)])])
        leave(j);
  // Rebuilt in the skin's order, so that the document does not depend on the order above.
  leave_out = json::array();
  for (const int j : m.skins[skin].joints)
    if (out_of_rig[static_cast<std::size_t>(j)]) leave_out.push_back(t.Name(j));
  if (!leave_out.empty()) roles["leave_out"] = leave_out;
  return out;
}

Inferred InferOrMeasure(const tinygltf::Model& m, std::size_t skin, const RestPose& pose,
                        bool infer) {
  if (infer) return InferRoleMap(m, skin, pose);
  Inferred out;
  const Tree t = MakeTree(m, pose);
  std::vector<FootShape> feet;
  MeasureSize(t, skin, glm::dvec3(0.0, 0.0, 1.0), {}, feet, out.measures, out.notes);
  return out;
}

namespace {

// The value of a channel at its first and last keys (a CUBICSPLINE key's middle element).
struct Ends {
  std::vector<float> first, last;
};
Ends ChannelEnds(const tinygltf::Model& m, const tinygltf::AnimationSampler& sampler,
                 int components, const std::string& what) {
  const std::vector<float> values = ReadFloats(m, sampler.output, components, what);
  const auto n = static_cast<std::size_t>(components);
  const bool cubic = sampler.interpolation == "CUBICSPLINE";
  const std::size_t keys = values.size() / n / (cubic ? 3 : 1);
  Ends ends;
  if (keys == 0) return ends;
  const std::size_t first = cubic ? 1 : 0, last = cubic ? 3 * (keys - 1) + 1 : keys - 1;
  ends.first.assign(values.begin() + static_cast<std::ptrdiff_t>(first * n),
                    values.begin() + static_cast<std::ptrdiff_t>((first + 1) * n));
  ends.last.assign(values.begin() + static_cast<std::ptrdiff_t>(last * n),
                   values.begin() + static_cast<std::ptrdiff_t>((last + 1) * n));
  return ends;
}

// Every node's world matrix from its local transforms (parents as WorldMatrices found them).
std::vector<glm::dmat4> Worlds(const std::vector<glm::dmat4>& local,
                               const std::vector<int>& parent) {
  std::vector<glm::dmat4> world(local.size());
  std::vector<char> done(local.size(), 0);
  std::vector<std::size_t> path;
  for (std::size_t i = 0; i < local.size(); ++i) {
    path.clear();
    for (int k = static_cast<int>(i); k >= 0 && !done[static_cast<std::size_t>(k)];
         k = parent[static_cast<std::size_t>(k)])
      path.push_back(static_cast<std::size_t>(k));
    for (auto k = path.rbegin(); k != path.rend(); ++k) {
      const int p = parent[*k];
      world[*k] = p < 0 ? local[*k] : world[static_cast<std::size_t>(p)] * local[*k];
      done[*k] = 1;
    }
  }
  return world;
}

InspectedAnimation InspectAnimation(const tinygltf::Model& m, std::size_t index,
                                    const std::vector<int>& parent, int root, double leg_length) {
  const tinygltf::Animation& a = m.animations[index];
  InspectedAnimation out;
  out.name = a.name;
  out.index = static_cast<std::uint32_t>(index);
  const std::string what =
      "glTF animation " + (a.name.empty() ? std::to_string(index) : "'" + a.name + "'");
  double begin = std::numeric_limits<double>::infinity(), end = -begin;
  std::vector<Trs> start(m.nodes.size()), finish(m.nodes.size());
  for (std::size_t n = 0; n < m.nodes.size(); ++n) start[n] = finish[n] = NodeTrs(m.nodes[n]);
  for (const tinygltf::AnimationChannel& c : a.channels) {
    if (c.sampler < 0 || static_cast<std::size_t>(c.sampler) >= a.samplers.size() ||
        c.target_node < 0 || static_cast<std::size_t>(c.target_node) >= m.nodes.size())
      throw ReadError(what + " has a channel whose sampler or node does not exist");
    const tinygltf::AnimationSampler& s = a.samplers[static_cast<std::size_t>(c.sampler)];
    const std::vector<float> times = ReadFloats(m, s.input, 1, what + " times");
    if (times.empty()) continue;
    begin = std::min(begin, static_cast<double>(times.front()));
    end = std::max(end, static_cast<double>(times.back()));
    out.keys = std::max(out.keys, times.size());
    const int components = c.target_path == "rotation" ? 4 : 3;
    if (c.target_path != "rotation" && c.target_path != "translation" && c.target_path != "scale")
      continue;
    const Ends e = ChannelEnds(m, s, components, what + " values");
    if (e.first.empty()) continue;
    Trs& a0 = start[static_cast<std::size_t>(c.target_node)];
    Trs& a1 = finish[static_cast<std::size_t>(c.target_node)];
    if (c.target_path == "translation") {
      a0.t = {e.first[0], e.first[1], e.first[2]}, a1.t = {e.last[0], e.last[1], e.last[2]};
    } else if (c.target_path == "scale") {
      a0.s = {e.first[0], e.first[1], e.first[2]}, a1.s = {e.last[0], e.last[1], e.last[2]};
    } else {
      a0.r = glm::normalize(glm::dquat(e.first[3], e.first[0], e.first[1], e.first[2]));
      a1.r = glm::normalize(glm::dquat(e.last[3], e.last[0], e.last[1], e.last[2]));
    }
  }
  out.duration = end > begin ? end - begin : 0.0;
  std::vector<glm::dmat4> l0(m.nodes.size()), l1(m.nodes.size());
  for (std::size_t n = 0; n < m.nodes.size(); ++n) {
    const bool matrix = m.nodes[n].matrix.size() == 16;
    l0[n] = matrix ? LocalMatrix(m.nodes[n]) : start[n].Matrix();
    l1[n] = matrix ? LocalMatrix(m.nodes[n]) : finish[n].Matrix();
  }
  const glm::dvec3 d = Position(Worlds(l1, parent)[static_cast<std::size_t>(root)]) -
                       Position(Worlds(l0, parent)[static_cast<std::size_t>(root)]);
  out.root_travel = glm::length(glm::dvec2(d.x, d.z));
  out.in_place = out.root_travel < 0.05 * leg_length;
  return out;
}

// A value on one line, with a space after each comma and colon.
std::string Inline(const json& j) {
  if (j.is_primitive()) return j.dump(-1, ' ', false, json::error_handler_t::replace);
  std::string out = j.is_object() ? "{ " : "[";
  std::size_t k = 0;
  for (auto it = j.begin(); it != j.end(); ++it, ++k) {
    if (k > 0) out += ", ";
    if (j.is_object())
      out += json(it.key()).dump(-1, ' ', false, json::error_handler_t::replace) + ": ";
    out += Inline(*it);
  }
  return out + (j.is_object() ? " }" : "]");
}

// A role map as a person edits it: an object's keys a line each down to a chain's limits, each
// joint's limit on one line, arrays of numbers or names on one line.
void WriteRoleMap(const json& j, int depth, std::string& out) {
  const bool flat = j.is_primitive() || depth >= 4 ||
                    (j.is_array() && std::all_of(j.begin(), j.end(),
                                                 [](const json& v) { return v.is_primitive(); }));
  if (flat) {
    out += Inline(j);
    return;
  }
  const std::string pad(static_cast<std::size_t>(2 * depth), ' ');
  const bool object = j.is_object();
  out += object ? "{\n" : "[\n";
  std::size_t k = 0;
  for (auto it = j.begin(); it != j.end(); ++it, ++k) {
    out += pad + "  ";
    if (object) out += json(it.key()).dump(-1, ' ', false, json::error_handler_t::replace) + ": ";
    WriteRoleMap(*it, depth + 1, out);
    out += k + 1 < j.size() ? ",\n" : "\n";
  }
  out += pad + (object ? "}" : "]");
}

}  // namespace

}  // namespace gltf

Error InspectGltf(std::span<const std::uint8_t> file, const std::filesystem::path& base,
                  std::uint32_t skin, GltfInspection& out) {
  using namespace json_reader;
  return ReadBoundary("glTF file", [&]() -> Error {
    std::string storage;
    const tinygltf::Model m = gltf::ReadModel(gltf::WithoutDracoIndices(file, storage), base);
    if (m.skins.empty())
      throw ReadError("glTF file has no skin: a character needs a skinned skeleton");
    if (skin >= m.skins.size())
      throw ReadError("skin " + std::to_string(skin) + " is not one of the file's " +
                      std::to_string(m.skins.size()) + " skins");
    const gltf::RestPose pose = gltf::ReadRestPose(m, skin, false);
    gltf::Inferred inferred = gltf::InferRoleMap(m, skin, pose);
    GltfInspection g;
    g.skins = static_cast<std::uint32_t>(m.skins.size());
    g.skin = skin;
    g.bind_pose = pose.from_bind;
    g.pose_gap = pose.gap;
    if (pose.gap_node >= 0)
      g.pose_gap_joint = gltf::NodeName(m, static_cast<std::size_t>(pose.gap_node));
    g.units = inferred.measures.units;
    g.height = inferred.measures.height;
    g.leg_length = inferred.measures.leg_length;
    g.height_from_mesh = inferred.measures.from_mesh;
    g.forward = inferred.roles["forward"].get<std::string>();
    // The joints, each after the one above it: depth first from the top joints, file order.
    const std::vector<int>& joints = m.skins[skin].joints;
    std::vector<int> up(m.nodes.size(), -1), index(m.nodes.size(), -1);
    std::vector<std::vector<int>> below(m.nodes.size());
    std::vector<int> tops;
    for (const int j : joints) {
      int k = pose.parent[static_cast<std::size_t>(j)];
      while (k >= 0 && !pose.in_skin[static_cast<std::size_t>(k)])
        k = pose.parent[static_cast<std::size_t>(k)];
      up[static_cast<std::size_t>(j)] = k;
      (k < 0 ? tops : below[static_cast<std::size_t>(k)]).push_back(j);
    }
    std::vector<std::pair<int, int>> stack;  // node, depth
    for (auto t = tops.rbegin(); t != tops.rend(); ++t) stack.push_back({*t, 0});
    while (!stack.empty()) {
      const auto [node, depth] = stack.back();
      stack.pop_back();
      const int parent = up[static_cast<std::size_t>(node)];
      index[static_cast<std::size_t>(node)] = static_cast<int>(g.joints.size());
      g.joints.push_back({gltf::NodeName(m, static_cast<std::size_t>(node)), node,
                          parent < 0 ? -1 : index[static_cast<std::size_t>(parent)], depth});
      const auto& children = below[static_cast<std::size_t>(node)];
      for (auto c = children.rbegin(); c != children.rend(); ++c) stack.push_back({*c, depth + 1});
    }
    int root = -1;
    for (const int j : joints)
      if (gltf::NodeName(m, static_cast<std::size_t>(j)) ==
          inferred.roles["root"].get<std::string>())
        root = j;
    for (std::size_t a = 0; a < m.animations.size(); ++a)
      g.animations.push_back(
          gltf::InspectAnimation(m, a, pose.parent, root, inferred.measures.leg_length));
    inferred.roles["comment"] =
        "Inferred by crowdik from the file's joints (docs/CHARACTER_FORMAT.md, \"The automatic "
        "role map\"): edit it and name it as the scene's character roles.";
    gltf::WriteRoleMap(inferred.roles, 0, g.roles);
    g.chains = std::move(inferred.lines);
    g.notes = std::move(inferred.notes);
    if (pose.from_bind && pose.gap > 0.03 * g.height)
      g.notes.push_back("the node pose is not the bind pose: joint '" + g.pose_gap_joint +
                        "' lies " + std::to_string(pose.gap) +
                        " m from it; the bind pose is the rest pose");
    out = std::move(g);
    return {};
  });
}

Error ReadGltfInspection(const std::filesystem::path& path, std::uint32_t skin,
                         GltfInspection& out) {
  std::string file;
  if (Error error = ReadFile(path, kMaxGltfBytes, file)) return error;
  if (Error error = InspectGltf({reinterpret_cast<const std::uint8_t*>(file.data()), file.size()},
                                path.parent_path(), skin, out))
    return {error.code, path.filename().string() + ": " + error.message};
  return {};
}

}  // namespace crowdik
