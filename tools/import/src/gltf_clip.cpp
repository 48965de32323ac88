// glTF animation clips (crowdik/character.h, LoadGltfClip): tinygltf reads the file; its nodes
// are matched to the character's joints by name; the animation's channels are sampled at a
// fixed rate into a pose of every node, and each rig joint's rotation from that file's rest
// pose (its world frame times the inverse of its rest frame) becomes the rig's local rotation,
// so that a clip made on another file of the same skeleton, with other joint frames, plays the
// same motion.
#include <crowdik/character.h>
#include <crowdik/scene.h>

#include "gltf_model.h"
#include "json_reader.h"

#include <glm/gtc/quaternion.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>

namespace crowdik {

namespace {

using gltf::NodeName;
using json_reader::JsonError;

constexpr double kSamplesPerSecond = 60.0;
constexpr double kMaxSeconds = 3600.0;
constexpr double kLoopDegrees = 15.0;
constexpr double kLoopHeight = 0.05;  // metres
constexpr std::uint64_t kMaxClipJointSamples = std::uint64_t{1} << 22;
constexpr std::uint64_t kMaxClipNodeSamples = std::uint64_t{1} << 26;

enum class Path { kTranslation, kRotation, kScale };
enum class Interpolation { kLinear, kStep, kCubic };

// One channel: a node's translation, rotation or scale keyed over time.
struct Track {
  std::size_t node;
  Path path;
  Interpolation interpolation;
  std::vector<float> times;
  std::vector<float> values;  // per key `components` floats (CUBICSPLINE: in-tangent, value,
                              // out-tangent)
  int components;
};

// The track's value at time t (before its first key: the first; after its last: the last).
glm::dvec4 Evaluate(const Track& t, double time) {
  const auto c = static_cast<std::size_t>(t.components);
  const std::size_t per_key = t.interpolation == Interpolation::kCubic ? 3 * c : c;
  const std::size_t value = t.interpolation == Interpolation::kCubic ? c : 0;
  const auto at = [&](std::size_t key, std::size_t part) {
    glm::dvec4 v(0.0);
    for (std::size_t i = 0; i < c; ++i) v[static_cast<int>(i)] = t.values[key * per_key + part + i];
    return v;
  };
  const std::size_t keys = t.times.size();
  if (time <= t.times.front()) return at(0, value);
  if (time >= t.times.back()) return at(keys - 1, value);
  const auto upper = std::upper_bound(t.times.begin(), t.times.end(), static_cast<float>(time));
  const std::size_t k1 = static_cast<std::size_t>(upper - t.times.begin()), k0 = k1 - 1;
  const double t0 = t.times[k0], t1 = t.times[k1], span = t1 - t0;
  const double u = span > 0.0 ? (time - t0) / span : 0.0;
  if (t.interpolation == Interpolation::kStep) return at(k0, value);
  if (t.interpolation == Interpolation::kCubic) {
    // glTF's cubic Hermite spline: values and tangents (scaled by the keys' distance).
    const double u2 = u * u, u3 = u2 * u;
    return (2 * u3 - 3 * u2 + 1) * at(k0, c) + (u3 - 2 * u2 + u) * span * at(k0, 2 * c) +
           (-2 * u3 + 3 * u2) * at(k1, c) + (u3 - u2) * span * at(k1, 0);
  }
  if (t.path != Path::kRotation) return glm::mix(at(k0, 0), at(k1, 0), u);
  const glm::dvec4 a = at(k0, 0), b = at(k1, 0);
  const glm::dquat q = glm::slerp(glm::normalize(glm::dquat(a.w, a.x, a.y, a.z)),
                                  glm::normalize(glm::dquat(b.w, b.x, b.y, b.z)), u);
  return {q.x, q.y, q.z, q.w};
}

const tinygltf::Animation& FindAnimation(const tinygltf::Model& m, std::string_view name,
                                         std::string& label) {
  if (m.animations.empty()) throw JsonError("glTF file has no animation");
  std::string names;
  for (std::size_t a = 0; a < m.animations.size(); ++a)
    names += (a ? ", '" : "'") + m.animations[a].name + "'";
  if (name.empty()) {
    if (m.animations.size() != 1)
      throw JsonError("glTF file has " + std::to_string(m.animations.size()) +
                      " animations: name one of " + names);
    label = m.animations[0].name.empty() ? "animation 0" : m.animations[0].name;
    return m.animations[0];
  }
  for (const tinygltf::Animation& a : m.animations)
    if (a.name == name) {
      label = a.name;
      return a;
    }
  throw JsonError("glTF file has no animation '" + std::string(name) + "' (it has " + names + ")");
}

std::vector<Track> ReadTracks(const tinygltf::Model& m, const tinygltf::Animation& animation,
                              const std::string& what) {
  std::vector<Track> tracks;
  for (std::size_t k = 0; k < animation.channels.size(); ++k) {
    const tinygltf::AnimationChannel& ch = animation.channels[k];
    const std::string channel = what + " channel " + std::to_string(k);
    if (ch.target_path == "weights") continue;  // morph targets: not a skeleton's
    Track t{};
    if (ch.target_path == "translation")
      t.path = Path::kTranslation, t.components = 3;
    else if (ch.target_path == "rotation")
      t.path = Path::kRotation, t.components = 4;
    else if (ch.target_path == "scale")
      t.path = Path::kScale, t.components = 3;
    else
      throw JsonError(channel + " animates '" + ch.target_path + "', not a node's transform");
    if (ch.target_node < 0 || static_cast<std::size_t>(ch.target_node) >= m.nodes.size())
      throw JsonError(channel + " targets node " + std::to_string(ch.target_node) +
                      ", which does not exist");
    t.node = static_cast<std::size_t>(ch.target_node);
    if (m.nodes[t.node].matrix.size() == 16)
      throw JsonError(channel + " animates node '" + NodeName(m, t.node) +
                      "', which has a matrix (glTF animates only nodes given by translation, "
                      "rotation and scale)");
    if (ch.sampler < 0 || static_cast<std::size_t>(ch.sampler) >= animation.samplers.size())
      throw JsonError(channel + " names sampler " + std::to_string(ch.sampler) +
                      ", which does not exist");
    const tinygltf::AnimationSampler& s = animation.samplers[static_cast<std::size_t>(ch.sampler)];
    if (s.interpolation == "LINEAR" || s.interpolation.empty())
      t.interpolation = Interpolation::kLinear;
    else if (s.interpolation == "STEP")
      t.interpolation = Interpolation::kStep;
    else if (s.interpolation == "CUBICSPLINE")
      t.interpolation = Interpolation::kCubic;
    else
      throw JsonError(channel + " interpolation must be LINEAR, STEP or CUBICSPLINE, not '" +
                      s.interpolation + "'");
    t.times = gltf::ReadFloats(m, s.input, 1, channel + " times");
    t.values = gltf::ReadFloats(m, s.output, t.components, channel + " values");
    if (t.times.empty()) throw JsonError(channel + " has no keys");
    for (std::size_t i = 0; i < t.times.size(); ++i)
      if (!std::isfinite(t.times[i]) || (i > 0 && !(t.times[i] > t.times[i - 1])))
        throw JsonError(channel + " times must be finite and increasing");
    const std::size_t per_key = t.interpolation == Interpolation::kCubic ? 3u : 1u;
    if (t.values.size() != t.times.size() * per_key * static_cast<std::size_t>(t.components))
      throw JsonError(
          channel + " has " + std::to_string(t.times.size()) + " times and values for " +
          std::to_string(t.values.size() / per_key / static_cast<std::size_t>(t.components)) +
          " keys");
    for (const float v : t.values)
      if (!std::isfinite(v) || std::abs(v) > 1e6f)
        throw JsonError(channel + " has a value not finite or beyond 1e6");
    if (t.path == Path::kRotation && t.interpolation != Interpolation::kCubic)
      for (std::size_t key = 0; key < t.times.size(); ++key) {
        const float* q = &t.values[4 * key];
        if (!(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3] > 1e-12f))
          throw JsonError(channel + " turns node '" + NodeName(m, t.node) +
                          "' by a rotation of zero length (key " + std::to_string(key) + ")");
      }
    tracks.push_back(std::move(t));
  }
  if (tracks.empty()) throw JsonError(what + " animates no node");
  return tracks;
}

double Degrees(const glm::dquat& a, const glm::dquat& b) {
  const double d = std::min(std::abs(glm::dot(a, b)), 1.0);
  return 2.0 * std::acos(d) * 180.0 / std::numbers::pi;
}

}  // namespace

Error LoadGltfClip(std::span<const std::uint8_t> file, const std::filesystem::path& base,
                   const Character& character, std::string_view animation_name, Clip& out) {
  try {
    const Rig& rig = character.rig;
    const tinygltf::Model m = gltf::ReadModel(file, base);
    std::string label;
    const tinygltf::Animation& animation = FindAnimation(m, animation_name, label);
    const std::string what = "clip '" + label + "'";

    // The character's joints among the file's nodes, by name.
    std::map<std::string, std::size_t> node_of;
    for (std::size_t i = 0; i < m.nodes.size(); ++i)
      if (!m.nodes[i].name.empty() && !node_of.emplace(m.nodes[i].name, i).second)
        node_of[m.nodes[i].name] = m.nodes.size();  // two nodes of one name: ambiguous
    std::vector<std::size_t> node(rig.joints.size());
    for (std::size_t j = 0; j < rig.joints.size(); ++j) {
      const auto found = node_of.find(rig.joint_names[j]);
      if (found == node_of.end())
        throw JsonError(what + " is for another skeleton: its file has no joint '" +
                        rig.joint_names[j] + "' of the character");
      if (found->second == m.nodes.size())
        throw JsonError(what + ": its file has two nodes named '" + rig.joint_names[j] + "'");
      node[j] = found->second;
    }

    // The file's rest pose: its bones as long as the character's, its joints' rest frames.
    std::vector<int> parent;
    const std::vector<glm::dmat4> rest = gltf::WorldMatrices(m, parent);
    const glm::dquat to_crowdik(character.to_crowdik);
    std::vector<glm::dquat> rest_frame(rig.joints.size());
    std::vector<glm::dvec3> rest_position(rig.joints.size());
    for (std::size_t j = 0; j < rig.joints.size(); ++j) {
      rest_frame[j] = to_crowdik * gltf::JointFrame(rest[node[j]], rig.joint_names[j], "at rest");
      rest_position[j] = to_crowdik * glm::dvec3(rest[node[j]][3]);
      if (j == 0) continue;
      const std::size_t p = rig.joints[j].parent;
      const double clip_bone = glm::length(rest_position[j] - rest_position[p]);
      const double rig_bone = glm::length(glm::dvec3(rig.joints[j].offset_ls));
      if (!(std::abs(clip_bone - rig_bone) <= 0.02 * rig_bone + 1e-3))
        throw JsonError(what + " is for another skeleton: its bone from '" + rig.joint_names[p] +
                        "' to '" + rig.joint_names[j] + "' is " + std::to_string(clip_bone) +
                        " m long, the character's " + std::to_string(rig_bone) + " m");
    }

    const std::vector<Track> tracks = ReadTracks(m, animation, what);
    double first = tracks[0].times.front(), last = tracks[0].times.back();
    for (const Track& t : tracks) {
      first = std::min(first, static_cast<double>(t.times.front()));
      last = std::max(last, static_cast<double>(t.times.back()));
    }
    const double seconds = last - first;
    if (!(seconds > 0.0) || seconds > kMaxSeconds)
      throw JsonError(what + " lasts " + std::to_string(seconds) +
                      " s: a clip must last more than 0 s and at most an hour");
    const auto intervals =
        static_cast<std::uint32_t>(std::max(1.0, std::round(seconds * kSamplesPerSecond)));
    // Bounded memory and work: the clip's rotations, and every node posed at every sample.
    const std::uint64_t samples = std::uint64_t{intervals} + 1;
    if (samples * rig.joints.size() > kMaxClipJointSamples ||
        samples * (m.nodes.size() + tracks.size()) > kMaxClipNodeSamples)
      throw JsonError(what + " is too long to sample: " + std::to_string(samples) + " samples of " +
                      std::to_string(rig.joints.size()) + " joints and " +
                      std::to_string(m.nodes.size()) + " nodes (at most 2^22 joint-samples and " +
                      "2^26 node-samples)");

    // Each node's rest translation, rotation and scale, which the tracks override.
    struct Trs {
      glm::dvec3 t{0.0}, s{1.0};
      glm::dquat r{1.0, 0.0, 0.0, 0.0};
    };
    std::vector<Trs> rest_trs(m.nodes.size());
    for (std::size_t i = 0; i < m.nodes.size(); ++i) {
      const tinygltf::Node& n = m.nodes[i];
      if (n.translation.size() == 3)
        rest_trs[i].t = {n.translation[0], n.translation[1], n.translation[2]};
      if (n.rotation.size() == 4)
        rest_trs[i].r =
            glm::normalize(glm::dquat(n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2]));
      if (n.scale.size() == 3) rest_trs[i].s = {n.scale[0], n.scale[1], n.scale[2]};
    }

    Clip clip;
    clip.name = label;
    clip.samples = intervals + 1;
    clip.rate = static_cast<float>(intervals / seconds);
    const std::size_t joints = rig.joints.size();
    clip.locals.resize(clip.samples * joints);
    clip.root_positions.resize(clip.samples);
    std::vector<glm::dquat> first_locals(joints);
    std::vector<glm::dmat4> local(m.nodes.size());
    for (std::uint32_t k = 0; k < clip.samples; ++k) {
      const double time = k == intervals ? last : first + seconds * k / intervals;
      std::vector<Trs> pose = rest_trs;
      for (const Track& t : tracks) {
        const glm::dvec4 v = Evaluate(t, time);
        if (t.path == Path::kTranslation) pose[t.node].t = glm::dvec3(v);
        if (t.path == Path::kScale) pose[t.node].s = glm::dvec3(v);
        if (t.path == Path::kRotation) {
          // A cubic spline's value may pass through zero between keys: then the rest's.
          const glm::dquat q(v.w, v.x, v.y, v.z);
          if (glm::length(q) > 1e-9) pose[t.node].r = glm::normalize(q);
        }
      }
      for (std::size_t i = 0; i < m.nodes.size(); ++i)
        local[i] = m.nodes[i].matrix.size() == 16 ? gltf::LocalMatrix(m.nodes[i])
                                                  : gltf::Trs(pose[i].t, pose[i].r, pose[i].s);
      const std::vector<glm::dmat4> world = gltf::WorldMatrices(parent, local);
      const std::string when = "in " + what + " at " + std::to_string(time) + " s";
      // q_j, the joint's turn from rest in crowdik's frame: its frame now times its rest frame's
      // inverse; the rig's local rotation is q_j relative to its parent's q.
      std::vector<glm::dquat> turn(joints);
      for (std::size_t j = 0; j < joints; ++j) {
        turn[j] = to_crowdik * gltf::JointFrame(world[node[j]], rig.joint_names[j], when) *
                  glm::conjugate(rest_frame[j]);
        glm::dquat l = j == 0 ? turn[0] : glm::conjugate(turn[rig.joints[j].parent]) * turn[j];
        l = glm::normalize(l);
        if (k == 0) first_locals[j] = l;
        if (k == intervals && Degrees(l, first_locals[j]) > kLoopDegrees)
          throw JsonError(what + " does not loop: joint '" + rig.joint_names[j] + "' ends " +
                          std::to_string(Degrees(l, first_locals[j])) +
                          " degrees from where it starts (at most 15)");
        // Each rotation on the side of the previous sample's, for interpolation.
        glm::quat f(l);
        if (k > 0 && glm::dot(f, clip.locals[(k - 1) * joints + j]) < 0.0f) f = -f;
        clip.locals[k * joints + j] = f;
      }
      const glm::dvec3 root = to_crowdik * glm::dvec3(world[node[0]][3]);
      if (!(std::abs(root.x) <= 1e6 && std::abs(root.y) <= 1e6 && std::abs(root.z) <= 1e6))
        throw JsonError(what + " moves the root beyond 1e6 m");
      clip.root_positions[k] = glm::vec3(root);
    }
    if (std::abs(clip.root_positions.back().y - clip.root_positions.front().y) > kLoopHeight)
      throw JsonError(what + " does not loop: its root ends " +
                      std::to_string(clip.root_positions.back().y - clip.root_positions.front().y) +
                      " m higher than it starts (at most 0.05 m either way)");
    if (Error error = FindPlants(rig, clip)) throw JsonError(error.message);
    out = std::move(clip);
  } catch (const JsonError& e) {
    return InvalidInput(e.what());
  }
  return {};
}

Error ReadGltfClip(const std::filesystem::path& gltf, const Character& character,
                   std::string_view animation, Clip& clip) {
  std::string file;
  if (Error error = ReadFile(gltf, kMaxGltfBytes, file)) return error;
  if (Error error = LoadGltfClip({reinterpret_cast<const std::uint8_t*>(file.data()), file.size()},
                                 gltf.parent_path(), character, animation, clip))
    return {error.code, gltf.filename().string() + ": " + error.message};
  return {};
}

}  // namespace crowdik
