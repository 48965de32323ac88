// crowdik/humanoid.h: rigs, terrains and the full-body humanoid solve of the CPU reference.
//
// A humanoid is solved per frame in the order of docs/ALGORITHM.md, "Humanoids": animated pose
// (forward kinematics), foot grounding on a heightfield, pelvis drop, legs, spine to the
// sub-base the arms pull, arms, each chain by the chain solver of crowdik/chain_solver.h. The
// kernel shaders/humanoid_solver.comp does the same, operation for operation.
#pragma once

#include <crowdik/chain_solver.h>

#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace crowdik {

// A rig as loaded from its JSON description (see cpu_reference/rigs/humanoid.json), with the
// names kept for messages and tools, and its packed form for the solvers.
struct Rig {
  std::vector<std::string> joint_names;  // joint_names[i] names joints[i]
  std::vector<std::string> chain_names;
  std::vector<RigJoint> joints;          // parents before children, joint 0 the root
  std::vector<RigChain> chains;          // legs first, then the spine, then arms
  std::vector<JointLimit> limits;
  RigInfo info{};                        // terrain fields are filled by Terrain::Apply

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

// A heightfield: heights[z * samples_x + x] at origin + (x * cell, 0, z * cell), plus origin.y.
struct Terrain {
  glm::vec3 origin_ws{0.0f};
  float cell = 0.05f;
  std::uint32_t samples_x = 2, samples_z = 2;
  std::vector<float> heights = std::vector<float>(4, 0.0f);

  // No error when usable, else kInvalidInput saying what is wrong (too few samples, size
  // mismatch, non-finite height, origin out of range).
  Error Validate() const;
  // Copies the grid description into the rig info the solvers read.
  void Apply(RigInfo& info) const;
};

// The input of one frame: humanoids share one rig and one terrain. Per humanoid: its Humanoid,
// its local rotations (rig.joints.size() of them, relative to the rest pose), its chain targets
// (rig.chains.size()) and the ground state the previous frame returned.
struct HumanoidBatch {
  const Rig* rig = nullptr;  // with terrain fields applied (Terrain::Apply)
  const Terrain* terrain = nullptr;
  std::span<const Humanoid> humanoids;
  std::span<const glm::quat> locals;            // humanoids.size() * joints
  std::span<const HumanoidTarget> targets;      // humanoids.size() * chains
  std::span<const GroundState> states;          // humanoids.size()
};

struct HumanoidOutput {
  std::span<JointPose> poses;              // humanoids.size() * joints, world space
  std::span<ChainStatus> chain_statuses;   // humanoids.size() * chains
  std::span<HumanoidStatus> statuses;      // humanoids.size()
};

// Checks that the spans fit the rig and each other and that the terrain is valid. No error
// when usable, else kInvalidInput naming the first problem.
// `heights` kChecked: the terrain's heights are taken as checked (Terrain::Validate) and only
// its size and grid are checked, for a solver that checked them once when the terrain was set.
enum class TerrainHeights { kCheck, kChecked };
Error ValidateHumanoidBatch(const HumanoidBatch& batch, const HumanoidOutput& output,
                            TerrainHeights heights = TerrainHeights::kCheck);

namespace cpu {

// Solves every humanoid of the batch on `thread_count` threads (0 = all). Returns
// ValidateHumanoidBatch's error, solving nothing, when the batch is malformed.
Error SolveHumanoids(const HumanoidBatch& batch, const HumanoidOutput& output,
                     unsigned thread_count = 1);

}  // namespace cpu

// The animated pose (docs/ALGORITHM.md, "AnimatedPose"): every joint's world position and
// rotation from the humanoid's root, its local rotations (used normalised) and the rig's offsets
// times h.scale, the pose both solvers start from, by the CPU reference's own forward
// kinematics. Requires a rig ValidateRig accepts; `locals` and `pose` hold one entry per joint.
void ForwardKinematics(const Rig& rig, const Humanoid& h, std::span<const glm::quat> locals,
                       std::span<JointPose> pose);

// Bilinear height and the ground normal of the terrain at (x, z) (docs/ALGORITHM.md,
// "Terrain"). `outside` is set when (x, z) lies beyond the grid, where the edge is extended.
float TerrainHeight(const RigInfo& info, std::span<const float> heights, float x, float z,
                    bool& outside);
glm::vec3 TerrainNormal(const RigInfo& info, std::span<const float> heights, float x, float z);

}  // namespace crowdik
