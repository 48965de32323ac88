// crowdik/layout.h: the data layout shared by the CPU reference, the host and the GLSL kernel.
//
// This one file is compiled as C++ (by the libraries) and as GLSL (by glslang, through
// `#include`). Every struct is made of 4-byte scalars only: a vec3 is `float[3]` in GLSL and
// `glm::vec3` in C++, a quaternion is `float[4]` (x, y, z, w) in GLSL and `glm::quat` in C++.
// Under std430 an array of floats has a stride of 4 and a struct of scalars an alignment of 4,
// so the C++ and GLSL layouts agree with no padding rule to remember; the C++ side checks it
// with static_asserts below.
//
// Quaternion order: stored x, y, z, w (the GLSL float[4], glTF's order), but a glm::quat is
// constructed w first, glm::quat(w, x, y, z). A literal written in storage order,
// glm::quat{0, 0, 0, 1}, is w = 0, z = 1: a half turn about z, not the identity, and no
// validation can refuse it (it is a unit quaternion). Write quaternions in storage order with
// crowdik::QuatXYZW(x, y, z, w), and the identity as crowdik::kQuatIdentity; their order is
// checked at compile time below.
//
// Layout choice: array of structs, one array per kind of record (chains, joints, limits, poses,
// statuses). Chains have different joint counts, so a per-joint structure of arrays would need
// a stride per chain, and each invocation reads its own chain's records contiguously, whole.
#ifndef CROWDIK_LAYOUT_H
#define CROWDIK_LAYOUT_H

#ifdef __cplusplus
#include <cstddef>
#include <cstdint>
#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>
#define CROWDIK_VEC3(name) glm::vec3 name
#define CROWDIK_QUAT(name) glm::quat name
#define CROWDIK_UINT std::uint32_t
// A field's default in C++ (a job struct made with {} works as documented); GLSL has none.
#define CROWDIK_DEFAULT(value) = value
namespace crowdik {
// A quaternion from its components in storage order (x, y, z, w), whatever order glm's
// constructor takes them in.
constexpr glm::quat QuatXYZW(float x, float y, float z, float w) { return glm::quat(w, x, y, z); }
// The unit rotation: QuatXYZW(0, 0, 0, 1).
inline constexpr glm::quat kQuatIdentity = QuatXYZW(0.0f, 0.0f, 0.0f, 1.0f);
#define CROWDIK_UNIT_QUAT ::crowdik::kQuatIdentity
#else
#define CROWDIK_VEC3(name) float name[3]
#define CROWDIK_QUAT(name) float name[4]
#define CROWDIK_UINT uint
#define CROWDIK_DEFAULT(value)
#endif

// Longest chain both solvers accept (joints, root and tail included).
#define CROWDIK_MAX_JOINTS 64
// Longest chain shape the chain kernel's shaped variant is built for (ChainSolverDesc::shapes):
// its loops are unrolled, so a longer shape would cost more to compile than it saves.
#define CROWDIK_MAX_SHAPE_JOINTS 16
// The shaped chain kernel's output for one chain of `joints` joints, in the device's buffer (not
// an API type): its JointPoses (7 words each) and its ChainStatus (3 words), word after word,
// padded to a multiple of 8 words so that the kernel stores it 8 words at a time
// (shaders/chain_solver.comp, Records). The host copies the two parts out.
#define CROWDIK_CHAIN_RECORD_WORDS(joints) ((7u * (joints) + 3u + 7u) / 8u * 8u)
// Largest iteration cap accepted in Chain::max_iterations.
#define CROWDIK_MAX_ITERATIONS 1024
// llvmpipe (Mesa's gallivm) ends every loop of a SIMD group of 8 invocations, silently, once
// the group has run 65,535 loop trips in one dispatch (LP_MAX_TGSI_LOOP_ITERATIONS: one counter
// for all the loops of a shader, not reset between them). Each kernel keeps a dispatch's trips
// below this budget by construction: the chain kernel splits long solves over several
// dispatches, and rigs whose humanoid solve could exceed it are refused (HumanoidLoopTrips).
#define CROWDIK_LOOP_TRIP_BUDGET 49152u
// The kernels read their inputs through uniform texel buffers too: storage buffer binding b is
// also bound, as a texel buffer of 4-word texels, at CROWDIK_TEXEL_BINDING + b.
#define CROWDIK_TEXEL_BINDING 16
// Joint::limit value for "this joint has no limit".
#define CROWDIK_NO_LIMIT 0xFFFFFFFFu

// JointLimit::type bits. HINGE and CONE exclude each other; TWIST combines with either.
#define CROWDIK_LIMIT_HINGE 1u
#define CROWDIK_LIMIT_CONE 2u
#define CROWDIK_LIMIT_TWIST 4u

// ChainStatus::flags bits.
#define CROWDIK_STATUS_REACHED 1u  // final distance to target <= tolerance
#define CROWDIK_STATUS_UNREACHABLE \
  2u                               // not REACHED, and the target lies outside the shell the
                                   // effector can reach: farther from the root than the
                                   // chain's reach (stretched toward it) or nearer than its
                                   // longest bone less the others
#define CROWDIK_STATUS_LIMITED 4u  // a joint limit clamped a bone in the final pass
#define CROWDIK_STATUS_INVALID 8u  // input rejected: output is the input pose, untouched
// Kernel-internal, never in a returned status: the chain's solve goes on in the next dispatch.
#define CROWDIK_STATUS_IN_PROGRESS 0x80000000u

// One chain to solve. Its joints are joints[joint_offset .. joint_offset + joint_count), root
// first. All positions and directions in world space (_ws), metres by convention. In C++ a
// default Chain is valid: two joints from joint 0, the tip as effector, 16 iterations to a
// 0.1 mm tolerance, unit rotations, no orientation target or pole, full IK weight.
struct Chain {
  CROWDIK_UINT joint_offset CROWDIK_DEFAULT(0u);  // first joint in the batch's joint array
  CROWDIK_UINT joint_count CROWDIK_DEFAULT(2u);   // 2 .. CROWDIK_MAX_JOINTS (more: refused)
  // 1 .. joint_count-1; joints past it move rigidly with it
  CROWDIK_UINT effector CROWDIK_DEFAULT(1u);
  // FABRIK iteration cap, 0 .. CROWDIK_MAX_ITERATIONS
  CROWDIK_UINT max_iterations CROWDIK_DEFAULT(16u);
  CROWDIK_VEC3(target_position_ws) CROWDIK_DEFAULT(glm::vec3(0.0f));
  float tolerance CROWDIK_DEFAULT(1e-4f);  // distance to target that counts as reached, >= 0
  // effector orientation target, unit
  CROWDIK_QUAT(target_rotation_ws) CROWDIK_DEFAULT(CROWDIK_UNIT_QUAT);
  float orientation_weight CROWDIK_DEFAULT(0.0f);  // 0..1, scales every joint's orientation_weight
  // chain direction: the side the chain bends toward
  CROWDIK_VEC3(pole_direction_ws) CROWDIK_DEFAULT(glm::vec3(0.0f));
  float pole_weight CROWDIK_DEFAULT(0.0f);  // 0..1; 0 = no pole
  // frame of the root joint's limit, unit
  CROWDIK_QUAT(root_parent_rotation_ws) CROWDIK_DEFAULT(CROWDIK_UNIT_QUAT);
  float ik_weight CROWDIK_DEFAULT(1.0f);  // 0..1: 0 = input pose, 1 = solved pose
};

// One joint of a chain: its input (animated) pose and its solver settings. In C++ a default
// Joint is a joint at the origin with the unit rotation, no orientation pull and no limit: set
// its position (and its rotation, where the input pose has one) and it is valid.
struct Joint {
  CROWDIK_VEC3(position_ws) CROWDIK_DEFAULT(glm::vec3(0.0f));
  CROWDIK_QUAT(rotation_ws) CROWDIK_DEFAULT(CROWDIK_UNIT_QUAT);  // unit
  // 0..1: "degree of dependency" on the orientation target; the pull is this times
  // Chain::orientation_weight. 0: the joint ignores the target (with Chain's default of 0, no
  // orientation target either way); 1 on the effector gives it the target orientation.
  float orientation_weight CROWDIK_DEFAULT(0.0f);
  // index into the batch's limit array, or CROWDIK_NO_LIMIT
  CROWDIK_UINT limit CROWDIK_DEFAULT(CROWDIK_NO_LIMIT);
};

// A joint limit, in the frame of the joint's parent (see docs/ALGORITHM.md, "Joint limits").
// Angles are stored as cosine/sine pairs so that no solver evaluates a trigonometric function:
// build limits with crowdik::HingeLimit / ConeLimit / TwistLimit (crowdik/chain.h). In C++ a
// default JointLimit limits nothing (type 0) and is valid; its axes are +z (axis_ls) and +x
// (reference_ls), a right-handed pair with positive hinge angles toward +y, and its angles are
// all 0 (cosine 1, sine 0), so that a type bit set without its angles locks that freedom.
struct JointLimit {
  CROWDIK_UINT type CROWDIK_DEFAULT(0u);  // CROWDIK_LIMIT_* bits; 0: no limit
  // hinge axis or cone axis, unit, parent-local
  CROWDIK_VEC3(axis_ls) CROWDIK_DEFAULT(glm::vec3(0.0f, 0.0f, 1.0f));
  // hinge angle 0 direction, unit, perpendicular to axis_ls
  CROWDIK_VEC3(reference_ls) CROWDIK_DEFAULT(glm::vec3(1.0f, 0.0f, 0.0f));
  // hinge range: counter-clockwise about axis_ls from the min angle to the max angle
  float hinge_min_cos CROWDIK_DEFAULT(1.0f), hinge_min_sin CROWDIK_DEFAULT(0.0f);
  float hinge_max_cos CROWDIK_DEFAULT(1.0f), hinge_max_sin CROWDIK_DEFAULT(0.0f);
  float cone_cos CROWDIK_DEFAULT(1.0f), cone_sin CROWDIK_DEFAULT(0.0f);  // cone half-angle
  // twist range, half angles, in [-pi/2, pi/2]
  float twist_min_half_cos CROWDIK_DEFAULT(1.0f), twist_min_half_sin CROWDIK_DEFAULT(0.0f);
  float twist_max_half_cos CROWDIK_DEFAULT(1.0f), twist_max_half_sin CROWDIK_DEFAULT(0.0f);
};

// Solver output for one joint.
struct JointPose {
  CROWDIK_VEC3(position_ws);
  CROWDIK_QUAT(rotation_ws);
};

// Solver output for one chain.
struct ChainStatus {
  CROWDIK_UINT iterations;  // FABRIK iterations run (0 when unreachable or invalid)
  CROWDIK_UINT flags;       // CROWDIK_STATUS_* bits
  float distance;           // effector to target after the solve, before the IK weight blend
};

// ---- Humanoids (docs/ALGORITHM.md, "Humanoids") ----

#define CROWDIK_MAX_RIG_JOINTS 64
#define CROWDIK_MAX_RIG_CHAINS 8
#define CROWDIK_MAX_RIG_CHAIN_JOINTS 16
#define CROWDIK_MAX_LEGS 4
#define CROWDIK_MAX_RIG_LIMITS 64  // JointLimit records of one rig
#define CROWDIK_NO_PARENT 0xFFFFFFFFu
#define CROWDIK_NO_CHAIN 0xFFFFFFFFu

// RigChain::role: the order of the full-body solve (legs, then spine, then arms).
#define CROWDIK_ROLE_LEG 0u    // grounded: its effector is the ankle, its target from the walk
#define CROWDIK_ROLE_SPINE 1u  // from the pelvis to the sub-base (chest), which the arms pull
#define CROWDIK_ROLE_ARM 2u    // rooted below the sub-base, toward the humanoid's hand target

// HumanoidStatus::flags bits.
#define CROWDIK_HUMANOID_INVALID 1u      // input rejected: poses zeroed, chains flagged INVALID
#define CROWDIK_HUMANOID_OFF_TERRAIN 2u  // a foot sampled outside the heightfield (edge height)
#define CROWDIK_HUMANOID_STEP_TOO_HIGH \
  4u  // a foot held max_step above the dropped pelvis, below its ground
#define CROWDIK_HUMANOID_FOOT_OFF_GROUND \
  8u  // a foot held off its ground by a speed limit (a
      // planted one either way, a lifted one below it):
      // the ground under it jumped or turned; or a
      // planted sole the solve left more than 1 mm (at
      // scale 1) off its ground
#define CROWDIK_HUMANOID_FOOT_UNREACHED \
  16u  // a foot missed its grounded target: beyond
       // soft_reach of its leg (pulled in, SoftenReach),
       // or its leg's solve ended short (not REACHED)

// A joint of the rig. Rest rotations are the identity: a local rotation is the rotation from
// the parent's frame, and the rest offset is in the parent's frame (model space at rest).
struct RigJoint {
  CROWDIK_UINT parent;  // index of an earlier joint, or CROWDIK_NO_PARENT for the root (joint 0)
  CROWDIK_VEC3(offset_ls);  // from the parent at rest, metres at scale 1 (root: unused)
  CROWDIK_UINT chain;       // the chain it belongs to, or CROWDIK_NO_CHAIN
};

// A chain of the rig: rig joint indices root to tip, each with its limit (index into the rig's
// limit array or CROWDIK_NO_LIMIT).
struct RigChain {
  CROWDIK_UINT role;         // CROWDIK_ROLE_*
  CROWDIK_UINT joint_count;  // 2 .. CROWDIK_MAX_RIG_CHAIN_JOINTS
  CROWDIK_UINT effector;     // index in this chain
  CROWDIK_UINT max_iterations;
  float tolerance;  // metres at scale 1
  float weight;     // arms: how hard the chain pulls the sub-base, 0..
  float pole_weight;
  CROWDIK_VEC3(pole_ms);  // chain direction in model space (knees forward, elbows back)
  CROWDIK_VEC3(heel_ls);  // legs: sole points relative to the ankle, in the ankle's frame,
  CROWDIK_VEC3(toe_ls);   //   metres at scale 1
  CROWDIK_UINT joint[CROWDIK_MAX_RIG_CHAIN_JOINTS];
  CROWDIK_UINT limit[CROWDIK_MAX_RIG_CHAIN_JOINTS];
};

// The rig as a whole and the grounding settings.
struct RigInfo {
  CROWDIK_UINT joint_count;
  CROWDIK_UINT chain_count;
  CROWDIK_UINT sub_base;  // the joint the spine chain ends at and the arms hang from
  CROWDIK_UINT leg_count;
  float max_ankle_cos, max_ankle_sin;  // the foot tilts toward the ground normal up to this
  float max_step;                      // metres at scale 1: a foot rises at most this much above
                                       // the dropped pelvis's floor (ClampStep)
  float max_pelvis_drop;               // metres at scale 1
  float max_offset_speed;              // m/s at scale 1: how fast lifted feet and the pelvis move
  float tilt_fade_height;              // metres at scale 1, > 0: a lifted foot tilts to the ground
                                       // less the higher it is, and not at all from this lift on
  float max_tilt_speed;  // per second, > 0: how fast a sole's tilt (the x and z of its
                         // ground normal) changes (LimitTilt)
  float soft_reach;      // 0..1, of a leg's reach: beyond it a foot target is pulled in
                         // smoothly (SoftenReach); 1: never
};

// The terrain's grid as the humanoid solvers read it (Terrain::Grid; the heights in a buffer).
struct TerrainGrid {
  CROWDIK_VEC3(origin_ws);  // world position of height sample (0, 0); its y is added
  float cell;               // metres between samples, in x and in z
  CROWDIK_UINT samples_x;   // >= 2; heights[z * samples_x + x]
  CROWDIK_UINT samples_z;   // >= 2
};

// One humanoid's input for one frame (besides its local rotations and chain targets).
struct Humanoid {
  CROWDIK_VEC3(root_position_ws);   // the root joint's world position, animated
  float scale;                      // rig scale, > 0
  CROWDIK_QUAT(root_rotation_ws);   // the root's parent frame: heading (the root's local rotation
                                    // comes on top of it)
  float floor_y[CROWDIK_MAX_LEGS];  // per leg: the height of the floor the animation has under
                                    // that foot (a walk made on flat ground: the same for all)
  float ground_weight;              // 0..1: how much of the lower foot's deficit the pelvis drops
  float dt;                         // seconds since the previous frame; 0: no offset speed limit
};

// One chain target of one humanoid (legs: where the animation puts the ankle on its floor).
struct HumanoidTarget {
  CROWDIK_VEC3(position_ws);
  float weight;               // the chain's IK weight (legs: 1 for grounding)
  CROWDIK_QUAT(rotation_ws);  // effector orientation target (arms; legs use the ground's)
  float rotation_weight;
};

// What grounding carries from one frame to the next, per humanoid (output of a frame, input of
// the next): the offsets applied, so that their speed can be limited.
struct GroundState {
  float pelvis_offset;
  float foot_offset[CROWDIK_MAX_LEGS];
  float foot_tilt_x[CROWDIK_MAX_LEGS];  // per foot, the ground normal its sole took: its x and
  float foot_tilt_z[CROWDIK_MAX_LEGS];  // z (0, 0: level), x^2 + z^2 <= 1
};

struct HumanoidStatus {
  CROWDIK_UINT flags;  // CROWDIK_HUMANOID_*
  GroundState state;   // feed to the next frame
};

// The humanoid kernel's output for one humanoid, in the device's buffer (not an API type): its
// JointPoses (7 words each), ChainStatuses (3 words each) and HumanoidStatus (14 words), word
// after word, padded to a multiple of 8 words so that the kernel stores it 8 words at a time
// (shaders/humanoid_solver.comp, Records). The host copies the three parts out.
#define CROWDIK_HUMANOID_RECORD_WORDS(joints, chains) \
  ((7u * (joints) + 3u * (chains) + 14u + 7u) / 8u * 8u)
// Beside the records, the kernel writes each humanoid's FABRIK iterations per chain, one byte
// each (at most 255; chain c in byte c % 4 of word c / 4), in a small buffer of its own: the
// host orders the next frame by them (vk::HumanoidSolver) and reads them there, 8 bytes a
// humanoid, rather than out of every 768-byte record.
#define CROWDIK_HUMANOID_COST_WORDS 2u

// ---- The humanoid kernel's specialisation constants ----
// shaders/humanoid_solver.comp is specialised for one rig: every 32-bit word of the rig is a
// specialisation constant (declared by shaders/CMakeLists.txt from the ids below), so that the
// driver sees the rig's counts, topology and numbers as constants, unrolls every loop over
// joints and chains and keeps the per-joint arrays in registers (docs/ALGORITHM.md, "Kernels").
// Word k of a record array has id BASE + k: RigInfo whole, then CROWDIK_MAX_RIG_JOINTS RigJoint,
// CROWDIK_MAX_RIG_CHAINS RigChain and CROWDIK_MAX_RIG_LIMITS JointLimit records (those past the
// rig's counts zero). Id 0 is the workgroup size; glslang takes ids up to 2046.
// Id 1 is CROWDIK_SPEC_ARM_IK: 1 for the pipeline that solves arm chains, 0 for the one that
// serves humanoids whose arm targets all have IK weight 0 (none above 0), which their arms'
// solve would leave as they are: the arms' FABRIK is compiled out (HumanoidSolver).
#define CROWDIK_SPEC_ARM_IK 1
// Id 2 is the rig's limit count (Rig::limits): the kernel builds only the rig's own records.
#define CROWDIK_SPEC_RIG_LIMIT_COUNT 2
#define CROWDIK_SPEC_RIG_INFO 16
#define CROWDIK_SPEC_RIG_INFO_WORDS 12
#define CROWDIK_SPEC_RIG_JOINTS 64
#define CROWDIK_SPEC_RIG_JOINTS_WORDS 320
#define CROWDIK_SPEC_RIG_CHAINS 384
#define CROWDIK_SPEC_RIG_CHAINS_WORDS 384
#define CROWDIK_SPEC_RIG_LIMITS 768
#define CROWDIK_SPEC_RIG_LIMITS_WORDS 1088

#ifdef __cplusplus
static_assert(sizeof(RigJoint) == 20);
static_assert(sizeof(RigChain) == 192);
static_assert(sizeof(RigInfo) == 48);
static_assert(sizeof(TerrainGrid) == 24);
static_assert(sizeof(Humanoid) == 56);
static_assert(sizeof(HumanoidTarget) == 36);
static_assert(sizeof(GroundState) == 52);
static_assert(sizeof(HumanoidStatus) == 56);
static_assert(sizeof(glm::vec3) == 12 && alignof(glm::vec3) == 4);
static_assert(sizeof(glm::quat) == 16 && alignof(glm::quat) == 4);
static_assert(offsetof(glm::quat, x) == 0 && offsetof(glm::quat, w) == 12, "quat must be xyzw");
static_assert(QuatXYZW(1.0f, 2.0f, 3.0f, 4.0f).x == 1.0f &&
                  QuatXYZW(1.0f, 2.0f, 3.0f, 4.0f).w == 4.0f,
              "QuatXYZW must take storage order");
static_assert(kQuatIdentity.w == 1.0f && kQuatIdentity.x == 0.0f && kQuatIdentity.z == 0.0f);
static_assert(sizeof(Chain) == 88 && offsetof(Chain, target_position_ws) == 16 &&
              offsetof(Chain, root_parent_rotation_ws) == 68);
static_assert(sizeof(Joint) == 36 && offsetof(Joint, limit) == 32);
static_assert(sizeof(JointLimit) == 68 && offsetof(JointLimit, hinge_min_cos) == 28);
static_assert(sizeof(JointPose) == 28);
static_assert(sizeof(ChainStatus) == 12);
static_assert(CROWDIK_SPEC_RIG_INFO_WORDS * 4 == sizeof(RigInfo));
static_assert(CROWDIK_SPEC_RIG_JOINTS_WORDS * 4 == CROWDIK_MAX_RIG_JOINTS * sizeof(RigJoint));
static_assert(CROWDIK_SPEC_RIG_CHAINS_WORDS * 4 == CROWDIK_MAX_RIG_CHAINS * sizeof(RigChain));
static_assert(CROWDIK_SPEC_RIG_LIMITS_WORDS * 4 == CROWDIK_MAX_RIG_LIMITS * sizeof(JointLimit));
static_assert(CROWDIK_SPEC_RIG_INFO + CROWDIK_SPEC_RIG_INFO_WORDS <= CROWDIK_SPEC_RIG_JOINTS &&
              CROWDIK_SPEC_RIG_JOINTS + CROWDIK_SPEC_RIG_JOINTS_WORDS <= CROWDIK_SPEC_RIG_CHAINS &&
              CROWDIK_SPEC_RIG_CHAINS + CROWDIK_SPEC_RIG_CHAINS_WORDS <= CROWDIK_SPEC_RIG_LIMITS &&
              CROWDIK_SPEC_RIG_LIMITS + CROWDIK_SPEC_RIG_LIMITS_WORDS <= 2047);
}  // namespace crowdik
#endif

#endif  // CROWDIK_LAYOUT_H
