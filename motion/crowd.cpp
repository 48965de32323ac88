// Seeded crowds and the procedural walk cycle of crowdik/crowd.h (the terrains: terrains.cpp;
// the start area and the input checks: crowd_inputs.cpp).
//
// This is input generation, not part of the solve: it only has to be deterministic and
// plausible. The walk plants each ankle target still on the animation's floor for half a cycle
// and swings it to the next plant point for the other half, on a path planned over the terrain
// (PlanSwing); the animated leg pose only roughly follows (it is the solvers' starting point,
// the targets are what the legs are solved to).
#include <crowdik/crowd.h>

#include "parallel.h"
#include "rng.h"
#include "swing.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <string>
#include <utility>

namespace crowdik {

namespace {

using namespace walk;

constexpr float kDegree = kPi / 180.0f;
constexpr glm::vec3 kAxisX{1.0f, 0.0f, 0.0f};
constexpr glm::vec3 kAxisY{0.0f, 1.0f, 0.0f};
constexpr glm::vec3 kAxisZ{0.0f, 0.0f, 1.0f};
constexpr glm::quat kNoRotation{1.0f, 0.0f, 0.0f, 0.0f};

// ---- The walk ----

constexpr float kCycleSeconds = 1.25f;  // stride / speed: one left and one right step

// Motion amplitudes of the walk (radians, metres at scale 1).
constexpr float kBob = 0.02f;                  // pelvis rise from double support to mid-stance
constexpr float kReach = 0.96f;                // of the leg's length: the stretch of a planted leg
constexpr float kPelvisYaw = 4.0f * kDegree;   // toward the forward leg
constexpr float kPelvisRoll = 3.0f * kDegree;  // the swing side dips (narrow hips: RollOf)
constexpr float kChestYaw = 3.0f * kDegree;    // counter to the pelvis
constexpr float kArmDown = 75.0f * kDegree;    // from the T-pose toward the body
constexpr float kArmSwing = 20.0f * kDegree;   // forward and back, against the same-side leg
constexpr float kElbowBend = 22.5f * kDegree, kElbowSwing = 7.5f * kDegree;
constexpr float kKneeStance = 5.0f * kDegree, kKneeMidStance = 10.0f * kDegree;
constexpr float kKneeSwing = 55.0f * kDegree;

// The parts of the rig the walk moves, found by chain role. Sides come from the rest pose:
// +x is the character's left.
struct Leg {
  std::uint32_t chain, thigh, knee, ankle;
  float hip_x;         // the hip's lateral offset from the root, metres at scale 1
  float phase_offset;  // cycles: left 0, right 0.5
};
struct Arm {
  std::uint32_t upper, lower;
  float side;  // +1 left, -1 right
};
struct WalkRig {
  std::vector<Leg> legs;
  std::vector<Arm> arms;
  std::uint32_t spine_base = CROWDIK_NO_PARENT;
  float leg_length = 0.0f;  // hip to ankle along the bones, at scale 1
  float roll = 0.0f;        // the pelvis roll's amplitude (RollOf)
  float root_above_hip = 0.0f;
  float ankle_height = 0.0f;  // above the sole
  float heel_back = 0.0f;     // the sole's extent behind and ahead of the ankle, at scale 1
  float toe_ahead = 0.0f;
};

std::vector<glm::vec3> RestPositionsMs(const Rig& rig) {
  std::vector<glm::vec3> rest(rig.joints.size(), glm::vec3(0.0f));
  for (std::size_t j = 1; j < rig.joints.size(); ++j)
    rest[j] = rest[rig.joints[j].parent] + rig.joints[j].offset_ls;
  return rest;
}

// The pelvis roll lifts the stance hip by hip_x * sin(roll) above the walk's planned stretch of
// the leg (kReach): at most kRollRise of the leg's length, so that the leg stays inside the
// grounding's soft_reach (97 % by default, 1 % above kReach) on wide hips too. Narrow hips (the
// default rig's: 0.1 m beside a 0.84 m leg) roll by kPelvisRoll, wider ones less.
constexpr float kRollRise = 0.0065f;
float RollOf(float hip_x, float leg_length) {
  const float hip = std::abs(hip_x);
  if (!(hip > 0.0f)) return kPelvisRoll;
  return std::min(kPelvisRoll, std::asin(std::min(kRollRise * leg_length / hip, 1.0f)));
}

WalkRig FindWalkRig(const Rig& rig) {
  const std::vector<glm::vec3> rest = RestPositionsMs(rig);
  WalkRig walk;
  for (std::uint32_t c = 0; c < rig.chains.size(); ++c) {
    const RigChain& chain = rig.chains[c];
    if (chain.role == CROWDIK_ROLE_LEG) {
      Leg leg{};
      leg.chain = c;
      leg.thigh = chain.joint[0];
      leg.knee = chain.joint[1];
      leg.ankle = chain.joint[chain.effector];
      leg.hip_x = rest[leg.thigh].x;
      leg.phase_offset = leg.hip_x >= 0.0f ? 0.0f : 0.5f;
      if (walk.legs.empty()) {
        for (std::uint32_t k = 1; k <= chain.effector; ++k)
          walk.leg_length += glm::length(rig.joints[chain.joint[k]].offset_ls);
        walk.root_above_hip = -rest[leg.thigh].y;
        walk.ankle_height = -chain.heel_ls.y;
        walk.heel_back = -chain.heel_ls.z;
        walk.toe_ahead = chain.toe_ls.z;
      }
      if (walk.legs.empty()) walk.roll = RollOf(leg.hip_x, walk.leg_length);
      walk.legs.push_back(leg);
    } else if (chain.role == CROWDIK_ROLE_ARM) {
      walk.arms.push_back(
          {chain.joint[0], chain.joint[1], rest[chain.joint[0]].x >= 0.0f ? 1.0f : -1.0f});
    } else if (chain.role == CROWDIK_ROLE_SPINE) {
      walk.spine_base = chain.joint[0];
    }
  }
  return walk;
}

// How far along its path a walker's root is, `u` cycles after its start. Cadence is constant
// (the cycle runs at speed / stride per second), and the stride shortens on steep ground by
// 1 / (1 + 1.5 g^2) for the walk floor's grade g (StrideOnGrade): on a 40-degree ramp to 49 %,
// on the course's stairs to 73 %, so that both feet stay within the legs' reach of the pelvis
// (the thigh's cone) and a swing foot covers less path than on level ground. The distance is
// integrated from the start in fixed steps of the cycle, so every frame of a walker sees the
// same route (and the same plants), at a cost that grows with the cycles walked: 4 height
// samples per step.

class Route {
 public:
  static constexpr float kStep = 1.0f / 16.0f;  // cycles
  static constexpr std::size_t kMaxSteps = std::size_t{1} << 16;

  Route(const GroundLine& path, float stride) : path_(path), stride_(stride) {}

  // Metres along the path at `u` cycles (u < 0: before the start, at the start's stride).
  float At(float u) {
    if (u <= 0.0f) return u * stride_ * Factor(0.0f);
    const float steps = u / kStep;
    if (steps >= static_cast<float>(kMaxSteps - 1)) {
      // A walk this long (thousands of cycles) has left any terrain: level ground beyond.
      const float last = At(static_cast<float>(kMaxSteps - 1) * kStep);
      return last + (u - static_cast<float>(kMaxSteps - 1) * kStep) * StrideAt(last);
    }
    const auto k = static_cast<std::size_t>(steps);
    while (distance_.size() < k + 2) {
      const float d = distance_.back();
      // Midpoint rule: the stride halfway through the step.
      const float half = d + 0.5f * kStep * stride_ * Factor(d);
      distance_.push_back(d + kStep * stride_ * Factor(half));
    }
    return distance_[k] + (distance_[k + 1] - distance_[k]) * (steps - static_cast<float>(k));
  }
  // The stride at `d` metres along the path.
  float StrideAt(float d) const { return stride_ * Factor(d); }

 private:
  float Factor(float d) const { return StrideOnGrade(GradeAt(path_, d)); }

  const GroundLine& path_;
  float stride_;
  std::vector<float> distance_{0.0f};
};

// One foot at leg phase `phi` (cycles): how far along the path it is, in strides from the
// start, and where in its swing. Stance is the first half of each leg cycle, with the foot
// planted where the root passes over it at mid-stance; swing is the second half, to the next
// plant point one stride on.
struct FootPhase {
  float plant;     // cycles from the walker's start to where this stance plants the foot (Route)
  float swing;     // 0..1 through the swing; 0 in stance
  float take_off;  // the walker's cycle at this swing's take-off and landing
  float landing;
  bool stance;
};

FootPhase FootAt(float phi, float offset, float phase) {
  const float k = std::floor(phi);
  const float f = phi - k;
  const float plant = k + 0.25f - offset - phase;  // the root is here at mid-stance
  const float take_off = k + 0.5f - offset, landing = k + 1.0f - offset;
  if (f < 0.5f) return {plant, 0.0f, take_off, landing, true};
  return {plant, 2.0f * f - 1.0f, take_off, landing, false};
}

// How far a plant of the walk may move to land on a tread (PlantOnTread).
constexpr float kTreadWindow = 0.15f;

// One leg's foot in one frame of the walk: its target in the animation's frame (on the walk's
// floor, which grounding maps onto the ground), and the floor it has under it.
struct LegFrame {
  FootPhase phase;
  glm::vec2 xz;   // the ankle target's position
  float ahead;    // how far along the path ahead of the root (behind: negative)
  float height;   // the ankle target above the walk's ankle line (can be negative)
  float floor_y;  // the floor the animation has under this foot
};

// What the walk can animate (crowd.h). The upper bounds keep a swing's terrain profile (one
// sample a centimetre over a stride) small: a 1e8 m stride would ask for 40 GB.
bool ValidWalker(const Walker& w) {
  const float values[] = {w.start_xz.x, w.start_xz.y,  w.heading, w.phase,
                          w.stride,     w.step_height, w.speed,   w.scale};
  for (const float v : values)
    if (!std::isfinite(v)) return false;
  return w.stride > 0.0f && w.stride <= 10.0f && w.scale > 0.0f && w.scale <= 100.0f &&
         w.speed >= 0.0f && w.speed <= 20.0f && w.step_height >= 0.0f && w.step_height <= 2.0f &&
         std::abs(w.start_xz.x) <= 1e6f && std::abs(w.start_xz.y) <= 1e6f;
}

// A walker in one frame of the walk: what the stages of AnimateWalker share.
struct WalkerFrame {
  const Terrain& terrain;
  const Walker& walker;
  float s;                     // the walker's scale
  float cycle;                 // cycles since time 0, from the walker's phase
  glm::vec2 dir;               // the walking direction, world xz
  glm::vec2 left;              // the character's left, world xz
  Route& route;                // along the root's line
  float travelled;             // metres along the path from the start
  glm::vec2 root_xz;           // the root, on the path
  float floor_y;               // the walk's floor around the root
  float reach;                 // the stretch of a planted leg, hip to ankle
  float heel_back, toe_ahead;  // the sole's extent behind and ahead of the ankle
};

// The pelvis is lowest at double support, where the feet are a quarter stride ahead of and
// behind the hips, and low enough there for the legs to reach them; it rises by the bob (as
// far as the legs reach) toward mid-stance, twice a cycle. The hip's height above the ankles.
float HipAboveAnkle(const WalkerFrame& f) {
  const float quarter = 0.25f * f.route.StrideAt(f.travelled);
  const float hip_low = std::sqrt(std::max(f.reach * f.reach - quarter * quarter, 0.0f));
  const float bob =
      std::min(kBob * f.s, f.reach - hip_low) * 0.5f * (1.0f - std::cos(4.0f * kPi * f.cycle));
  return hip_low + bob;
}

// A foot in swing, from its plant `from` along its line: its path planned over the terrain,
// the floor under it the ground under its sole shifted by the deficit grounding applies, which
// blends from the take-off's to the landing's. Sets the foot's height and floor; returns where
// along the line it is.
float SwingFoot(const WalkerFrame& f, const GroundLine& line, float from, LegFrame& foot) {
  const float to = PlantOnTread(line, f.route.At(foot.phase.plant + 1.0f), f.heel_back, f.toe_ahead,
                                kTreadWindow);
  const PathProfile path(line, from - f.heel_back, to + f.toe_ahead);
  const SwingPlan plan =
      PlanSwing(line, path, from, to, f.heel_back, f.toe_ahead, f.walker.step_height * f.s, f.s);
  const float w = foot.phase.swing;
  const float along = plan.Along(w);
  const auto walk_floor = [&](float at_cycle) {
    return WalkFloor(
        {f.terrain, f.walker.start_xz + f.dir * f.route.At(at_cycle - f.walker.phase), f.dir});
  };
  const float deficit_from = plan.from_ground - walk_floor(foot.phase.take_off);
  const float deficit_to = plan.to_ground - walk_floor(foot.phase.landing);
  const float deficit = deficit_from + (deficit_to - deficit_from) * Smoothstep(w);
  foot.floor_y = line.Sole(along - f.heel_back, along + f.toe_ahead) - deficit;
  foot.height = plan.Sole(w) - deficit - f.floor_y;
  return along;
}

// One foot this frame. In stance it is planted on a tread and its target lies on the walk's
// floor: grounding puts it onto the ground, and the pelvis drops by its deficit. In swing it
// follows its planned path (SwingFoot), so grounding adds that deficit and no more, and the
// swing reaches the ground as planned.
LegFrame FootFrame(const WalkerFrame& f, const Leg& leg) {
  LegFrame foot{};
  foot.phase = FootAt(f.cycle + leg.phase_offset, leg.phase_offset, f.walker.phase);
  const glm::vec2 lateral = f.left * (leg.hip_x * f.s);
  const GroundLine line{f.terrain, f.walker.start_xz, f.dir, lateral};
  const float from =
      PlantOnTread(line, f.route.At(foot.phase.plant), f.heel_back, f.toe_ahead, kTreadWindow);
  float along = from;
  foot.height = 0.0f;
  foot.floor_y = f.floor_y;
  if (!foot.phase.stance) along = SwingFoot(f, line, from, foot);
  foot.xz = f.walker.start_xz + f.dir * along + lateral;
  foot.ahead = along - f.travelled;
  return foot;
}

// The humanoid of the frame: its root above the walk's floor, each foot's floor, the weights.
void PlaceHumanoid(const WalkRig& walk, const WalkerFrame& f, const LegFrame* feet, float ankle_y,
                   float hip_above_ankle, float dt, Humanoid& humanoid) {
  humanoid.root_position_ws =
      glm::vec3(f.root_xz.x, ankle_y + hip_above_ankle + walk.root_above_hip * f.s, f.root_xz.y);
  humanoid.scale = f.s;
  humanoid.root_rotation_ws = glm::angleAxis(0.5f * kPi + f.walker.heading, kAxisY);
  for (std::size_t l = 0; l < walk.legs.size(); ++l)
    humanoid.floor_y[walk.legs[l].chain] = feet[l].floor_y;
  humanoid.ground_weight = 1.0f;
  humanoid.dt = dt;
}

// The left leg is forward at cycle 0 (heel strike), so the pelvis turns its left hip forward
// then, and dips on the swing side during each stance; the spine undoes the pelvis and turns
// the shoulders the other way. Returns the pelvis's rotation.
glm::quat PoseTorso(const WalkRig& walk, float cycle, float sway, glm::quat* locals) {
  const glm::quat pelvis = glm::angleAxis(-kPelvisYaw * sway, kAxisY) *
                           glm::angleAxis(walk.roll * std::sin(2.0f * kPi * cycle), kAxisZ);
  locals[0] = pelvis;
  if (walk.spine_base != CROWDIK_NO_PARENT)
    locals[walk.spine_base] = glm::conjugate(pelvis) * glm::angleAxis(kChestYaw * sway, kAxisY);
  return pelvis;
}

// Each leg's ankle target, and its thigh, knee and ankle rotations.
void PoseLegs(const WalkRig& walk, const LegFrame* feet, float ankle_y, float hip_above_ankle,
              float cycle, glm::quat pelvis, glm::quat* locals, HumanoidTarget* targets) {
  for (std::size_t l = 0; l < walk.legs.size(); ++l) {
    const Leg& leg = walk.legs[l];
    const LegFrame& foot = feet[l];
    HumanoidTarget& target = targets[leg.chain];
    target.position_ws = glm::vec3(foot.xz.x, ankle_y + foot.height, foot.xz.y);
    target.weight = 1.0f;
    target.rotation_ws = kNoRotation;
    target.rotation_weight = 0.0f;

    // The thigh points at the ankle target, and forward by half the knee bend more, so that the
    // knee bends forward; the foot undoes both to stay flat.
    const float pitch = std::atan2(foot.ahead, hip_above_ankle - foot.height);
    const float knee =
        foot.phase.stance
            ? kKneeStance + kKneeMidStance * std::sin(2.0f * kPi * (cycle + leg.phase_offset))
            : kKneeStance + kKneeSwing * std::sin(kPi * foot.phase.swing);
    const float thigh = pitch + 0.5f * knee;
    locals[leg.thigh] = glm::angleAxis(-thigh, kAxisX);  // -x turns -y toward +z: forward
    locals[leg.knee] = glm::angleAxis(knee, kAxisX);     // +x turns the shin back
    // Flat in the world: the foot undoes the pelvis, thigh and knee (the thigh hangs from it).
    locals[leg.ankle] = glm::conjugate(pelvis * locals[leg.thigh] * locals[leg.knee]);
  }
}

// Each arm hangs ~75 degrees down from the T-pose and swings against the leg of its side.
void PoseArms(const WalkRig& walk, float sway, glm::quat* locals) {
  for (const Arm& arm : walk.arms) {
    const float forward = -arm.side * kArmSwing * sway;  // left arm back at cycle 0
    locals[arm.upper] =
        glm::angleAxis(-forward, kAxisX) * glm::angleAxis(-arm.side * kArmDown, kAxisZ);
    // Bends the forearm toward +z: about -y for the left arm (rest +x), +y for the right.
    const float elbow = kElbowBend + kElbowSwing * forward / kArmSwing;
    locals[arm.lower] = glm::angleAxis(-arm.side * elbow, kAxisY);
  }
}

// Spine and arm targets: where the animation puts their effectors, weight 0 (the animation
// stands). Forward kinematics of the animated pose (the solvers' own) gives them.
void StandingTargets(const Rig& rig, const Humanoid& humanoid, const glm::quat* locals,
                     HumanoidTarget* targets) {
  assert(rig.joints.size() <= CROWDIK_MAX_RIG_JOINTS);
  JointPose pose[CROWDIK_MAX_RIG_JOINTS];
  ForwardKinematics(rig, humanoid, std::span(locals, rig.joints.size()),
                    std::span(pose, rig.joints.size()));
  for (std::uint32_t c = 0; c < rig.chains.size(); ++c) {
    const RigChain& chain = rig.chains[c];
    if (chain.role == CROWDIK_ROLE_LEG) continue;
    targets[c] = {pose[chain.joint[chain.effector]].position_ws, 0.0f, kNoRotation, 0.0f};
  }
}

// One walker's frame: its Humanoid, locals and targets.
void AnimateWalker(const Rig& rig, const WalkRig& walk, const Terrain& terrain,
                   const Walker& walker, float time, float dt, Humanoid& humanoid,
                   glm::quat* locals, HumanoidTarget* targets) {
  const float s = walker.scale;
  const float cycle = walker.phase + time * walker.speed / walker.stride;
  const float cos_h = std::cos(walker.heading), sin_h = std::sin(walker.heading);
  // Heading h turns +x about +y by h; model +z (forward) turns onto it by h + 90 degrees, and
  // model +x (left) onto `left`.
  const glm::vec2 dir(cos_h, -sin_h);
  const glm::vec2 left(-sin_h, -cos_h);
  const GroundLine root_line{terrain, walker.start_xz, dir};
  Route route(root_line, walker.stride * s);
  const float travelled = route.At(cycle - walker.phase);
  const glm::vec2 root_xz = walker.start_xz + dir * travelled;
  const WalkerFrame f{terrain,
                      walker,
                      s,
                      cycle,
                      dir,
                      left,
                      route,
                      travelled,
                      root_xz,
                      WalkFloor({terrain, root_xz, dir}),
                      kReach * walk.leg_length * s,
                      walk.heel_back * s,
                      walk.toe_ahead * s};

  LegFrame feet[CROWDIK_MAX_LEGS];
  float hip_above_ankle = HipAboveAnkle(f);
  for (std::size_t l = 0; l < walk.legs.size(); ++l) {
    feet[l] = FootFrame(f, walk.legs[l]);
    // Low enough for this leg to reach its foot: a plant moved onto a tread can lie further
    // from the hip than a quarter stride.
    const float ahead = feet[l].ahead;
    hip_above_ankle =
        std::min(hip_above_ankle,
                 std::sqrt(std::max(f.reach * f.reach - ahead * ahead, 0.0f)) + feet[l].height);
  }
  const float ankle_y = f.floor_y + walk.ankle_height * s;
  PlaceHumanoid(walk, f, feet, ankle_y, hip_above_ankle, dt, humanoid);

  std::fill(locals, locals + rig.joints.size(), kNoRotation);
  const float sway = std::cos(2.0f * kPi * cycle);
  const glm::quat pelvis = PoseTorso(walk, cycle, sway, locals);
  PoseLegs(walk, feet, ankle_y, hip_above_ankle, cycle, pelvis, locals, targets);
  PoseArms(walk, sway, locals);
  StandingTargets(rig, humanoid, locals, targets);
}

// ---- Room to stand: the lanes of MakeCrowd ----

// Walkers on one heading whose ground speeds (speed times scale) differ move relative to each
// other along that heading only, so walkers on lines along it that are `spacing` apart across
// never come nearer, and walkers on one line at one speed keep their distance. Lanes are such
// lines, and each lane has one speed. The layout is computed in doubles, so that a lane on the
// area's edge is not lost to rounding.
constexpr std::uint64_t kHeadingStream = 0x68656164696e67ull;  // the seeds' streams, apart from
constexpr std::uint64_t kLaneStream = 0x6c616e65ull;           // the walkers' Mix64(w)
constexpr std::uint64_t kOrderStream = 0x6f72646572ull;
constexpr double kEdge = 1e-9;  // metres: a slot this near the area's edge is inside

// One place a walker can start: lane `lane`, `u` metres along the heading, `w` across.
struct Slot {
  double u, w;
  std::uint64_t lane;
};

struct Lanes {
  glm::dvec2 dir, across;  // the heading's direction and the lanes' across, world xz
  glm::dvec2 lo, hi;       // the area the slots lie in
  double cell;             // metres between lanes, and between slots of a lane

  // Narrows [u0, u1] to where lo <= a u + b <= hi; false where that leaves nothing.
  static bool Clip(double a, double b, double lo, double hi, double& u0, double& u1) {
    if (std::abs(a) < 1e-12) return b >= lo - kEdge && b <= hi + kEdge;
    double t0 = (lo - b) / a, t1 = (hi - b) / a;
    if (t0 > t1) std::swap(t0, t1);
    u0 = std::max(u0, t0 - kEdge), u1 = std::min(u1, t1 + kEdge);
    return u0 <= u1;
  }

  // The slots, lane by lane from one side of the area to the other, until `limit` of them:
  // their number, and each of them in `out` when given. Lanes and slots are centred in the
  // area, `cell` apart.
  std::uint64_t Fill(std::uint64_t limit, std::vector<Slot>* out) const {
    const glm::dvec2 corners[] = {lo, {hi.x, lo.y}, {lo.x, hi.y}, hi};
    double w_min = glm::dot(corners[0], across), w_max = w_min;
    for (const glm::dvec2 c : corners)
      w_min = std::min(w_min, glm::dot(c, across)), w_max = std::max(w_max, glm::dot(c, across));
    const double lanes = std::floor((w_max - w_min) / cell + kEdge) + 1.0;
    const double w_first = 0.5 * (w_min + w_max) - 0.5 * (lanes - 1.0) * cell;
    std::uint64_t slots = 0;
    for (double k = 0.0; k < lanes && slots < limit; k += 1.0) {
      const double w = w_first + k * cell;
      double u0 = -std::numeric_limits<double>::max(), u1 = std::numeric_limits<double>::max();
      if (!Clip(dir.x, w * across.x, lo.x, hi.x, u0, u1) ||
          !Clip(dir.y, w * across.y, lo.y, hi.y, u0, u1))
        continue;
      const double here =
          std::min(std::floor((u1 - u0) / cell + kEdge) + 1.0, static_cast<double>(limit - slots));
      const double u_first = 0.5 * (u0 + u1) - 0.5 * (here - 1.0) * cell;
      if (out)
        for (double m = 0.0; m < here; m += 1.0)
          out->push_back({u_first + m * cell, w, static_cast<std::uint64_t>(k)});
      slots += static_cast<std::uint64_t>(here);
    }
    return slots;
  }
};

// The crowd's one heading when it keeps a spacing.
float CrowdHeading(const CrowdDesc& desc) {
  detail::Rng rng(detail::Mix64(desc.seed ^ kHeadingStream));
  return rng.Range(-desc.max_heading, desc.max_heading);
}

// The lanes `cell` apart, in the area shrunk by `margin` (at most half its smaller side) on
// each side.
Lanes LanesOf(const CrowdDesc& desc, double cell, double margin) {
  const double h = static_cast<double>(CrowdHeading(desc));
  const glm::dvec2 lo(desc.area_min), hi(desc.area_max);
  return {{std::cos(h), -std::sin(h)}, {std::sin(h), std::cos(h)}, lo + margin, hi - margin, cell};
}

// The jitter a walker's start may take along and across its lane, at lanes `cell` apart: 40 % of
// the slack beyond the spacing, so that two neighbours stay a fifth of it beyond the spacing,
// and small enough for the area to hold the slots EdgeMargin in from its edges.
double Jitter(const CrowdDesc& desc, double cell) {
  const glm::dvec2 size = glm::dvec2(desc.area_max) - glm::dvec2(desc.area_min);
  return std::min(0.4 * (cell - static_cast<double>(desc.spacing)),
                  0.5 * std::min(size.x, size.y) / 1.5);
}
// How far in from the area's edges the slots lie: a start's jitter in x or z is at most
// sqrt(2) times its jitter along and across.
double EdgeMargin(const CrowdDesc& desc, double cell) { return 1.5 * Jitter(desc, cell); }

// The widest cell from the spacing up at which the lanes hold the count (the spacing itself
// holds it: ValidateCrowd): bisected.
double SpreadCell(const CrowdDesc& desc) {
  const double spacing = static_cast<double>(desc.spacing);
  const auto holds = [&](double cell) {
    return LanesOf(desc, cell, EdgeMargin(desc, cell)).Fill(desc.count, nullptr) >= desc.count;
  };
  const glm::dvec2 size = glm::dvec2(desc.area_max) - glm::dvec2(desc.area_min);
  double lo = spacing, hi = spacing + std::sqrt(glm::dot(size, size)) + spacing;
  if (holds(hi)) return hi;
  for (int k = 0; k < 40; ++k) {
    const double mid = 0.5 * (lo + hi);
    (holds(mid) ? lo : hi) = mid;
  }
  return lo;
}

// MakeCrowd at spacing 0: every walker on its own.
std::vector<Walker> ScatteredCrowd(const CrowdDesc& desc) {
  std::vector<Walker> walkers(desc.count);
  for (std::uint32_t w = 0; w < desc.count; ++w) {
    // One generator per walker, so that a crowd of n is a prefix of a crowd of n + 1. Every draw
    // is named before it is used: argument evaluation order is unspecified.
    detail::Rng rng(detail::Mix64(desc.seed) ^ detail::Mix64(w));
    Walker& walker = walkers[w];
    const float x = rng.Range(desc.area_min.x, desc.area_max.x);
    const float z = rng.Range(desc.area_min.y, desc.area_max.y);
    walker.start_xz = glm::vec2(x, z);
    walker.heading = rng.Range(-desc.max_heading, desc.max_heading);
    walker.phase = rng.Unit();
    walker.scale = rng.Range(desc.min_scale, desc.max_scale);
    walker.speed = rng.Range(desc.min_speed, desc.max_speed);
    walker.stride = walker.speed * kCycleSeconds;
    walker.step_height = rng.Range(0.10f, 0.14f);
  }
  return walkers;
}

// MakeCrowd at a spacing: the lanes at the widest cell that holds the count, the slots taken in
// an order drawn from the seed (a partial Fisher-Yates shuffle), so that the crowd's first
// walkers are spread over the whole area.
std::vector<Walker> LaneCrowd(const CrowdDesc& desc) {
  const double cell = SpreadCell(desc);
  const double jitter = Jitter(desc, cell);
  const Lanes lanes = LanesOf(desc, cell, EdgeMargin(desc, cell));
  std::vector<Slot> slots;
  lanes.Fill(std::numeric_limits<std::uint64_t>::max(), &slots);
  detail::Rng order(detail::Mix64(desc.seed ^ kOrderStream));
  const float heading = CrowdHeading(desc);
  const float min_ground = desc.min_speed * desc.min_scale;
  const float max_ground = desc.max_speed * desc.max_scale;
  std::vector<Walker> walkers(desc.count);
  for (std::uint32_t w = 0; w < desc.count; ++w) {
    const std::uint64_t pick = w + order.Next() % (slots.size() - w);
    std::swap(slots[w], slots[pick]);
    const Slot& slot = slots[w];
    detail::Rng lane(detail::Mix64(desc.seed ^ kLaneStream) ^ detail::Mix64(slot.lane));
    const float ground = lane.Range(min_ground, max_ground);
    detail::Rng rng(detail::Mix64(desc.seed) ^ detail::Mix64(w));
    Walker& walker = walkers[w];
    const double along = slot.u + jitter * static_cast<double>(rng.Range(-1.0f, 1.0f));
    const double across = slot.w + jitter * static_cast<double>(rng.Range(-1.0f, 1.0f));
    walker.start_xz = glm::vec2(lanes.dir * along + lanes.across * across);
    walker.heading = heading;
    walker.phase = rng.Unit();
    // The scales at which this lane's ground speed is a speed within the range.
    const float small =
        desc.max_speed > 0.0f ? std::max(desc.min_scale, ground / desc.max_speed) : desc.min_scale;
    const float large =
        desc.min_speed > 0.0f ? std::min(desc.max_scale, ground / desc.min_speed) : desc.max_scale;
    walker.scale = rng.Range(small, std::max(small, large));
    walker.speed = walker.scale > 0.0f ? ground / walker.scale : 0.0f;
    walker.stride = walker.speed * kCycleSeconds;
    walker.step_height = rng.Range(0.10f, 0.14f);
  }
  return walkers;
}

// A length for a sentence: three significant digits.
std::string Metres(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", value);
  return text;
}

}  // namespace

std::vector<Walker> MakeCrowd(const CrowdDesc& desc) {
  if (ValidateCrowd(desc)) return {};
  return desc.spacing > 0.0f ? LaneCrowd(desc) : ScatteredCrowd(desc);
}

Error ValidateCrowd(const CrowdDesc& desc) {
  if (!(desc.spacing >= 0.0f) || !std::isfinite(desc.spacing))
    return InvalidInput("crowd spacing must be a finite number of metres, 0 or more, not " +
                        Metres(static_cast<double>(desc.spacing)));
  if (desc.spacing == 0.0f || desc.count == 0) return {};
  const float corners[] = {desc.area_min.x, desc.area_min.y, desc.area_max.x, desc.area_max.y};
  for (const float v : corners)
    if (!std::isfinite(v)) return InvalidInput("crowd area must be finite");
  if (desc.area_min.x > desc.area_max.x || desc.area_min.y > desc.area_max.y)
    return InvalidInput("crowd area_min must not be beyond area_max");
  if (!std::isfinite(desc.max_heading)) return InvalidInput("crowd max_heading must be finite");
  const double spacing = static_cast<double>(desc.spacing);
  const std::uint64_t holds = LanesOf(desc, spacing, 0.0).Fill(desc.count, nullptr);
  if (holds >= desc.count) return {};
  const glm::vec2 size = desc.area_max - desc.area_min;
  return InvalidInput(
      "a crowd of " + std::to_string(desc.count) + " walkers does not fit its start area of " +
      Metres(static_cast<double>(size.x)) + " m x " + Metres(static_cast<double>(size.y)) +
      " m at a spacing of " + Metres(spacing) + " m (it holds " + std::to_string(holds) +
      "): give a larger area (for a fitted one, a larger terrain or a shorter "
      "run), fewer walkers or a smaller crowd spacing");
}

void AnimateCrowd(const Rig& rig, const Terrain& terrain, const std::vector<Walker>& walkers,
                  float time, float dt, std::vector<Humanoid>& humanoids,
                  std::vector<glm::quat>& locals, std::vector<HumanoidTarget>& targets,
                  unsigned thread_count) {
  const std::size_t joints = rig.joints.size(), chains = rig.chains.size();
  humanoids.resize(walkers.size());
  locals.resize(walkers.size() * joints);
  targets.resize(walkers.size() * chains);
  if (ValidateCrowdInputs(rig, terrain)) {
    // Refused: nothing the rig or the terrain says is read, only its sizes.
    for (std::size_t w = 0; w < walkers.size(); ++w)
      InvalidWalkerFrame(joints, chains, humanoids[w], locals.data() + w * joints,
                         targets.data() + w * chains);
    return;
  }
  const WalkRig walk = FindWalkRig(rig);
  // Walkers are independent: any thread count gives the same result as one.
  detail::ParallelFor(walkers.size(), thread_count, [&](std::size_t first, std::size_t count) {
    for (std::size_t w = first; w < first + count; ++w) {
      if (ValidWalker(walkers[w])) {
        AnimateWalker(rig, walk, terrain, walkers[w], time, dt, humanoids[w], &locals[w * joints],
                      &targets[w * chains]);
        continue;
      }
      InvalidWalkerFrame(joints, chains, humanoids[w], &locals[w * joints], &targets[w * chains]);
    }
  });
}

}  // namespace crowdik
