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

#include "role_map_internal.h"
#include "skeleton_shape.h"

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
using namespace skeleton;

namespace {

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

}  // namespace gltf

}  // namespace crowdik
