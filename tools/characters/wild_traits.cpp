// The traits of the characters "as they come" and their truth files (wild.h).
#include "wild.h"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace characters {

namespace {

using nlohmann::json;

constexpr const char* kDraco = "KHR_draco_mesh_compression";

// The crouch, as each joint's turn in the world from the T-pose (about the character's left,
// +x; a joint not named turns with its parent): the pelvis leaning forward, the thighs
// forward, the shins back, the feet flat.
double CrouchTurnDegrees(const std::string& name) {
  if (name == "Hips") return 20.0;
  if (name == "LeftUpLeg" || name == "RightUpLeg") return -70.0;
  if (name == "LeftLeg" || name == "RightLeg") return 50.0;
  if (name == "LeftFoot" || name == "RightFoot") return 0.0;
  return NAN;
}

glm::dquat Rotation(const glm::dmat4& m) { return glm::normalize(glm::quat_cast(glm::dmat3(m))); }

// The nodes' rest pose becomes the crouch, the hips lowered so that the ankles stand as high
// as at rest; the skin's inverse bind matrices and the clips stay the T-pose's. The file's
// nodes are the joints in order (no armature), then the body.
void Crouch(const WildFile& w, File& file) {
  if (w.convention.armature) throw std::runtime_error("the crouch is for a file without armature");
  const std::size_t n = w.joints.size();
  std::vector<glm::dquat> turn(n), frame(n);
  std::vector<glm::dvec3> position(n);
  for (std::size_t k = 0; k < n; ++k) {
    const int p = w.joints[k].parent;
    const double degrees = CrouchTurnDegrees(w.joints[k].name);
    turn[k] = !std::isnan(degrees)
                  ? glm::angleAxis(glm::radians(degrees), glm::dvec3(1.0, 0.0, 0.0))
                  : (p < 0 ? glm::dquat(1.0, 0.0, 0.0, 0.0) : turn[static_cast<std::size_t>(p)]);
    frame[k] = turn[k] * Rotation(file.world[k]);
    const glm::dvec3 rest(file.world[k][3]);
    position[k] = p < 0 ? rest
                        : position[static_cast<std::size_t>(p)] +
                              turn[static_cast<std::size_t>(p)] *
                                  (rest - glm::dvec3(file.world[static_cast<std::size_t>(p)][3]));
  }
  const std::size_t ankle =
      static_cast<std::size_t>(std::find_if(w.joints.begin(), w.joints.end(),
                                            [](const Joint& j) { return j.name == "LeftFoot"; }) -
                               w.joints.begin());
  const double drop = position[ankle].y - glm::dvec3(file.world[ankle][3]).y;
  for (std::size_t k = 0; k < n; ++k) {
    const int p = w.joints[k].parent;
    tinygltf::Node& node = file.model.nodes[k];
    const glm::dquat parent =
        p < 0 ? glm::dquat(1.0, 0.0, 0.0, 0.0) : frame[static_cast<std::size_t>(p)];
    node.rotation = Doubles(glm::normalize(glm::conjugate(parent) * frame[k]));
    if (p < 0) node.translation = Doubles(position[k] - glm::dvec3(0.0, drop, 0.0));
  }
}

// The body's primitive declares Draco compression: its accessors lose their buffer views (a
// decoder fills them from the extension's), and the extension names a view of the stream.
// The stream is the attributes' bytes after Draco's magic, not a real Draco stream: a reader
// must refuse it or skip the mesh, never read it.
void DeclareDraco(File& file) {
  tinygltf::Model& m = file.model;
  tinygltf::Primitive& primitive = m.meshes.at(0).primitives.at(0);
  std::vector<unsigned char> stream = {'D', 'R', 'A', 'C', 'O', 2, 2};
  tinygltf::Value::Object attributes;
  int id = 0;
  const auto take = [&](int accessor) {
    tinygltf::Accessor& a = m.accessors[static_cast<std::size_t>(accessor)];
    const tinygltf::BufferView& v = m.bufferViews[static_cast<std::size_t>(a.bufferView)];
    const auto* bytes = m.buffers[0].data.data() + v.byteOffset;
    stream.insert(stream.end(), bytes, bytes + v.byteLength);
    a.bufferView = -1;
    a.byteOffset = 0;
  };
  for (const char* name : {"POSITION", "JOINTS_0", "WEIGHTS_0"}) {
    take(primitive.attributes.at(name));
    attributes[name] = tinygltf::Value(id++);
  }
  take(primitive.indices);
  Writer w{std::move(m)};
  const int view = w.View(stream.data(), stream.size(), 0);
  m = std::move(w.model);
  tinygltf::Value::Object draco;
  draco["bufferView"] = tinygltf::Value(view);
  draco["attributes"] = tinygltf::Value(attributes);
  primitive = m.meshes[0].primitives[0];
  m.meshes[0].primitives[0].extensions[kDraco] = tinygltf::Value(draco);
  m.extensionsUsed.push_back(kDraco);
  m.extensionsRequired.push_back(kDraco);
}

// The angle between two unit quaternions (x, y, z, w) at `a` and `b`, degrees.
double AngleDegrees(const float* a, const float* b) {
  double dot = 0.0;
  for (int k = 0; k < 4; ++k) dot += static_cast<double>(a[k]) * b[k];
  return glm::degrees(2.0 * std::acos(std::min(1.0, std::abs(dot))));
}

const float* Floats(const tinygltf::Model& m, int accessor) {
  const tinygltf::Accessor& a = m.accessors[static_cast<std::size_t>(accessor)];
  const tinygltf::BufferView& v = m.bufferViews[static_cast<std::size_t>(a.bufferView)];
  return reinterpret_cast<const float*>(m.buffers[0].data.data() + v.byteOffset + a.byteOffset);
}

bool MovesFeet(const std::string& name) {
  for (const char* part : {"Hips", "UpLeg", "Leg", "Foot", "ToeBase"})
    if (name.find(part) != std::string::npos && name.find("Twist") == std::string::npos)
      return true;
  return false;
}

// An animation's truth: its loop measured on its keys (the first against the last).
json AnimationTruth(const WildFile& w, const File& file, const tinygltf::Animation& a) {
  const tinygltf::Model& m = file.model;
  const int first_joint = w.convention.armature ? 1 : 0;
  json out = {{"name", a.name.empty() ? json(nullptr) : json(a.name)}, {"in_place", false}};
  double worst = 0.0, feet = 0.0;
  std::string worst_joint;
  for (const tinygltf::AnimationChannel& c : a.channels) {
    const tinygltf::AnimationSampler& s = a.samplers[static_cast<std::size_t>(c.sampler)];
    const std::size_t keys = m.accessors[static_cast<std::size_t>(s.input)].count;
    const float* times = Floats(m, s.input);
    const float* v = Floats(m, s.output);
    out["duration_s"] = times[keys - 1] - times[0];
    out["keys"] = keys;
    const std::string& joint = w.joints[static_cast<std::size_t>(c.target_node - first_joint)].name;
    if (c.target_path == "translation") {
      // The root's travel over the loop, in the world: its parent's matrix applied.
      const int parent = file.parent[static_cast<std::size_t>(c.target_node)];
      const glm::dmat4 world =
          parent < 0 ? glm::dmat4(1.0) : file.world[static_cast<std::size_t>(parent)];
      const glm::dvec3 d =
          glm::dmat3(world) *
          glm::dvec3(v[3 * keys - 3] - v[0], v[3 * keys - 2] - v[1], v[3 * keys - 1] - v[2]);
      out["root_travel_m"] = std::hypot(d.x, d.z);
      out["in_place"] = std::hypot(d.x, d.z) < 0.002;
    } else if (c.target_path == "rotation") {
      const double angle = AngleDegrees(v, v + 4 * (keys - 1));
      if (angle > worst) worst = angle, worst_joint = joint;
      if (MovesFeet(joint)) feet = std::max(feet, angle);
    }
  }
  out["loop_error_deg"] = worst;
  out["loop_error_joint"] = worst_joint;
  out["feet_pelvis_loop_error_deg"] = feet;
  return out;
}

}  // namespace

void ApplyTrait(const WildFile& w, File& file) {
  switch (w.trait) {
    case Trait::kCrouchRest:
      Crouch(w, file);
      break;
    case Trait::kUnnamed:
      for (tinygltf::Node& node : file.model.nodes) node.name.clear();
      for (tinygltf::Animation& a : file.model.animations) a.name.clear();
      break;
    case Trait::kDraco:
      DeclareDraco(file);
      break;
    case Trait::kNone:
    case Trait::kArmLoop:
      break;
  }
}

json Truth(const WildFile& w, const File& file, const std::vector<float>& speeds) {
  double lo = 1e30, hi = -1e30;
  for (const Joint& j : w.joints) lo = std::min(lo, j.position.y), hi = std::max(hi, j.position.y);
  const tinygltf::Accessor& position = file.model.accessors[static_cast<std::size_t>(
      file.model.meshes[0].primitives[0].attributes.at("POSITION"))];
  const double unit = w.convention.armature ? 0.01 : 1.0;
  json animations = json::array();
  for (std::size_t k = 0; k < file.model.animations.size(); ++k) {
    animations.push_back(AnimationTruth(w, file, file.model.animations[k]));
    animations.back()["speed_m_s"] = speeds.at(k);
  }
  static const char* const kTraits[] = {
      "T-pose, metres", "crouched node pose, T-pose inverse bind matrices",
      "no node or animation names", "run's left arm misses its loop by 20 degrees",
      "mesh declares KHR_draco_mesh_compression"};
  return {{"comment", "What crowdik_make_characters knows of " + w.name +
                          ".glb. Heights at the bind pose in the world (metres): height_m from the "
                          "lowest joint to the highest, mesh_height_m the body's extent; "
                          "file_height is height_m in the file's units (unit_scale metres each)."},
          {"file", w.name + ".glb"},
          {"trait", kTraits[static_cast<int>(w.trait)]},
          {"joints", file.model.skins[0].joints.size()},
          {"joint_names", w.trait != Trait::kUnnamed},
          {"height_m", hi - lo},
          {"mesh_height_m", position.maxValues[1] - position.minValues[1]},
          {"file_height", (hi - lo) / unit},
          {"facing", "+z"},
          {"up", "+y"},
          {"unit_scale", unit},
          {"node_pose_is_bind_pose", w.trait != Trait::kCrouchRest},
          {"mesh_compression", w.trait == Trait::kDraco ? json(kDraco) : json(nullptr)},
          {"animations", animations}};
}

}  // namespace characters
