// crowdik/chain.h: a batch of FABRIK chains as both solvers take it, its structural check
// and the joint-limit builders (the model: crowdik::core). The solvers: crowdik/chain_solver.h
// (the CPU reference) and crowdik/vk.h (the kernel).
//
// The caller owns all memory. A batch is a set of spans; the solvers allocate nothing for it.
#pragma once

#include <crowdik/error.h>
#include <crowdik/layout.h>

#include <span>

namespace crowdik {

// The input of one solve: chains, the joints they index, the limits the joints index.
struct ChainBatch {
  std::span<const Chain> chains;
  std::span<const Joint> joints;
  std::span<const JointLimit> limits;
};

// The output of one solve: one pose per joint of the batch, one status per chain.
// Joints that no chain references are left untouched.
struct ChainOutput {
  std::span<JointPose> poses;       // size == batch.joints.size()
  std::span<ChainStatus> statuses;  // size == batch.chains.size()
};

// Checks the batch's structure (not each chain's contents, which the solvers flag per chain):
// output spans sized to the batch, and each chain's joint range inside the joint array, in
// ascending order without overlap (so that chunks of chains map to contiguous joint ranges and
// no two chains write the same pose), and no limit that could never act: none on a joint after
// a chain's effector (carried rigidly with it) or on an effector that is its chain's last joint
// (no bone after it to bound). Returns no error when usable, else kInvalidInput with a sentence
// that names the first bad chain.
Error ValidateBatch(const ChainBatch& batch, const ChainOutput& output);

// Limit builders: angles in radians, axes unit vectors in the parent joint's local frame.
// Hinge: the bone's bend from `reference` (perpendicular to `axis`) stays within min_angle ..
// max_angle, positive toward the side that a turn about `axis` takes `reference` to; the plane
// of the bend is free (the parent may twist), so a pole decides it. Requires min <= max; a range
// of a full turn or more constrains nothing (no hinge is stored), one narrower than 1e-5 rad
// locks the joint at its middle (min == max: a locked joint).
JointLimit HingeLimit(glm::vec3 axis_ls, glm::vec3 reference_ls, float min_angle, float max_angle);
// Cone: the bone stays within half_angle (0..pi) of `axis`.
JointLimit ConeLimit(glm::vec3 axis_ls, float half_angle);
// Adds a twist range (-pi <= min <= 0 <= max <= pi) about the bone to any limit (or to none:
// pass JointLimit{}).
JointLimit TwistLimit(JointLimit limit, float min_angle, float max_angle);

}  // namespace crowdik
