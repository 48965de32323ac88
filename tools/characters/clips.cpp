// The test characters' clips: a walk or a run of the one humanoid solved by the CPU reference
// on flat ground and written as a glTF animation in the file's joint frames (characters.h).
#include "characters.h"
#include "gait.h"

#include <crowdik/crowd.h>
#include <crowdik/humanoid_solver.h>

#include <cmath>
#include <stdexcept>

namespace characters {

namespace {

using crowdik::Humanoid;
using crowdik::HumanoidTarget;

constexpr float kDegree = static_cast<float>(kPi / 180.0);
constexpr glm::quat kNoTurn(1.0f, 0.0f, 0.0f, 0.0f);

// What a gait takes from the rig and its style: the speed and stride, the rest pose, and the
// hip's height over the ankle, at touch-down within 96.5 % of the leg while the foot is half a
// contact ahead of the hip.
struct GaitSetup {
  std::vector<glm::vec3> rest;
  float speed, stride, ankle_height, root_above_hip, hip_mean, bob, k;
};

template <class S>
GaitSetup Setup(const crowdik::Rig& rig) {
  GaitSetup g;
  const float leg = LegLength(rig);
  g.k = leg / 0.9f;
  g.speed = S::kSpeed * g.k, g.stride = g.speed * S::kCycle;
  g.rest = RestPositions(rig);
  g.ankle_height = -rig.chains[0].heel_ls.y;
  g.root_above_hip = -g.rest[rig.chains[0].joint[0]].y;
  const float ahead = 0.5f * g.speed * S::kCycle * S::kStance;
  const float reach = 0.965f * leg;
  g.bob = S::kBob * g.k;
  const float hip_touch = 0.985f * std::sqrt(reach * reach - ahead * ahead);
  g.hip_mean = hip_touch + g.bob * std::cos(2.0f * static_cast<float>(kPi) * S::kStance);
  return g;
}

// A leg at cycle fraction u: planted where the root is at mid-stance, then swung to the next
// plant a stride on; the thigh and shin turned toward the target, the foot kept level.
template <class S>
void PoseLeg(const GaitSetup& g, const crowdik::RigChain& chain, std::uint32_t c, float u,
             float hip, const glm::quat& pelvis, ClipInput& in) {
  const float side = g.rest[chain.joint[0]].x >= 0.0f ? 1.0f : -1.0f;  // left first
  const float offset = side > 0.0f ? 0.0f : 0.5f;
  const float phase = u + offset, cycle = std::floor(phase), f = phase - cycle;
  const float plant = g.stride * (cycle - offset + 0.5f * S::kStance);
  float z = plant, lift = 0.0f, knee = S::kKneeStance * kDegree;
  if (f >= S::kStance) {
    const float w = (f - S::kStance) / (1.0f - S::kStance);
    z = plant + g.stride * w * w * (3.0f - 2.0f * w);
    lift = S::kLift * g.k * std::sin(static_cast<float>(kPi) * w);
    knee = (S::kKneeStance + S::kKneeSwing * std::sin(static_cast<float>(kPi) * w)) * kDegree;
  }
  in.targets[c] = {glm::vec3(0.8f * g.rest[chain.joint[0]].x, g.ankle_height + lift, z), 1.0f,
                   kNoTurn, 0.0f};
  const float pitch = std::atan2(z - in.humanoid.root_position_ws.z, hip - lift);
  const glm::quat thigh = glm::angleAxis(-(pitch + 0.5f * knee), glm::vec3(1, 0, 0));
  const glm::quat shin = glm::angleAxis(knee, glm::vec3(1, 0, 0));
  in.locals[chain.joint[0]] = thigh;
  in.locals[chain.joint[1]] = shin;
  in.locals[chain.joint[chain.effector]] = glm::conjugate(pelvis * thigh * shin);
}

// An arm at cycle fraction u: down from the T-pose, swinging against the same-side leg
// (`sway`), the elbow bending more as it swings forward; the left one drifting by kArmDrift.
template <class S>
void PoseArm(const GaitSetup& g, const crowdik::RigChain& chain, float u, float sway,
             ClipInput& in) {
  const float side = g.rest[chain.joint[0]].x >= 0.0f ? 1.0f : -1.0f;
  const float forward = -side * S::kArmSwing * kDegree * sway;
  float upper = -forward;
  if constexpr (S::kArmDrift != 0.0f)
    if (side > 0.0f) upper -= S::kArmDrift * kDegree * u;
  in.locals[chain.joint[0]] = glm::angleAxis(upper, glm::vec3(1, 0, 0)) *
                              glm::angleAxis(-side * S::kArmDown * kDegree, glm::vec3(0, 0, 1));
  in.locals[chain.joint[1]] = glm::angleAxis(
      -side * (S::kElbow + S::kElbowSwing * forward / (S::kArmSwing * kDegree)) * kDegree,
      glm::vec3(0, 1, 0));
}

// The gait of style S: the root along +z at the style's speed, its height bobbing twice a
// cycle; the legs' targets solved, the arms and the spine standing as animated (their targets
// where the pose puts them, weight 0).
template <class S>
MakeInput MakeGait(const crowdik::Rig& rig, float& seconds) {
  const GaitSetup g = Setup<S>(rig);
  seconds = S::kCycle;
  return [&rig, g](float time, float dt, ClipInput& in) {
    const float two_pi = 2.0f * static_cast<float>(kPi);
    const float u = time / S::kCycle;
    in.locals.assign(rig.joints.size(), kNoTurn);
    in.targets.assign(rig.chains.size(), {});
    const float hip = g.hip_mean - g.bob * std::cos(2.0f * two_pi * (u - 0.5f * S::kStance));
    Humanoid& h = in.humanoid;
    h = Humanoid{};
    h.root_position_ws = glm::vec3(0.0f, g.ankle_height + hip + g.root_above_hip, g.speed * time);
    h.scale = 1.0f;
    h.root_rotation_ws = kNoTurn;
    h.ground_weight = 1.0f;
    h.dt = dt;
    const float sway = std::cos(two_pi * u);
    const glm::quat pelvis = glm::angleAxis(S::kLean * kDegree, glm::vec3(1, 0, 0)) *
                             glm::angleAxis(-S::kPelvisYaw * kDegree * sway, glm::vec3(0, 1, 0));
    in.locals[0] = pelvis;
    for (std::uint32_t c = 0; c < rig.chains.size(); ++c) {
      const crowdik::RigChain& chain = rig.chains[c];
      if (chain.role == CROWDIK_ROLE_LEG) PoseLeg<S>(g, chain, c, u, hip, pelvis, in);
      if (chain.role == CROWDIK_ROLE_ARM) PoseArm<S>(g, chain, u, sway, in);
    }
    std::vector<crowdik::JointPose> pose(rig.joints.size());
    crowdik::ForwardKinematics(rig, h, in.locals, pose);
    for (std::uint32_t c = 0; c < rig.chains.size(); ++c) {
      const crowdik::RigChain& chain = rig.chains[c];
      if (chain.role != CROWDIK_ROLE_LEG)
        in.targets[c] = {pose[chain.joint[chain.effector]].position_ws, 0.0f, kNoTurn, 0.0f};
    }
  };
}

// A clip's keys: times, per joint its rotations (x, y, z, w) and the root's translations.
struct Keys {
  std::vector<float> times;
  std::vector<std::vector<float>> rotations;
  std::vector<float> translations;
};

// The root's node's parent at rest: the root's translation and rotation are local to it.
struct RootParent {
  glm::dmat4 to_parent;
  glm::dquat rotation;  // its rotation, its even scale left out
};

RootParent RootParentOf(const File& file, const crowdik::Character& character) {
  const int root_parent = file.parent[static_cast<std::size_t>(character.nodes[0])];
  const glm::dmat4 parent_world =
      root_parent < 0 ? glm::dmat4(1.0) : file.world[static_cast<std::size_t>(root_parent)];
  const glm::dmat3 parent_turn(parent_world);  // its rotation times its even scale
  return {glm::inverse(parent_world),
          glm::normalize(glm::quat_cast(parent_turn / glm::length(parent_turn[0])))};
}

// Solves each frame and keeps its poses in the clip's frame, then in the file's.
Keys Solve(const File& file, const crowdik::Character& character, const std::string& name,
           const crowdik::Terrain& plane, const MakeInput& input, std::uint32_t frames,
           Travel travel) {
  const crowdik::Rig& rig = character.rig;
  const std::size_t joints = rig.joints.size();
  crowdik::HumanoidSession session(rig, plane, 1);
  Keys keys{std::vector<float>(frames), std::vector<std::vector<float>>(joints), {}};
  glm::vec3 origin(0.0f);
  glm::quat heading(1.0f, 0.0f, 0.0f, 0.0f);
  const glm::quat to_file = glm::conjugate(character.to_crowdik);
  const RootParent parent = RootParentOf(file, character);
  for (std::uint32_t f = 0; f < frames; ++f) {
    const float time = static_cast<float>(f) / kFps;
    ClipInput in;
    input(time, f == 0 ? 0.0f : 1.0f / kFps, in);
    std::vector<crowdik::JointPose> poses(joints);
    std::vector<crowdik::ChainStatus> chains(rig.chains.size());
    std::vector<crowdik::HumanoidStatus> status(1);
    const crowdik::HumanoidFrame frame{{&in.humanoid, 1}, in.locals, in.targets};
    if (crowdik::Error e = crowdik::cpu::SolveHumanoids(session, frame, {poses, chains, status}))
      throw std::runtime_error(e.message);
    if (status[0].flags != 0)
      throw std::runtime_error(name + " frame " + std::to_string(f) + " flagged " +
                               std::to_string(status[0].flags));
    if (f == 0) heading = glm::conjugate(in.humanoid.root_rotation_ws);
    if (f == 0 || travel == Travel::kInPlace)
      origin = glm::vec3(in.humanoid.root_position_ws.x, 0.0f, in.humanoid.root_position_ws.z);
    if (travel == Travel::kInPlace)  // the drift of an exported in-place clip: 1 mm a loop
      origin -=
          in.humanoid.root_rotation_ws *
          glm::vec3(0.0f, 0.0f, 0.001f * static_cast<float>(f) / static_cast<float>(frames - 1));
    for (crowdik::JointPose& p : poses) {
      p.position_ws = heading * (p.position_ws - origin);
      p.rotation_ws = heading * p.rotation_ws;
    }
    std::vector<glm::quat> local(joints);
    std::vector<glm::vec3> translation(joints);
    crowdik::WorldToLocal(rig, poses, local, translation);
    keys.times[f] = time;
    // The root: its frame and place in the file's world, relative to its node's parent.
    const glm::dquat root_frame = glm::dquat(to_file * local[0]);
    local[0] = glm::quat(glm::normalize(glm::conjugate(parent.rotation) * root_frame));
    const glm::dvec3 root =
        glm::dvec3(parent.to_parent * glm::dvec4(glm::dvec3(to_file * translation[0]), 1.0));
    for (int a = 0; a < 3; ++a) keys.translations.push_back(static_cast<float>(root[a]));
    for (std::size_t j = 0; j < joints; ++j)
      for (const float v : {local[j].x, local[j].y, local[j].z, local[j].w})
        keys.rotations[j].push_back(v);
  }
  return keys;
}

// The keys as the model's animation `name`: the root's translation, then a rotation per joint.
void WriteAnimation(tinygltf::Model& model, const crowdik::Character& character,
                    const std::string& name, const Keys& keys) {
  const std::size_t frames = keys.times.size();
  Writer w{std::move(model)};
  tinygltf::Animation animation;
  animation.name = name;
  const int time_accessor = w.Accessor(w.View(keys.times.data(), frames * sizeof(float), 0),
                                       TINYGLTF_COMPONENT_TYPE_FLOAT, frames, TINYGLTF_TYPE_SCALAR);
  w.model.accessors[static_cast<std::size_t>(time_accessor)].minValues = {keys.times.front()};
  w.model.accessors[static_cast<std::size_t>(time_accessor)].maxValues = {keys.times.back()};
  const auto channel = [&](int node, const char* path, const std::vector<float>& values, int type) {
    tinygltf::AnimationSampler sampler;
    sampler.input = time_accessor;
    sampler.interpolation = "LINEAR";
    sampler.output = w.Accessor(w.View(values.data(), values.size() * sizeof(float), 0),
                                TINYGLTF_COMPONENT_TYPE_FLOAT, frames, type);
    animation.samplers.push_back(sampler);
    tinygltf::AnimationChannel ch;
    ch.sampler = static_cast<int>(animation.samplers.size() - 1);
    ch.target_node = node;
    ch.target_path = path;
    animation.channels.push_back(ch);
  };
  channel(character.nodes[0], "translation", keys.translations, TINYGLTF_TYPE_VEC3);
  for (std::size_t j = 0; j < keys.rotations.size(); ++j)
    channel(character.nodes[j], "rotation", keys.rotations[j], TINYGLTF_TYPE_VEC4);
  w.model.animations.push_back(animation);
  model = std::move(w.model);
}

}  // namespace

float LegLength(const crowdik::Rig& rig) {
  const crowdik::RigChain& leg = rig.chains[0];
  float length = 0.0f;
  for (std::uint32_t k = 1; k <= leg.effector; ++k)
    length += glm::length(rig.joints[leg.joint[k]].offset_ls);
  return length;
}

std::vector<glm::vec3> RestPositions(const crowdik::Rig& rig) {
  std::vector<glm::vec3> rest(rig.joints.size(), glm::vec3(0.0f));
  for (std::size_t j = 1; j < rig.joints.size(); ++j)
    rest[j] = rest[rig.joints[j].parent] + rig.joints[j].offset_ls;
  return rest;
}

MakeInput Walk(const crowdik::Rig& rig, const crowdik::Terrain& plane, float& seconds) {
  const float k = LegLength(rig) / 0.9f;
  crowdik::Walker w;
  w.start_xz = glm::vec2(2.0f, 0.0f);
  w.speed = 1.1f * k;
  w.stride = w.speed * 1.25f;
  w.step_height = 0.12f * k;
  seconds = w.stride / w.speed;
  return [&rig, &plane, w](float time, float dt, ClipInput& in) {
    std::vector<Humanoid> h;
    crowdik::AnimateCrowd(rig, plane, {w}, time, dt, h, in.locals, in.targets);
    in.humanoid = h[0];
  };
}

float GaitSpeed(const crowdik::Rig& rig, Gait gait) {
  switch (gait) {
    case Gait::kRun:
      return Setup<RunStyle>(rig).speed;
    case Gait::kDriftingArmRun:
      return Setup<DriftingArmRunStyle>(rig).speed;
    case Gait::kWalk:
      break;
  }
  return Setup<WalkStyle>(rig).speed;
}

MakeInput GaitInput(const crowdik::Rig& rig, Gait gait, float& seconds) {
  switch (gait) {
    case Gait::kRun:
      return MakeGait<RunStyle>(rig, seconds);
    case Gait::kDriftingArmRun:
      return MakeGait<DriftingArmRunStyle>(rig, seconds);
    case Gait::kWalk:
      break;
  }
  return MakeGait<WalkStyle>(rig, seconds);
}

void AddClip(File& file, const crowdik::Character& character, const std::string& name,
             const crowdik::Terrain& plane, const MakeInput& input, float seconds, Travel travel) {
  const auto frames = static_cast<std::uint32_t>(std::lround(seconds * kFps)) + 1;
  const Keys keys = Solve(file, character, name, plane, input, frames, travel);
  WriteAnimation(file.model, character, name, keys);
}

}  // namespace characters
