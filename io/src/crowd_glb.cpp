// WriteCrowdGlb (crowdik/gltf.h): the recording as a glTF 2.0 model built with tinygltf (Debian's
// libtinygltf-dev), which writes the JSON and the binary chunk of the .glb with their padding.
// All binary data lies in one buffer: a few buffer views, one per kind of data, and one accessor
// per humanoid and keyed channel into them, so that a crowd of 1,000 needs no more views than
// one. Each humanoid has a mesh entry and a skin of its own, since assimp keeps one skin per
// mesh and Blender makes one armature per skeleton root's parent; the meshes' accessors are
// shared. The character's own body is crowd_glb_character.cpp's.
#include <crowdik/gltf.h>

#include <crowdik/write_file.h>

#include "crowd_glb_builder.h"
#include "json_reader.h"

#include <tiny_gltf.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <fstream>
#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>

namespace crowdik {

namespace {

using crowd_glb::Builder;
using crowd_glb::kFloat;

// The componentwise bounds of vec3s, as glTF wants them on POSITION accessors.
void Bounds(std::span<const glm::vec3> v, tinygltf::Accessor& a) {
  glm::vec3 lo(INFINITY), hi(-INFINITY);
  for (const glm::vec3& p : v) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  a.minValues = {lo.x, lo.y, lo.z};
  a.maxValues = {hi.x, hi.y, hi.z};
}

// A triangle mesh with normals (and, for a body, joints and weights), as one primitive.
struct MeshData {
  std::vector<glm::vec3> positions, normals;
  std::vector<std::uint8_t> joints;  // 4 per vertex
  std::vector<float> weights;        // 4 per vertex
  std::vector<std::uint32_t> indices;

  // A quad a b c d (counter-clockwise seen from outside), facing `normal`.
  void Quad(glm::vec3 a, glm::vec3 b, glm::vec3 c, glm::vec3 d, glm::vec3 normal,
            std::uint8_t joint) {
    const auto first = static_cast<std::uint32_t>(positions.size());
    for (glm::vec3 p : {a, b, c, d}) {
      positions.push_back(p);
      normals.push_back(normal);
      joints.insert(joints.end(), {joint, 0, 0, 0});
      weights.insert(weights.end(), {1.0f, 0.0f, 0.0f, 0.0f});
    }
    indices.insert(indices.end(), {first, first + 1, first + 2, first, first + 2, first + 3});
  }
};

tinygltf::Mesh AddMesh(Builder& b, const MeshData& m, int material, bool skinned,
                       const char* name) {
  tinygltf::Primitive primitive;
  primitive.mode = TINYGLTF_MODE_TRIANGLES;
  primitive.material = material;
  const std::size_t n = m.positions.size();
  const int positions =
      b.Accessor(b.View(m.positions.data(), n * sizeof(glm::vec3), TINYGLTF_TARGET_ARRAY_BUFFER), 0,
                 kFloat, n, TINYGLTF_TYPE_VEC3);
  Bounds(m.positions, b.model.accessors[static_cast<std::size_t>(positions)]);
  primitive.attributes["POSITION"] = positions;
  primitive.attributes["NORMAL"] =
      b.Accessor(b.View(m.normals.data(), n * sizeof(glm::vec3), TINYGLTF_TARGET_ARRAY_BUFFER), 0,
                 kFloat, n, TINYGLTF_TYPE_VEC3);
  if (skinned) {
    primitive.attributes["JOINTS_0"] =
        b.Accessor(b.View(m.joints.data(), m.joints.size(), TINYGLTF_TARGET_ARRAY_BUFFER), 0,
                   TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, n, TINYGLTF_TYPE_VEC4);
    primitive.attributes["WEIGHTS_0"] = b.Accessor(
        b.View(m.weights.data(), m.weights.size() * sizeof(float), TINYGLTF_TARGET_ARRAY_BUFFER), 0,
        kFloat, n, TINYGLTF_TYPE_VEC4);
  }
  primitive.indices =
      b.Accessor(b.View(m.indices.data(), m.indices.size() * sizeof(std::uint32_t),
                        TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER),
                 0, TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, m.indices.size(), TINYGLTF_TYPE_SCALAR);
  tinygltf::Mesh mesh;
  mesh.name = name;
  mesh.primitives.push_back(primitive);
  return mesh;
}

// The rig's rest pose at scale 1: each joint's position.
std::vector<glm::vec3> RestPositions(const Rig& rig) {
  std::vector<glm::vec3> rest(rig.joints.size());
  for (std::size_t j = 0; j < rig.joints.size(); ++j) {
    const RigJoint& joint = rig.joints[j];
    rest[j] =
        joint.parent == CROWDIK_NO_PARENT ? glm::vec3(0.0f) : rest[joint.parent] + joint.offset_ls;
  }
  return rest;
}

// The body in the rest pose: a box along each bone, bound to the bone's parent joint, a quarter
// of the bone's length across (2-6 cm).
MeshData Body(const Rig& rig, std::span<const glm::vec3> rest) {
  MeshData m;
  for (std::size_t j = 0; j < rig.joints.size(); ++j) {
    const std::uint32_t parent = rig.joints[j].parent;
    if (parent == CROWDIK_NO_PARENT) continue;
    const glm::vec3 a = rest[parent], bone = rest[j] - a;
    const float length = glm::length(bone);
    if (!(length > 1e-6f)) continue;
    const glm::vec3 d = bone / length;
    const glm::vec3 side = std::abs(d.y) < 0.9f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0);
    const float half = 0.5f * std::clamp(0.25f * length, 0.02f, 0.06f);
    const glm::vec3 u = glm::normalize(glm::cross(d, side)) * half;
    const glm::vec3 v = glm::normalize(glm::cross(d, u)) * half;
    const auto joint = static_cast<std::uint8_t>(parent);
    // The corners: around the bone's start a, then around its end a + bone.
    const glm::vec3 c[8] = {a - u - v,        a + u - v,        a + u + v,        a - u + v,
                            a - u - v + bone, a + u - v + bone, a + u + v + bone, a - u + v + bone};
    const glm::vec3 nu = glm::normalize(u), nv = glm::normalize(v);
    m.Quad(c[0], c[3], c[2], c[1], -d, joint);
    m.Quad(c[4], c[5], c[6], c[7], d, joint);
    m.Quad(c[0], c[1], c[5], c[4], -nv, joint);
    m.Quad(c[1], c[2], c[6], c[5], nu, joint);
    m.Quad(c[2], c[3], c[7], c[6], nv, joint);
    m.Quad(c[3], c[0], c[4], c[7], -nu, joint);
  }
  return m;
}

// The samples the terrain mesh keeps along one axis of `samples`: every k-th, the last (so that
// the mesh spans the whole terrain), and both sides of each step, neighbours whose heights differ
// by more than a cell (`jumps[i]`, the largest difference between samples i and i + 1 across the
// other axis): the mesh's riser is then the terrain's own, one cell wide as the solvers'
// bilinear heights have it, where a coarser grid would turn it into a ramp k cells wide. Steps
// are kept largest first while the side stays within kMaxStepSide samples.
std::vector<std::uint32_t> KeptSamples(std::uint32_t samples, std::uint32_t k,
                                       std::span<const float> jumps, float cell) {
  constexpr std::size_t kMaxStepSide = 513;
  std::vector<bool> kept(samples, false);
  std::size_t count = 0;
  const auto keep = [&](std::uint32_t i) {
    if (!kept[i]) ++count;
    kept[i] = true;
  };
  for (std::uint32_t i = 0; i < samples; i += k) keep(i);
  keep(samples - 1);
  std::vector<std::uint32_t> steps;
  for (std::uint32_t i = 0; i + 1 < samples; ++i)
    if (jumps[i] > cell) steps.push_back(i);
  std::stable_sort(steps.begin(), steps.end(),
                   [&](std::uint32_t a, std::uint32_t b) { return jumps[a] > jumps[b]; });
  for (const std::uint32_t i : steps) {
    if (count + !kept[i] + !kept[i + 1] > kMaxStepSide) break;
    keep(i);
    keep(i + 1);
  }
  std::vector<std::uint32_t> out;
  for (std::uint32_t i = 0; i < samples; ++i)
    if (kept[i]) out.push_back(i);
  return out;
}

// The terrain's heightfield on a grid of its samples: every k-th so that no side has more than
// 257 vertices, with the last row and column and the steps' samples (KeptSamples).
MeshData TerrainMesh(const Terrain& t) {
  constexpr std::uint32_t kMaxSide = 257;
  const std::uint32_t k =
      std::max((std::max(t.samples_x, t.samples_z) - 1 + kMaxSide - 2) / (kMaxSide - 1), 1u);
  const auto height = [&](std::uint32_t x, std::uint32_t z) {
    return t.heights[static_cast<std::size_t>(z) * t.samples_x + x];
  };
  std::vector<float> jumps_x(t.samples_x - 1, 0.0f), jumps_z(t.samples_z - 1, 0.0f);
  for (std::uint32_t z = 0; z < t.samples_z; ++z)
    for (std::uint32_t x = 0; x < t.samples_x; ++x) {
      if (x + 1 < t.samples_x)
        jumps_x[x] = std::max(jumps_x[x], std::abs(height(x + 1, z) - height(x, z)));
      if (z + 1 < t.samples_z)
        jumps_z[z] = std::max(jumps_z[z], std::abs(height(x, z + 1) - height(x, z)));
    }
  const std::vector<std::uint32_t> xs = KeptSamples(t.samples_x, k, jumps_x, t.cell);
  const std::vector<std::uint32_t> zs = KeptSamples(t.samples_z, k, jumps_z, t.cell);
  const auto nx = static_cast<std::uint32_t>(xs.size()), nz = static_cast<std::uint32_t>(zs.size());
  MeshData m;
  for (std::uint32_t z = 0; z < nz; ++z)
    for (std::uint32_t x = 0; x < nx; ++x) {
      const std::uint32_t sx = xs[x], sz = zs[z];
      m.positions.push_back(t.origin_ws + glm::vec3(static_cast<float>(sx) * t.cell, height(sx, sz),
                                                    static_cast<float>(sz) * t.cell));
      // The slope between the kept neighbours on either side.
      const std::uint32_t x0 = xs[x > 0 ? x - 1 : x], x1 = xs[x + 1 < nx ? x + 1 : x];
      const std::uint32_t z0 = zs[z > 0 ? z - 1 : z], z1 = zs[z + 1 < nz ? z + 1 : z];
      const float dx = (height(x1, sz) - height(x0, sz)) / (static_cast<float>(x1 - x0) * t.cell);
      const float dz = (height(sx, z1) - height(sx, z0)) / (static_cast<float>(z1 - z0) * t.cell);
      m.normals.push_back(glm::normalize(glm::vec3(-dx, 1.0f, -dz)));
    }
  for (std::uint32_t z = 0; z + 1 < nz; ++z)
    for (std::uint32_t x = 0; x + 1 < nx; ++x) {
      const std::uint32_t i = z * nx + x;
      m.indices.insert(m.indices.end(), {i, i + nx, i + 1, i + 1, i + nx, i + nx + 1});
    }
  return m;
}

std::vector<double> Doubles(std::span<const float> v) { return {v.begin(), v.end()}; }

// The terrain as a mesh of its own and a root node of the scene.
void AddTerrain(Builder& b, const Terrain& terrain, tinygltf::Scene& scene) {
  b.model.meshes.push_back(
      AddMesh(b, TerrainMesh(terrain), b.Material("terrain", 0.55, 0.55, 0.52), false, "terrain"));
  tinygltf::Node node;
  node.name = "terrain";
  node.mesh = static_cast<int>(b.model.meshes.size() - 1);
  b.model.nodes.push_back(node);
  scene.nodes.push_back(static_cast<int>(b.model.nodes.size() - 1));
}

// The animation's keys. A joint's translation is keyed only where it leaves its rest offset (the
// root's, which carries the walk, always is), a rotation only where it leaves its first frame's:
// the solvers keep bone lengths, so translations would be 12 of every joint's 28 bytes a frame
// for nothing. Keyed channels lie one run of frames each in two views, on one time accessor.
struct Keys {
  std::size_t joints = 0, frames = 0;
  // Per humanoid h and joint j, at h * joints + j: the node's own rotation and translation (the
  // first frame's, or the rest offset where it is not keyed) and the index of the channel's first
  // key in `rotations` or `translations`, kNotKeyed where it is not keyed.
  std::vector<glm::quat> node_rotations;
  std::vector<glm::vec3> node_translations;
  std::vector<std::size_t> rotation_keys, translation_keys;
  std::vector<glm::quat> rotations;
  std::vector<glm::vec3> translations;
  int rotation_view = -1, translation_view = -1, time_accessor = -1;
};

constexpr std::size_t kNotKeyed = SIZE_MAX;
// How far a channel may stay from its node's value and be left out: well below float rounding
// of a pose that is read back within 1e-5 m through a chain of joints (0.5e-6 of a unit
// quaternion's components is 1e-6 rad).
constexpr float kStillTranslation = 1e-6f, kStillRotation = 0.5e-6f;

Keys AddKeys(Builder& b, const CrowdRecording& r) {
  const Rig& rig = r.rig();
  Keys keys;
  keys.joints = rig.joints.size();
  keys.frames = r.frames();
  const std::size_t joints = keys.joints, frames = keys.frames, n = r.humanoids();
  keys.node_rotations.resize(n * joints);
  keys.node_translations.resize(n * joints);
  std::vector<float> moved_rotation(n * joints, 0.0f), moved_translation(n * joints, 0.0f);
  std::vector<glm::quat> local_q(joints);
  std::vector<glm::vec3> local_t(joints);
  // First pass: each node's value, and how far each channel moves from it.
  for (std::size_t h = 0; h < n; ++h)
    for (std::size_t j = 0; j < joints; ++j) {
      const std::uint32_t parent = rig.joints[j].parent;
      if (parent == CROWDIK_NO_PARENT) continue;
      const glm::quat parent_rest = rig.rest_rotations.empty() ? glm::quat(1.0f, 0.0f, 0.0f, 0.0f)
                                                               : rig.rest_rotations[parent];
      keys.node_translations[h * joints + j] =
          glm::conjugate(parent_rest) * (rig.joints[j].offset_ls * r.scale(h));
    }
  for (std::size_t f = 0; f < frames; ++f)
    for (std::size_t h = 0; h < n; ++h) {
      WorldToLocal(rig, r.Poses(f, h), local_q, local_t);
      for (std::size_t j = 0; j < joints; ++j) {
        const std::size_t i = h * joints + j;
        if (f == 0) keys.node_rotations[i] = local_q[j];
        if (f == 0 && j == 0) keys.node_translations[i] = local_t[j];
        const glm::quat q = keys.node_rotations[i];
        const glm::quat d = glm::dot(q, local_q[j]) < 0.0f ? local_q[j] + q : local_q[j] - q;
        moved_rotation[i] =
            std::max(moved_rotation[i], std::max(std::max(std::abs(d.x), std::abs(d.y)),
                                                 std::max(std::abs(d.z), std::abs(d.w))));
        const glm::vec3 t = glm::abs(local_t[j] - keys.node_translations[i]);
        moved_translation[i] = std::max(moved_translation[i], std::max(std::max(t.x, t.y), t.z));
      }
    }
  keys.rotation_keys.assign(n * joints, kNotKeyed);
  keys.translation_keys.assign(n * joints, kNotKeyed);
  std::size_t rotation_count = 0, translation_count = 0;
  for (std::size_t i = 0; i < n * joints; ++i) {
    if (moved_rotation[i] > kStillRotation) {
      keys.rotation_keys[i] = rotation_count;
      rotation_count += frames;
    }
    if (i % joints == 0 || moved_translation[i] > kStillTranslation) {
      keys.translation_keys[i] = translation_count;
      translation_count += frames;
    }
  }
  // Second pass: the keys of the channels that move.
  keys.rotations.resize(rotation_count);
  keys.translations.resize(translation_count);
  for (std::size_t f = 0; f < frames; ++f)
    for (std::size_t h = 0; h < n; ++h) {
      WorldToLocal(rig, r.Poses(f, h), local_q, local_t);
      for (std::size_t j = 0; j < joints; ++j) {
        const std::size_t i = h * joints + j;
        if (keys.rotation_keys[i] != kNotKeyed)
          keys.rotations[keys.rotation_keys[i] + f] = local_q[j];
        if (keys.translation_keys[i] != kNotKeyed)
          keys.translations[keys.translation_keys[i] + f] = local_t[j];
      }
    }
  // glTF stores a quaternion x, y, z, w: glm::quat's order in memory here (no
  // GLM_FORCE_QUAT_DATA_WXYZ); a check keeps it so.
  static_assert(offsetof(glm::quat, x) == 0 && offsetof(glm::quat, w) == 3 * sizeof(float));
  if (!keys.rotations.empty())
    keys.rotation_view =
        b.View(keys.rotations.data(), keys.rotations.size() * sizeof(glm::quat), 0);
  keys.translation_view =
      b.View(keys.translations.data(), keys.translations.size() * sizeof(glm::vec3), 0);

  std::vector<float> times(frames);
  for (std::size_t f = 0; f < frames; ++f) times[f] = static_cast<float>(f) / r.fps();
  keys.time_accessor = b.Accessor(b.View(times.data(), frames * sizeof(float), 0), 0, kFloat,
                                  frames, TINYGLTF_TYPE_SCALAR);
  b.model.accessors[static_cast<std::size_t>(keys.time_accessor)].minValues = {times.front()};
  b.model.accessors[static_cast<std::size_t>(keys.time_accessor)].maxValues = {times.back()};
  return keys;
}

// Inverse bind matrices per humanoid, column-major: from the rest pose at its scale into the
// joint's own frame, v -> conjugate(rest rotation) * s * (v - rest position). Returns their view.
int AddInverseBinds(Builder& b, const CrowdRecording& r, std::span<const glm::vec3> rest) {
  const Rig& rig = r.rig();
  const std::size_t joints = rig.joints.size(), n = r.humanoids();
  std::vector<float> bind(n * joints * 16, 0.0f);
  for (std::size_t h = 0; h < n; ++h)
    for (std::size_t j = 0; j < joints; ++j) {
      const float s = r.scale(h);
      const glm::quat to_joint = glm::conjugate(
          rig.rest_rotations.empty() ? glm::quat(1.0f, 0.0f, 0.0f, 0.0f) : rig.rest_rotations[j]);
      const glm::mat3 m3 = glm::mat3_cast(to_joint) * s;
      const glm::vec3 t = to_joint * (-s * rest[j]);
      float* m = &bind[(h * joints + j) * 16];
      for (int c = 0; c < 3; ++c)
        for (int k = 0; k < 3; ++k) m[c * 4 + k] = m3[c][k];
      m[12] = t.x;
      m[13] = t.y;
      m[14] = t.z;
      m[15] = 1.0f;
    }
  return b.View(bind.data(), bind.size() * sizeof(float), 0);
}

// The channels of node `self`, humanoid h's joint j at i = h * joints + j, that are keyed.
void AddChannels(Builder& b, const Keys& keys, std::size_t i, int self,
                 tinygltf::Animation& animation) {
  const auto add = [&](int output, const char* path) {
    tinygltf::AnimationSampler sampler;
    sampler.input = keys.time_accessor;
    sampler.output = output;
    sampler.interpolation = "LINEAR";
    animation.samplers.push_back(sampler);
    tinygltf::AnimationChannel channel;
    channel.sampler = static_cast<int>(animation.samplers.size() - 1);
    channel.target_node = self;
    channel.target_path = path;
    animation.channels.push_back(channel);
  };
  if (keys.rotation_keys[i] != kNotKeyed)
    add(b.Accessor(keys.rotation_view, keys.rotation_keys[i] * sizeof(glm::quat), kFloat,
                   keys.frames, TINYGLTF_TYPE_VEC4),
        "rotation");
  if (keys.translation_keys[i] != kNotKeyed)
    add(b.Accessor(keys.translation_view, keys.translation_keys[i] * sizeof(glm::vec3), kFloat,
                   keys.frames, TINYGLTF_TYPE_VEC3),
        "translation");
}

// The walkers' bodies: the box mesh and its inverse bind matrices (one per joint), or the
// character's and theirs (CharacterBinds).
struct Bodies {
  const crowd_glb::CharacterBody* character = nullptr;
  tinygltf::Mesh boxes;
  int bind_view = -1;
};

// Humanoid h: a root node "h<h>" of the scene above its skeleton's nodes (posed at the first
// frame) with their channels, its skin and its body's mesh, each its own, on root nodes.
void AddHumanoid(Builder& b, const CrowdRecording& r, const Keys& keys, const Bodies& bodies,
                 std::size_t h, tinygltf::Scene& scene, tinygltf::Animation& animation) {
  const Rig& rig = r.rig();
  const std::size_t joints = rig.joints.size();
  // Named by its index in the crowd: the files of one crowd's parts name their walkers apart.
  const std::string name = "h" + std::to_string(r.first_humanoid() + h);
  tinygltf::Node walker;
  walker.name = name;
  b.model.nodes.push_back(walker);
  const int walker_node = static_cast<int>(b.model.nodes.size() - 1);
  scene.nodes.push_back(walker_node);
  const int first = walker_node + 1;
  for (std::size_t j = 0; j < joints; ++j) {
    const std::size_t key = h * joints + j;
    tinygltf::Node node;
    node.name = name + "/" + rig.joint_names[j];
    const glm::quat q = keys.node_rotations[key];
    const glm::vec3 t = keys.node_translations[key];
    node.rotation = {q.x, q.y, q.z, q.w};
    node.translation = Doubles(std::span<const float>(&t.x, 3));
    b.model.nodes.push_back(node);
    const int self = first + static_cast<int>(j);
    const std::uint32_t parent = rig.joints[j].parent;
    b.model
        .nodes[static_cast<std::size_t>(
            parent == CROWDIK_NO_PARENT ? walker_node : first + static_cast<int>(parent))]
        .children.push_back(self);
    AddChannels(b, keys, key, self, animation);
  }
  if (bodies.character) {
    crowd_glb::AddCharacterInstance(b, *bodies.character, h, name, r.scale(h), first,
                                    bodies.bind_view, scene);
    return;
  }
  tinygltf::Skin skin;
  skin.name = name;
  skin.inverseBindMatrices = b.Accessor(bodies.bind_view, h * joints * 16 * sizeof(float), kFloat,
                                        joints, TINYGLTF_TYPE_MAT4);
  for (std::size_t j = 0; j < joints; ++j) skin.joints.push_back(first + static_cast<int>(j));
  skin.skeleton = first;
  b.model.skins.push_back(skin);
  tinygltf::Mesh mesh = bodies.boxes;
  mesh.name = name + "/body";
  b.model.meshes.push_back(mesh);
  tinygltf::Node body_node;
  body_node.name = name + "/body";
  body_node.mesh = static_cast<int>(b.model.meshes.size() - 1);
  body_node.skin = static_cast<int>(b.model.skins.size() - 1);
  b.model.nodes.push_back(body_node);
  scene.nodes.push_back(static_cast<int>(b.model.nodes.size() - 1));
}

}  // namespace

Error WriteCrowdGlb(const CrowdRecording& r, const std::string& path) {
  return WriteCrowdGlb(r, path, CrowdGlbBody{});
}

Error WriteCrowdGlb(const CrowdRecording& r, const std::string& path, const CrowdGlbBody& body) {
  if (r.frames() == 0 || r.humanoids() == 0)
    return InvalidInput("recording: no frame or no humanoid to write to " + path);
  const Rig& rig = r.rig();
  if (body.character && (body.character->rig.joint_names != rig.joint_names ||
                         body.character->rig.rest_rotations != rig.rest_rotations))
    return InvalidInput("the character of '" + body.gltf.string() +
                        "' has another rig than the recording: its body cannot be written to " +
                        path);
  Builder b;
  b.model.asset.version = "2.0";
  b.model.asset.generator = "crowdik";
  b.model.buffers.resize(1);
  tinygltf::Scene scene;
  scene.name = "crowd";
  Bodies bodies;
  crowd_glb::CharacterBody character;
  std::vector<float> scales(r.humanoids());
  for (std::size_t h = 0; h < r.humanoids(); ++h) scales[h] = r.scale(h);
  if (body.character) {
    // First: the file's materials keep their indices.
    try {
      crowd_glb::CopyCharacterBody(b, body.gltf, *body.character, character);
    } catch (const json_reader::ReadError& e) {
      return e.error;
    }
    bodies.character = &character;
  }
  if (r.terrain()) AddTerrain(b, *r.terrain(), scene);
  const std::vector<glm::vec3> rest = RestPositions(rig);
  if (bodies.character) {
    const std::vector<float> binds = crowd_glb::CharacterBinds(character, scales);
    bodies.bind_view = b.View(binds.data(), binds.size() * sizeof(float), 0);
  } else {
    bodies.boxes = AddMesh(b, Body(rig, rest), b.Material("body", 0.9, 0.45, 0.1), true, "body");
    bodies.bind_view = AddInverseBinds(b, r, rest);
  }
  const Keys keys = AddKeys(b, r);
  tinygltf::Animation animation;
  animation.name = "crowd";
  for (std::size_t h = 0; h < r.humanoids(); ++h)
    AddHumanoid(b, r, keys, bodies, h, scene, animation);
  b.model.animations.push_back(animation);
  b.model.scenes.push_back(scene);
  b.model.defaultScene = 0;

  // Written through a stream whose state is checked after the last byte is flushed: tinygltf's
  // own file writer reports success on a full disk.
  return WriteWhole(path, [&](const std::string& part) -> Error {
    std::ofstream out(part, std::ios::binary | std::ios::trunc);
    if (!out) return IoError("write", part);
    errno = 0;
    tinygltf::TinyGLTF writer;
    const bool written = writer.WriteGltfSceneToStream(&b.model, out, false, true);
    out.flush();
    if (!written || !out) return IoError("write", part);
    out.close();
    if (!out) return IoError("write", part);
    return {};
  });
}

}  // namespace crowdik
