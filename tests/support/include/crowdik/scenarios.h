// crowdik/scenarios.h: seeded batches of chains for tests, benchmarks and the demo.
//
// The same description and seed give the same batch on every machine (the generator uses its
// own integer PRNG and no library distribution whose output may vary between implementations).
#pragma once

#include <crowdik/chain.h>

#include <cstdint>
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

}  // namespace crowdik
