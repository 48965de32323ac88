// The humanoid model's calls (crowdik/humanoid.h) besides the rig reader (rig.cpp) and the
// terrain (terrain.cpp): the output sizes, forward kinematics, the loop budget, the frame
// batch's check and the session.
#include <crowdik/humanoid.h>

#include "animated_pose.h"

#include <algorithm>
#include <cstdint>
#include <limits>
#include <string>

namespace crowdik {

using namespace detail;

HumanoidOutputCounts HumanoidOutputSizes(const Rig& rig, std::size_t humanoids) {
  return {humanoids * rig.joints.size(), humanoids * rig.chains.size(), humanoids};
}

void HumanoidOutputs::Resize(const Rig& rig, std::size_t humanoids) {
  const HumanoidOutputCounts counts = HumanoidOutputSizes(rig, humanoids);
  poses.resize(counts.poses);
  chain_statuses.resize(counts.chain_statuses);
  statuses.resize(counts.statuses);
}

namespace {

// What forward kinematics and WorldToLocal index by, checked in time linear in the joints and
// without allocating (ValidateRig checks far more and builds names): 1 to
// CROWDIK_MAX_RIG_JOINTS joints, rig.info.joint_count their number, joint 0 the root and every
// other joint's parent before it, one rest rotation per joint or none.
bool JointsWalkable(const Rig& rig) {
  const std::size_t joints = rig.joints.size();
  if (joints < 1 || joints > CROWDIK_MAX_RIG_JOINTS || rig.info.joint_count != joints ||
      !(rig.rest_rotations.empty() || rig.rest_rotations.size() == joints))
    return false;
  for (std::size_t j = 0; j < joints; ++j) {
    const std::uint32_t parent = rig.joints[j].parent;
    if ((j == 0) != (parent == CROWDIK_NO_PARENT) || (j > 0 && parent >= j)) return false;
  }
  return true;
}

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

}  // namespace

void ForwardKinematics(const Rig& rig, const Humanoid& h, std::span<const glm::quat> locals,
                       std::span<JointPose> pose) {
  if (!JointsWalkable(rig) || locals.size() != rig.joints.size() ||
      pose.size() != rig.joints.size()) {
    std::fill(pose.begin(), pose.end(),
              JointPose{glm::vec3(kNaN), glm::quat(kNaN, kNaN, kNaN, kNaN)});
    return;
  }
  Vec3 p[CROWDIK_MAX_RIG_JOINTS];
  Quat q[CROWDIK_MAX_RIG_JOINTS];
  AnimatedPose(rig, h, locals.data(), p, q);
  for (std::size_t j = 0; j < rig.joints.size(); ++j) pose[j] = {p[j], ToGlm(q[j])};
}

void WorldToLocal(const Rig& rig, std::span<const JointPose> world, std::span<glm::quat> rotations,
                  std::span<glm::vec3> translations) {
  if (!JointsWalkable(rig) || world.size() != rig.joints.size() ||
      rotations.size() != rig.joints.size() || translations.size() != rig.joints.size()) {
    std::fill(rotations.begin(), rotations.end(), glm::quat(kNaN, kNaN, kNaN, kNaN));
    std::fill(translations.begin(), translations.end(), glm::vec3(kNaN));
    return;
  }
  // The joint's own frame: its turn from rest times its rest rotation.
  const auto frame = [&](std::size_t j) {
    return rig.rest_rotations.empty() ? world[j].rotation_ws
                                      : world[j].rotation_ws * rig.rest_rotations[j];
  };
  for (std::size_t j = 0; j < rig.joints.size(); ++j) {
    const glm::vec3 position = world[j].position_ws;
    const std::uint32_t parent = rig.joints[j].parent;
    if (parent == CROWDIK_NO_PARENT) {
      rotations[j] = glm::normalize(frame(j));
      translations[j] = position;
      continue;
    }
    const glm::quat to_parent = glm::conjugate(frame(parent));
    rotations[j] = glm::normalize(to_parent * frame(j));
    translations[j] = to_parent * (position - world[parent].position_ws);
  }
}

// The humanoid kernel's loops per invocation: ValidateHumanoid, AnimatedPose, DropPelvis, both
// CarryUnsolved and the stores run over the joints (at most 6 loops), GroundFeet, ClampStep,
// SoftenReach and the checks over the legs, SoftenReach over the leg bones, PullSubBase over the
// chains and the arm bones; each chain copies its joints in
// and out and runs the chain solver: Validate, Setup, Rotations, CarryTail and BlendWithInput
// over its joints (at most 10 loops) and, per iteration, AlignToPole, BackwardReach and
// ForwardReach over the bones up to the effector and the iteration loop itself: 3 * effector + 4
// trips. Each loop is counted once more for its entry.
std::uint64_t HumanoidLoopTrips(const Rig& rig) {
  const std::uint64_t joints = rig.joints.size(), chains = rig.chains.size();
  std::uint64_t trips =
      6 * (joints + 1) + 5 * (CROWDIK_MAX_LEGS + 1) + chains * (CROWDIK_MAX_RIG_CHAIN_JOINTS + 2);
  for (const RigChain& c : rig.chains)
    trips += 12 * (std::uint64_t{c.joint_count} + 1) +
             std::uint64_t{c.max_iterations} * (3 * std::uint64_t{c.effector} + 4) +
             (c.role == CROWDIK_ROLE_LEG ? std::uint64_t{c.effector} + 1 : 0);
  return trips;
}

Error CheckLoopTrips(const Rig& rig) {
  const std::uint64_t trips = HumanoidLoopTrips(rig);
  if (trips <= CROWDIK_LOOP_TRIP_BUDGET) return {};
  std::string chains;
  for (std::size_t c = 0; c < rig.chains.size(); ++c)
    chains += (c == 0 ? "" : ", ") +
              (c < rig.chain_names.size() ? "'" + rig.chain_names[c] + "'"
                                          : "chain " + std::to_string(c)) +
              " " + std::to_string(rig.chains[c].max_iterations) + " x effector " +
              std::to_string(rig.chains[c].effector);
  return InvalidInput(
      "the rig's chains iterate too long for one kernel dispatch: up to " + std::to_string(trips) +
      " loop trips per humanoid, more than " + std::to_string(CROWDIK_LOOP_TRIP_BUDGET) +
      " (CROWDIK_LOOP_TRIP_BUDGET; about iterations x (3 x effector + 4) per chain); lower the "
      "iterations of " +
      chains);
}

namespace {

// ValidateHumanoidBatch's sentence, empty when the batch is usable; no output: its inputs alone.
std::string HumanoidBatchProblem(const HumanoidBatch& batch, const HumanoidOutput* output,
                                 TerrainHeights heights) {
  if (batch.rig == nullptr || batch.terrain == nullptr)
    return "the batch needs a rig and a terrain";
  if (Error error = ValidateRig(*batch.rig)) return "rig: " + error.message;
  if (heights == TerrainHeights::kCheck) {
    if (Error error = batch.terrain->Validate()) return error.message;
  } else if (batch.terrain->heights.size() !=
             std::size_t{batch.terrain->samples_x} * batch.terrain->samples_z) {
    return "terrain heights has " + std::to_string(batch.terrain->heights.size()) +
           " values, samples_x * samples_z is " +
           std::to_string(std::size_t{batch.terrain->samples_x} * batch.terrain->samples_z);
  }
  const std::size_t n = batch.humanoids.size();
  const std::size_t joints = batch.rig->joints.size(), chains = batch.rig->chains.size();
  auto sized = [](std::size_t got, std::size_t want, const char* what) {
    return got == want ? std::string()
                       : std::string(what) + " has " + std::to_string(got) + " entries, " +
                             std::to_string(want) + " expected";
  };
  for (const std::string& e : {sized(batch.locals.size(), n * joints, "locals"),
                               sized(batch.targets.size(), n * chains, "targets"),
                               sized(batch.states.size(), n, "states")})
    if (!e.empty()) return e;
  if (output == nullptr) return {};
  for (const std::string& e :
       {sized(output->poses.size(), n * joints, "output.poses"),
        sized(output->chain_statuses.size(), n * chains, "output.chain_statuses"),
        sized(output->statuses.size(), n, "output.statuses")})
    if (!e.empty()) return e;
  return {};
}

}  // namespace

Error ValidateHumanoidBatch(const HumanoidBatch& batch, const HumanoidOutput& output,
                            TerrainHeights heights) {
  return InvalidInput(HumanoidBatchProblem(batch, &output, heights));
}

Error ValidateHumanoidInputs(const HumanoidBatch& batch, TerrainHeights heights) {
  return InvalidInput(HumanoidBatchProblem(batch, nullptr, heights));
}

HumanoidSession::HumanoidSession(const Rig& rig, const Terrain& terrain, std::size_t humanoid_count)
    : rig_(&rig), terrain_(&terrain), states_(humanoid_count) {}

HumanoidBatch HumanoidSession::Batch(const HumanoidFrame& frame) const {
  return {rig_, terrain_, frame.humanoids, frame.locals, frame.targets, states_};
}

Error HumanoidSession::Advance(std::span<const HumanoidStatus> statuses) {
  if (statuses.size() != states_.size())
    return InvalidInput("the session has " + std::to_string(states_.size()) +
                        " humanoids, the solved frame " + std::to_string(statuses.size()) +
                        " statuses");
  for (std::size_t i = 0; i < statuses.size(); ++i) states_[i] = statuses[i].state;
  return {};
}

}  // namespace crowdik
