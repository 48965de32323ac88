// crowdik/humanoid.h: the humanoid model (crowdik::core): rigs and their loader, terrains, a
// frame's batch and its check, forward kinematics, and the session that carries a crowd's
// ground state from frame to frame. The solvers: crowdik/humanoid_solver.h (the CPU reference)
// and crowdik/vk.h (the kernel), both in the order of docs/ALGORITHM.md, "Humanoids".
#pragma once

#include <crowdik/chain.h>

#include <cstddef>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace crowdik {

// A rig as loaded from its JSON description (see rigs/humanoid.json), with the
// names kept for messages and tools, and its packed form for the solvers.
struct Rig {
  std::vector<std::string> joint_names;  // joint_names[i] names joints[i]
  std::vector<std::string> chain_names;
  std::vector<RigJoint> joints;  // parents before children, joint 0 the root
  std::vector<RigChain> chains;  // legs first, then the spine, then arms
  std::vector<JointLimit> limits;
  RigInfo info{};
  // Each joint's rest rotation in model space, for skeletons whose joints have frames of their
  // own (glTF, an engine's), one per joint; empty: every one the identity. The solvers never
  // read it: every rotation they take and return is relative to the rest pose (a local rotation
  // and a JointPose's rotation_ws turn the joint from its rest orientation; the joint's own frame
  // is rotation_ws * rest_rotations[j]), and offsets are in the parent's rest-aligned frame, so
  // a rig's rest rotations change no solved bit. WorldToLocal turns them into the joints' own
  // frames.
  std::vector<glm::quat> rest_rotations;

  // Index of the joint or chain with this name, or -1.
  int JointIndex(std::string_view name) const;
  int ChainIndex(std::string_view name) const;
};

// An upper bound on the loop trips one humanoid's solve makes in the kernel (all chains at
// their iteration caps). LoadRig and ValidateHumanoidBatch refuse a rig above
// CROWDIK_LOOP_TRIP_BUDGET (layout.h): llvmpipe would silently cut its loops short.
std::uint64_t HumanoidLoopTrips(const Rig& rig);
// No error when the rig's solve fits CROWDIK_LOOP_TRIP_BUDGET, else kInvalidInput naming the
// chains.
Error CheckLoopTrips(const Rig& rig);

// No error when every field of the rig is in range and consistent (counts, indices, parent
// paths, roles in solve order, limits, grounding settings, the loop budget), else kInvalidInput
// naming the field. A Rig's fields are public: ValidateHumanoidBatch, and so both solvers, check it
// on every call, so that an edited rig never reaches an index out of range.
Error ValidateRig(const Rig& rig);

// Parses and checks a rig description into `rig`. Returns kInvalidInput naming the bad key,
// joint or chain (cycle in parents, index or name out of range, chain not a parent path,
// zero-length bone where a direction is needed, ...), with `rig` left empty, when the rig is
// unusable.
Error LoadRig(std::string_view json, Rig& rig);

// The humanoid shipped with crowdik: 22 joints, legs, arms and spine (rigs/humanoid.json).
const Rig& DefaultHumanoidRig();

// The smallest cell a terrain may have, metres: below it the slopes between heights 2e6 m apart
// overflow float (and a denormal cell may be flushed to zero on a device).
inline constexpr float kMinTerrainCell = 1e-6f;

// A heightfield: heights[z * samples_x + x] at origin + (x * cell, 0, z * cell), plus origin.y.
struct Terrain {
  glm::vec3 origin_ws{0.0f};
  float cell = 0.05f;
  std::uint32_t samples_x = 2, samples_z = 2;
  std::vector<float> heights = std::vector<float>(4, 0.0f);

  // No error when usable, else kInvalidInput saying what is wrong (too few samples, size
  // mismatch, a cell not finite or below kMinTerrainCell, non-finite height, origin out of
  // range).
  Error Validate() const;
  // The grid as the solvers read it (the heights aside).
  TerrainGrid Grid() const { return {origin_ws, cell, samples_x, samples_z}; }
};

// The input of one frame: humanoids share one rig and one terrain. Per humanoid: its Humanoid,
// its local rotations (rig.joints.size() of them, relative to the rest pose), its chain targets
// (rig.chains.size()) and the ground state the previous frame returned.
struct HumanoidBatch {
  const Rig* rig = nullptr;
  const Terrain* terrain = nullptr;
  std::span<const Humanoid> humanoids;
  std::span<const glm::quat> locals;        // humanoids.size() * joints
  std::span<const HumanoidTarget> targets;  // humanoids.size() * chains
  std::span<const GroundState> states;      // humanoids.size()
};

// The output of one frame, in the caller's memory (HumanoidOutputs owns some to fit).
struct HumanoidOutput {
  std::span<JointPose> poses;             // humanoids.size() * joints, world space
  std::span<ChainStatus> chain_statuses;  // humanoids.size() * chains
  std::span<HumanoidStatus> statuses;     // humanoids.size()
};

// How many records each span of a HumanoidOutput holds for `humanoids` humanoids on `rig`.
struct HumanoidOutputCounts {
  std::size_t poses = 0;           // humanoids * rig.joints.size()
  std::size_t chain_statuses = 0;  // humanoids * rig.chains.size()
  std::size_t statuses = 0;        // humanoids
};
HumanoidOutputCounts HumanoidOutputSizes(const Rig& rig, std::size_t humanoids);

// A frame's output memory, owned: vectors of HumanoidOutputSizes(rig, humanoids) records, which
// Output() lends to a solver as a HumanoidOutput. Its spans stay valid until the next Resize.
struct HumanoidOutputs {
  HumanoidOutputs() = default;
  HumanoidOutputs(const Rig& rig, std::size_t humanoids) { Resize(rig, humanoids); }
  // Sizes the vectors for `humanoids` humanoids on `rig`; records kept keep their values.
  void Resize(const Rig& rig, std::size_t humanoids);
  HumanoidOutput Output() { return {poses, chain_statuses, statuses}; }

  std::vector<JointPose> poses;
  std::vector<ChainStatus> chain_statuses;
  std::vector<HumanoidStatus> statuses;
};

// Checks that the spans fit the rig and each other and that the terrain is valid. No error
// when usable, else kInvalidInput naming the first problem.
// `heights` kChecked: the terrain's heights are taken as checked (Terrain::Validate) and only
// its size and grid are checked, for a solver that checked them once when the terrain was set.
enum class TerrainHeights { kCheck, kChecked };
Error ValidateHumanoidBatch(const HumanoidBatch& batch, const HumanoidOutput& output,
                            TerrainHeights heights = TerrainHeights::kCheck);
// The same checks of the batch alone, for a solver that keeps the results in its own memory
// (vk::HumanoidRecords).
Error ValidateHumanoidInputs(const HumanoidBatch& batch,
                             TerrainHeights heights = TerrainHeights::kCheck);

// A frame's animated input, per humanoid as in HumanoidBatch; the ground states come from a
// HumanoidSession.
struct HumanoidFrame {
  std::span<const Humanoid> humanoids;
  std::span<const glm::quat> locals;        // humanoids.size() * joints
  std::span<const HumanoidTarget> targets;  // humanoids.size() * chains
};

// One crowd on one rig and one terrain, frame after frame: the ground state that a frame's
// solve returns (HumanoidStatus::state) is the next frame's input (HumanoidBatch::states). The
// session keeps it: each frame, Batch joins it to the animated input and Advance takes the
// solved frame's states; both solvers' session calls do the two around their solve. The states
// stay the caller's to read and to drive by hand: zero one (GroundState{}) for a humanoid that
// teleports, or set them all from a saved game. The rig and the terrain must outlive it.
class HumanoidSession {
 public:
  // Every humanoid starts from GroundState{}: no offsets yet, feet level.
  HumanoidSession(const Rig& rig, const Terrain& terrain, std::size_t humanoid_count);

  // The batch of the next frame: `frame` with the session's rig, terrain and ground states.
  HumanoidBatch Batch(const HumanoidFrame& frame) const;
  // Keeps the ground states of a solved frame for the next one. kInvalidInput, nothing kept,
  // when `statuses` does not hold one status per humanoid.
  Error Advance(std::span<const HumanoidStatus> statuses);

  std::span<GroundState> states() { return states_; }
  std::span<const GroundState> states() const { return states_; }
  const Rig& rig() const { return *rig_; }
  const Terrain& terrain() const { return *terrain_; }

 private:
  const Rig* rig_;
  const Terrain* terrain_;
  std::vector<GroundState> states_;
};

// The animated pose (docs/ALGORITHM.md, "AnimatedPose"): every joint's world position and
// rotation from the humanoid's root, its local rotations (used normalised) and the rig's offsets
// times h.scale, the pose both solvers start from, by the CPU reference's own forward
// kinematics. Meant for a rig ValidateRig accepts, with one entry per joint in `locals` and
// `pose`. Each call checks what it indexes by, in time linear in the joints (1 to
// CROWDIK_MAX_RIG_JOINTS joints, rig.info.joint_count their number, joint 0 the root and every
// other joint's parent before it, the spans' sizes); when that fails it reads nothing and sets
// every entry of `pose` to NaN, position and rotation: a void call's refusal, as a walker the
// animators cannot play gets a NaN root. ValidateRig says what is wrong.
void ForwardKinematics(const Rig& rig, const Humanoid& h, std::span<const glm::quat> locals,
                       std::span<JointPose> pose);

// The local transforms that pose `world` (one humanoid's poses, world space, as the solvers
// return them) by forward kinematics, in the joints' own frames: with q_j = rotation_ws of joint
// j times its rest rotation (Rig::rest_rotations, the identity when empty), for joint j with
// parent p, rotations[j] = conjugate(q_p) * q_j and translations[j] = conjugate(q_p) * (x_j -
// x_p), the offset from the parent in the parent's frame; for the root, q_root and its
// position. For engines and files that pose skeletons by local transforms (glTF, BVH). Rotations
// are renormalised; the world pose comes back within float rounding. Meant for a rig ValidateRig
// accepts, with one entry per joint in each span; checked as ForwardKinematics checks (and
// rest_rotations one per joint or none): when that fails it reads nothing and sets every entry
// of `rotations` and `translations` to NaN.
void WorldToLocal(const Rig& rig, std::span<const JointPose> world, std::span<glm::quat> rotations,
                  std::span<glm::vec3> translations);

// Bilinear height and the ground normal of the terrain at (x, z) (docs/ALGORITHM.md,
// "Terrain"), as grounding samples them. `outside` is set when (x, z) lies beyond the grid,
// where the edge is extended. Meant for a terrain Validate accepts; each call checks in
// constant time what it indexes by (at least 2 x 2 samples, samples_x * samples_z heights, a
// cell Validate accepts) and, when that fails or x or z is NaN, reads nothing and returns NaN
// (the height, every component of the normal) with `outside` set. Heights are not checked per
// call: one not finite makes the values around it so.
float TerrainHeight(const Terrain& terrain, float x, float z, bool& outside);
glm::vec3 TerrainNormal(const Terrain& terrain, float x, float z);

}  // namespace crowdik
