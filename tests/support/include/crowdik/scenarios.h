// crowdik/scenarios.h: seeded batches of chains for tests, benchmarks and the demo.
//
// The same description and seed give the same batch on every machine (the generator uses its
// own integer PRNG and no library distribution whose output may vary between implementations).
#pragma once

#include <crowdik/chain.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace crowdik {

// A batch that owns its storage.
struct ChainSet {
  std::vector<Chain> chains;
  std::vector<Joint> joints;
  std::vector<JointLimit> limits;

  ChainBatch Batch() const { return {chains, joints, limits}; }
  // Appends another set's chains, joints and limits after these, re-indexing them.
  void Append(const ChainSet& other);
};

struct RandomChainsDesc {
  std::uint32_t count = 1000;
  std::uint64_t seed = 1;
  std::uint32_t min_joints = 2;                   // >= 2
  std::uint32_t max_joints = CROWDIK_MAX_JOINTS;  // <= CROWDIK_MAX_JOINTS
  // Mix in effectors in the middle of the chain, poles, joint limits, orientation targets,
  // partial weights and unreachable targets (otherwise: tip effector, plain FABRIK, reachable
  // and unreachable targets only).
  bool features = true;
  // Mix in degenerate and invalid chains: zero-length bones, target at the root, target at
  // exactly full reach, target on the line of a straight chain, pole parallel to the chain,
  // NaN or Inf in an input, bad counts, bad limit indices.
  bool degenerate = true;
  // Wider than a rig ever is, to find what the suites above miss: bone lengths from 1e-3 to
  // 1e2 m mixed in one chain, roots up to 1e9 m from the origin, iteration caps up to
  // CROWDIK_MAX_ITERATIONS (some with tolerance 0, so that they run to the cap), zero-width and
  // tiny hinge ranges, rotations at the edge of the unit tolerance.
  bool wide = false;
};

// Builds `desc.count` chains with joint counts in [min_joints, max_joints], laid out one after
// the other in the joint array.
ChainSet RandomChains(const RandomChainsDesc& desc);

// `count` one-bone chains, plain FABRIK, each target 0 to 1 degree off straight behind its root
// (every tenth exactly behind): the bone turns by 179 to 180 degrees, where a swing's rotation
// is hardest to compute (docs/ALGORITHM.md, SwingBetween).
ChainSet HalfTurnChains(std::uint32_t count, std::uint64_t seed);

// `count` chains of 3 to 6 joints for the joint-limit property test: every joint before the
// effector, and the effector when a joint follows it (half the chains), has a hinge or a cone
// of any width down to zero (hinges up to a full turn and cones up to half a turn, a quarter of
// them 0, 1e-6, 1e-5, 1e-4 or 1e-3 rad wide) and a twist range (a quarter of zero width); the
// solve turns parent bones by up to and including half a turn (a quarter of the chains lie
// straight along a coordinate axis with the target straight behind the root: the stretch turns
// every bone by exactly half a turn; others have their target behind or anywhere in reach);
// random input and root parent rotations; orientation targets with random per-joint weights and
// poles on half of them; 1 to 16 iterations; IK weight 1.
ChainSet LimitedChains(std::uint32_t count, std::uint64_t seed);

// How far a solved batch's joints are past their limits, measured from its output poses and the
// limit records alone. Each limit is checked in its parent frame as docs/ALGORITHM.md defines it
// (ParentFrame, computed from the output positions with the solvers' own float operations, so
// that a parent turned by half a turn gets the very frame the solver used), the angles in
// double precision: a hinge's signed bend from its reference (either sign where the bend is
// within 1e-4 rad of none or of the hinge's axis, where the spec's sign is rounding's), a
// cone's angle from its axis, a twist's angle about the bone (ClampTwist's, where the swing is
// more than 4e-3 rad short of a half turn, allowed 4e-6 rad over `resolution` divided by the
// cosine of half the swing). Chains that are INVALID, or not moved (0
// iterations, target within reach), are skipped, and the IK weight must be 1.
struct LimitExcess {
  std::size_t hinges = 0, cones = 0, twists = 0;         // limits checked
  std::size_t unmoved_chains = 0, undefined_twists = 0;  // skipped
  double hinge = 0.0, cone = 0.0, twist = 0.0;           // largest excess over a limit, radians
  std::size_t over = 0;               // limits exceeded by more than `resolution`
  std::vector<std::string> examples;  // the first few of those
};
LimitExcess MeasureLimitExcess(const ChainSet& set, const std::vector<JointPose>& poses,
                               const std::vector<ChainStatus>& statuses, double resolution);

}  // namespace crowdik
