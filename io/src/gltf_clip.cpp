// glTF animation clips (crowdik/character.h, LoadGltfClip): tinygltf reads the file; its nodes
// are matched to the character's joints by name; the animation's channels are sampled at a
// fixed rate into a pose of every node, and each rig joint's rotation from that file's rest
// pose (its world frame times the inverse of its rest frame) becomes the rig's local rotation,
// so that a clip made on another file of the same skeleton, with other joint frames, plays the
// same motion.
#include <crowdik/character.h>
#include <crowdik/scene.h>

#include "gltf_clip_tracks.h"
#include "gltf_model.h"
#include "json_reader.h"
#include "role_map_internal.h"

#include <glm/gtc/quaternion.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>

namespace crowdik {

namespace {

using gltf::NodeName;
using gltf_clip::Evaluate;
using gltf_clip::FindAnimation;
using gltf_clip::Path;
using gltf_clip::ReadTracks;
using gltf_clip::Track;
using json_reader::ReadBoundary;
using json_reader::ReadError;

constexpr double kSamplesPerSecond = 60.0;
constexpr double kMaxSeconds = 3600.0;
constexpr double kLoopDegrees = 15.0;
constexpr double kLoopHeight = 0.05;  // metres
constexpr double kMinSeconds = 0.1;
constexpr double kMaxBoneDegrees = 10.0;  // a bone's rest direction, clip file vs character
constexpr std::uint64_t kMaxClipJointSamples = std::uint64_t{1} << 22;
constexpr std::uint64_t kMaxClipNodeSamples = std::uint64_t{1} << 26;

double Degrees(const glm::dquat& a, const glm::dquat& b) {
  const double d = std::min(std::abs(glm::dot(a, b)), 1.0);
  return 2.0 * std::acos(d) * 180.0 / std::numbers::pi;
}

// The file's node for each of the character's joints, by name (NodeName: "node 7" for one
// without): among the skins' joints first, then the other nodes (a mesh may share a bone's name).
std::vector<std::size_t> JointNodes(const tinygltf::Model& m, const Rig& rig,
                                    const std::string& what) {
  std::vector<char> in_skin(m.nodes.size(), 0);
  for (const tinygltf::Skin& skin : m.skins)
    for (const int j : skin.joints)
      if (j >= 0 && static_cast<std::size_t>(j) < m.nodes.size())
        in_skin[static_cast<std::size_t>(j)] = 1;
  const std::size_t ambiguous = m.nodes.size();
  std::map<std::string, std::size_t> joint_of, node_of;
  for (std::size_t i = 0; i < m.nodes.size(); ++i) {
    auto& names = in_skin[i] ? joint_of : node_of;
    if (!names.emplace(NodeName(m, i), i).second) names[NodeName(m, i)] = ambiguous;
  }
  std::vector<std::size_t> node(rig.joints.size());
  for (std::size_t j = 0; j < rig.joints.size(); ++j) {
    auto found = joint_of.find(rig.joint_names[j]);
    if (found == joint_of.end()) found = node_of.find(rig.joint_names[j]);
    if (found == node_of.end())
      throw ReadError(what + " is for another skeleton: its file has no joint '" +
                      rig.joint_names[j] + "' of the character");
    if (found->second == ambiguous)
      throw ReadError(what + ": its file has two joints named '" + rig.joint_names[j] + "'");
    node[j] = found->second;
  }
  return node;
}

// Spreads what the last sample misses of closing the loop (its pose is the first's, its root
// height the first's) over the clip: each joint's rotation is turned by the share k / m of the
// turn from its last to its first rotation, the root raised by that share of the difference.
void CloseLoop(std::size_t joints, Clip& clip) {
  const std::uint32_t m = clip.samples - 1;
  for (std::size_t j = 0; j < joints; ++j) {
    const glm::dquat first(clip.locals[j]), last(clip.locals[m * joints + j]);
    glm::dquat gap = first * glm::conjugate(last);
    if (gap.w < 0.0) gap = -gap;
    for (std::uint32_t k = 1; k <= m; ++k) {
      const glm::dquat share = glm::slerp(glm::dquat(1.0, 0.0, 0.0, 0.0), gap,
                                          static_cast<double>(k) / static_cast<double>(m));
      glm::quat q(glm::normalize(share * glm::dquat(clip.locals[k * joints + j])));
      if (glm::dot(q, clip.locals[(k - 1) * joints + j]) < 0.0f) q = -q;
      clip.locals[k * joints + j] = q;
    }
    clip.locals[m * joints + j] = clip.locals[j];
  }
  const float rise = clip.root_positions[0].y - clip.root_positions[m].y;
  for (std::uint32_t k = 1; k <= m; ++k)
    clip.root_positions[k].y += rise * static_cast<float>(k) / static_cast<float>(m);
  clip.root_positions[m].y = clip.root_positions[0].y;
}

// A bone of the clip file's rest pose (`clip_bone`, from joint j's parent to j in crowdik's
// frame) checked against the character's: as long (within 2 % plus 1 mm) and pointing the same
// way (within kMaxBoneDegrees), since a clip is its rotations from the file's rest pose.
void CheckRestBone(const Rig& rig, std::size_t j, const glm::dvec3& clip_bone,
                   const std::string& what) {
  const std::size_t p = rig.joints[j].parent;
  const glm::dvec3 rig_bone(rig.joints[j].offset_ls);
  const double clip_length = glm::length(clip_bone), rig_length = glm::length(rig_bone);
  const std::string bone =
      "its bone from '" + rig.joint_names[p] + "' to '" + rig.joint_names[j] + "'";
  if (!(std::abs(clip_length - rig_length) <= 0.02 * rig_length + 1e-3))
    throw ReadError(what + " is for another skeleton: " + bone + " is " +
                    std::to_string(clip_length) + " m long, the character's " +
                    std::to_string(rig_length) + " m");
  if (rig_length > 1e-6 && clip_length > 1e-6) {
    const double degrees =
        std::acos(
            std::clamp(glm::dot(clip_bone, rig_bone) / (clip_length * rig_length), -1.0, 1.0)) *
        180.0 / std::numbers::pi;
    if (degrees > kMaxBoneDegrees)
      throw ReadError(what + " is for another rest pose: " + bone + " points " +
                      std::to_string(degrees) +
                      " degrees away from the character's at rest (at most 10)");
  }
}

// Each rig joint's rest frame in the clip file, in crowdik's frame (`rest`: every node's world
// matrix at rest), its bones, scaled as the character's (Character::scale), checked against the
// character's (CheckRestBone).
std::vector<glm::dquat> RestFrames(const Character& character, const std::vector<std::size_t>& node,
                                   const std::vector<glm::dmat4>& rest, const std::string& what) {
  const Rig& rig = character.rig;
  const glm::dquat to_crowdik(character.to_crowdik);
  std::vector<glm::dquat> rest_frame(rig.joints.size());
  std::vector<glm::dvec3> rest_position(rig.joints.size());
  for (std::size_t j = 0; j < rig.joints.size(); ++j) {
    rest_frame[j] = to_crowdik * gltf::JointFrame(rest[node[j]], rig.joint_names[j], "at rest");
    rest_position[j] = to_crowdik * glm::dvec3(rest[node[j]][3]) * double{character.scale};
    if (j > 0) CheckRestBone(rig, j, rest_position[j] - rest_position[rig.joints[j].parent], what);
  }
  return rest_frame;
}

// Every node's world matrix at the clip file's rest pose (and every node's parent): the pose
// the character's rest is, so that a clip is its rotations from that pose. Where the character
// was read from its bind pose (Character::bind_pose) and a skin of the file has the rig's root
// joint, that skin's bind pose (gltf::ReadRestPose: a file whose nodes rest in a crouch with
// T-pose inverse bind matrices plays from the T-pose); else the nodes' transforms.
std::vector<glm::dmat4> RestWorld(const tinygltf::Model& m, std::size_t root_node, bool bind_pose,
                                  std::vector<int>& parent) {
  std::vector<glm::dmat4> world = gltf::WorldMatrices(m, parent);
  if (!bind_pose) return world;
  for (std::size_t skin = 0; skin < m.skins.size(); ++skin) {
    const std::vector<int>& joints = m.skins[skin].joints;
    if (std::find(joints.begin(), joints.end(), static_cast<int>(root_node)) != joints.end())
      return gltf::ReadRestPose(m, skin, false).world;
  }
  return world;
}

// The nodes that pose the rig's joints: the joints and every node above them (`posing`, per
// node), in `order` parents first.
struct Posing {
  std::vector<char> posing;
  std::vector<std::size_t> order;
};
Posing PosingNodes(std::size_t nodes, const std::vector<std::size_t>& node,
                   const std::vector<int>& parent) {
  Posing p{std::vector<char>(nodes, 0), {}};
  std::vector<std::size_t> chain;
  for (const std::size_t n : node) {
    chain.clear();
    for (int k = static_cast<int>(n); k >= 0 && !p.posing[static_cast<std::size_t>(k)];
         k = parent[static_cast<std::size_t>(k)])
      chain.push_back(static_cast<std::size_t>(k));
    for (auto k = chain.rbegin(); k != chain.rend(); ++k) {
      p.posing[*k] = 1;
      p.order.push_back(*k);
    }
  }
  return p;
}

// The clip's time span (from its tracks' first key to their last) and the intervals it is
// sampled in, kSamplesPerSecond a second: refused when it lasts less than kMinSeconds or more
// than kMaxSeconds, or when sampling it would take more than the bounded memory and work (the
// clip's rotations, and every posing node and channel at every sample).
struct Span {
  double first, last, seconds;
  std::uint32_t intervals;
};
Span SampleSpan(const std::vector<Track>& tracks, std::size_t joints, std::size_t posing_nodes,
                const std::string& what) {
  Span span{tracks[0].times.front(), tracks[0].times.back(), 0.0, 0};
  for (const Track& t : tracks) {
    span.first = std::min(span.first, static_cast<double>(t.times.front()));
    span.last = std::max(span.last, static_cast<double>(t.times.back()));
  }
  span.seconds = span.last - span.first;
  if (!(span.seconds >= kMinSeconds) || span.seconds > kMaxSeconds)
    throw ReadError(what + " lasts " + std::to_string(span.seconds) +
                    " s: a clip must last from 0.1 s to an hour");
  span.intervals =
      static_cast<std::uint32_t>(std::max(1.0, std::round(span.seconds * kSamplesPerSecond)));
  const std::uint64_t samples = std::uint64_t{span.intervals} + 1;
  if (samples * joints > kMaxClipJointSamples ||
      samples * (posing_nodes + tracks.size()) > kMaxClipNodeSamples)
    throw ReadError(what + " is too long to sample: " + std::to_string(samples) + " samples of " +
                    std::to_string(joints) + " joints, " + std::to_string(posing_nodes) +
                    " nodes posing them and " + std::to_string(tracks.size()) +
                    " channels (at most 2^22 joint-samples " +
                    "and 2^26 node- and channel-samples)");
  return span;
}

// What sampling reads: the file, the rig, each rig joint's node and rest frame (RestFrames),
// every node's parent, the posing nodes and the animation's tracks on them.
struct Source {
  const tinygltf::Model& m;
  const Rig& rig;
  glm::dquat to_crowdik;
  double scale;  // Character::scale: the clip's positions scaled as the rig's lengths are
  std::vector<std::size_t> node;
  std::vector<int> parent;
  std::vector<glm::dquat> rest_frame;
  Posing posing;
  std::vector<Track> tracks;
};

// Every posing node's world matrix at `time` (into `world`): its rest transform (`rest_trs`)
// with what the tracks give at that time in place of it.
void PoseNodes(const Source& s, const std::vector<gltf::Trs>& rest_trs, double time,
               std::vector<gltf::Trs>& pose, std::vector<glm::dmat4>& world) {
  for (const std::size_t n : s.posing.order) pose[n] = rest_trs[n];
  for (const Track& t : s.tracks) {
    const glm::dvec4 v = Evaluate(t, time);
    if (t.path == Path::kTranslation) pose[t.node].t = glm::dvec3(v);
    if (t.path == Path::kScale) pose[t.node].s = glm::dvec3(v);
    if (t.path == Path::kRotation) {
      // A cubic spline's value may pass through zero between keys: then the rest's.
      const glm::dquat q(v.w, v.x, v.y, v.z);
      if (glm::length(q) > 1e-9) pose[t.node].r = glm::normalize(q);
    }
  }
  for (const std::size_t n : s.posing.order) {
    const glm::dmat4 local =
        s.m.nodes[n].matrix.size() == 16 ? gltf::LocalMatrix(s.m.nodes[n]) : pose[n].Matrix();
    const int p = s.parent[n];
    world[n] = p < 0 ? local : world[static_cast<std::size_t>(p)] * local;
  }
}

// Sample k of the clip from the nodes' world matrices: each joint's turn from rest in crowdik's
// frame (its frame now times its rest frame's inverse; `turn` per joint), the rig's local
// rotation that relative to its parent's, and the root's place.
void SampleJoints(const Source& s, const std::vector<glm::dmat4>& world, std::uint32_t k,
                  const std::string& what, const std::string& when, std::vector<glm::dquat>& turn,
                  Clip& clip) {
  const std::size_t joints = s.rig.joints.size();
  for (std::size_t j = 0; j < joints; ++j) {
    turn[j] = s.to_crowdik * gltf::JointFrame(world[s.node[j]], s.rig.joint_names[j], when) *
              glm::conjugate(s.rest_frame[j]);
    const glm::dquat l =
        glm::normalize(j == 0 ? turn[0] : glm::conjugate(turn[s.rig.joints[j].parent]) * turn[j]);
    // Each rotation on the side of the previous sample's, for interpolation.
    glm::quat f(l);
    if (k > 0 && glm::dot(f, clip.locals[(k - 1) * joints + j]) < 0.0f) f = -f;
    clip.locals[k * joints + j] = f;
  }
  const glm::dvec3 root = s.to_crowdik * glm::dvec3(world[s.node[0]][3]) * s.scale;
  if (!(std::abs(root.x) <= 1e6 && std::abs(root.y) <= 1e6 && std::abs(root.z) <= 1e6))
    throw ReadError(what + " moves the root beyond 1e6 m");
  clip.root_positions[k] = glm::vec3(root);
}

// The animation sampled over its span: the clip's locals and root positions, its last sample
// at the span's last key.
Clip SampleClip(const Source& s, const Span& span, const std::string& label,
                const std::string& what) {
  Clip clip;
  clip.name = label;
  clip.samples = span.intervals + 1;
  clip.rate = static_cast<float>(span.intervals / span.seconds);
  const std::size_t joints = s.rig.joints.size();
  clip.locals.resize(clip.samples * joints);
  clip.root_positions.resize(clip.samples);
  std::vector<gltf::Trs> rest_trs(s.m.nodes.size()), pose(s.m.nodes.size());
  for (const std::size_t n : s.posing.order) rest_trs[n] = gltf::NodeTrs(s.m.nodes[n]);
  std::vector<glm::dmat4> world(s.m.nodes.size());
  std::vector<glm::dquat> turn(joints);
  for (std::uint32_t k = 0; k < clip.samples; ++k) {
    const double time =
        k == span.intervals ? span.last : span.first + span.seconds * k / span.intervals;
    PoseNodes(s, rest_trs, time, pose, world);
    SampleJoints(s, world, k, what, "in " + what + " at " + std::to_string(time) + " s", turn,
                 clip);
  }
  return clip;
}

// The joints that move the feet and the pelvis: the joints of the rig's leg chains and every
// joint above them.
std::vector<char> FootJoints(const Rig& rig) {
  std::vector<char> moves_feet(rig.joints.size(), 0);
  for (const RigChain& chain : rig.chains) {
    if (chain.role != CROWDIK_ROLE_LEG) continue;
    for (std::uint32_t c = 0; c < chain.joint_count; ++c)
      for (std::uint32_t j = chain.joint[c]; !moves_feet[j]; j = rig.joints[j].parent) {
        moves_feet[j] = 1;
        if (j == 0) break;
      }
  }
  return moves_feet;
}

// Refuses a clip that does not loop where the feet depend on it: a joint that moves the feet or
// the pelvis (FootJoints) whose last rotation is more than kLoopDegrees from its first, or a
// root ending more than kLoopHeight higher or lower than it starts. Any other joint's miss is
// CloseLoop's to spread, whatever its size. Sets the clip's loop_gap_degrees and
// loop_gap_joint: the largest miss of any joint.
void CheckLoop(const Rig& rig, Clip& clip, const std::string& what) {
  const std::size_t joints = rig.joints.size(), m = clip.samples - 1;
  const std::vector<char> moves_feet = FootJoints(rig);
  for (std::size_t j = 0; j < joints; ++j) {
    const double degrees =
        Degrees(glm::dquat(clip.locals[m * joints + j]), glm::dquat(clip.locals[j]));
    if (moves_feet[j] && degrees > kLoopDegrees)
      throw ReadError(what + " does not loop: joint '" + rig.joint_names[j] + "' ends " +
                      std::to_string(degrees) +
                      " degrees from where it starts (at most 15 for a joint that moves a "
                      "foot or the pelvis)");
    if (degrees > clip.loop_gap_degrees) {
      clip.loop_gap_degrees = static_cast<float>(degrees);
      clip.loop_gap_joint = rig.joint_names[j];
    }
  }
  if (std::abs(clip.root_positions.back().y - clip.root_positions.front().y) > kLoopHeight)
    throw ReadError(what + " does not loop: its root ends " +
                    std::to_string(clip.root_positions.back().y - clip.root_positions.front().y) +
                    " m higher than it starts (at most 0.05 m either way)");
}

}  // namespace

Error LoadGltfClip(std::span<const std::uint8_t> file, const std::filesystem::path& base,
                   const Character& character, std::string_view animation_name, Clip& out) {
  return ReadBoundary("clip", [&]() -> Error {
    const Rig& rig = character.rig;
    if (Error error = ValidateRig(rig)) return {error.code, "rig: " + error.message};
    if (rig.joint_names.size() != rig.joints.size())
      return InvalidInput("rig: joint_names must name every joint");
    // A Draco-compressed mesh plays no part in a clip: its indices are dropped as for the
    // character (role_map_internal.h), so that tinygltf reads the rest.
    std::string storage;
    const tinygltf::Model m = gltf::ReadModel(gltf::WithoutDracoIndices(file, storage), base);
    std::string label;
    const tinygltf::Animation& animation = FindAnimation(m, animation_name, label);
    const std::string what = "clip '" + label + "'";
    Source s{m,
             rig,
             glm::dquat(character.to_crowdik),
             character.scale,
             JointNodes(m, rig, what),
             {},
             {},
             {},
             {}};
    const std::vector<glm::dmat4> rest = RestWorld(m, s.node[0], character.bind_pose, s.parent);
    s.rest_frame = RestFrames(character, s.node, rest, what);
    s.posing = PosingNodes(m.nodes.size(), s.node, s.parent);
    s.tracks = ReadTracks(m, animation, s.posing.posing, what);
    const Span span = SampleSpan(s.tracks, rig.joints.size(), s.posing.order.size(), what);
    Clip clip = SampleClip(s, span, label, what);
    CheckLoop(rig, clip, what);
    CloseLoop(rig.joints.size(), clip);
    if (Error error = FindPlants(rig, clip)) throw ReadError(std::move(error));
    out = std::move(clip);
    return {};
  });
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
