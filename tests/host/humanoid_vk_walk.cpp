// The walks of the humanoid kernel's motion tests (humanoid_vk_walk.h): the measures of one
// solved frame, the report and the criteria, and the walk itself on both solvers.
#include "humanoid_vk_walk.h"

#include "humanoid_vk_support.h"

#include <crowdik/compare.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <glm/geometric.hpp>
#include <map>
#include <numbers>
#include <span>
#include <string>
#include <vector>

namespace crowdik::test {
namespace {

constexpr double kDegrees = 180.0 / std::numbers::pi;

std::string Where(const Rig& rig, std::size_t walker, std::size_t frame, std::uint32_t chain,
                  glm::vec3 p, const GroundState& in, const GroundState& out) {
  char text[256];
  std::snprintf(text, sizeof text,
                "walker %zu frame %zu %s at (%.3f, %.3f, %.3f), foot offset %.4f -> %.4f m", walker,
                frame, rig.chain_names[chain].c_str(), static_cast<double>(p.x),
                static_cast<double>(p.y), static_cast<double>(p.z),
                static_cast<double>(in.foot_offset[chain]),
                static_cast<double>(out.foot_offset[chain]));
  return text;
}

glm::vec3 Rotate(glm::quat q, glm::vec3 v) { return q * v; }

double AngleDegrees(glm::vec3 a, glm::vec3 b) {
  return std::atan2(static_cast<double>(glm::length(glm::cross(a, b))),
                    static_cast<double>(glm::dot(a, b))) *
         kDegrees;
}

// One humanoid of one solved frame, as the measures below read it.
struct OneHumanoid {
  const Rig& rig;
  const Terrain& t;
  const Animation& a;
  const Side& side;
  const std::vector<GroundState>& states_in;
  std::size_t h, frame;
  const Humanoid& hu;
  const JointPose* pose;
  bool flagged;
  bool clip;  // played from a clip (AnimateClipCrowd), not the built-in walk

  std::string WhereFoot(std::uint32_t c, glm::vec3 p) const {
    return Where(rig, h, frame, c, p, states_in[h], side.statuses[h].state);
  }
};

// A sole point's distance from the ground: its height above the ground times the ground
// normal's y there (to the ground's tangent plane). On a tread's edge the 1 cm grid cell is a
// riser 6-10 times steeper than it is wide, where the leg's 0.2 mm tolerance alone would read as
// 1.6 mm of height.
double Clearance(const Terrain& t, glm::vec3 p) {
  bool outside = false;
  return (p.y - TerrainHeight(t, p.x, p.z, outside)) *
         static_cast<double>(TerrainNormal(t, p.x, p.z).y);
}

// The animated foot's rotation: the root's heading, then the locals down the rig.
glm::quat AnimatedFoot(const OneHumanoid& s, const RigChain& chain) {
  const std::size_t joints = s.rig.joints.size();
  glm::quat q = s.hu.root_rotation_ws * s.a.locals[s.h * joints];
  std::vector<std::uint32_t> path;
  for (std::uint32_t j = chain.joint[chain.effector]; j != 0; j = s.rig.joints[j].parent)
    path.push_back(j);
  for (auto it = path.rbegin(); it != path.rend(); ++it) q = q * s.a.locals[s.h * joints + *it];
  return q;
}

// The animated foot's tilt from level, degrees.
double AnimatedFootTilt(const OneHumanoid& s, const RigChain& chain) {
  return AngleDegrees(Rotate(AnimatedFoot(s, chain), glm::vec3(0.0f, 1.0f, 0.0f)),
                      glm::vec3(0.0f, 1.0f, 0.0f));
}

// Planted: the walk's stance target has no lift (AnimateCrowd: the ankle target on the
// animation's floor, ankle height above it); a clip's pinned plant neither (AnimateClipCrowd:
// its lowest sole point on the floor), to float rounding.
bool Planted(const OneHumanoid& s, std::uint32_t c) {
  const RigChain& chain = s.rig.chains[c];
  const glm::vec3 t = s.a.targets[s.h * s.rig.chains.size() + c].position_ws;
  if (!s.clip) return t.y == s.hu.floor_y[c] + -chain.heel_ls.y * s.hu.scale;
  const glm::quat foot = glm::normalize(AnimatedFoot(s, chain));
  const float lift = (t.y - s.hu.floor_y[c]) + std::min(Rotate(foot, chain.heel_ls * s.hu.scale).y,
                                                        Rotate(foot, chain.toe_ls * s.hu.scale).y);
  return std::abs(lift) < 1e-5f;
}

// A planted foot of an unflagged humanoid: on the ground, its sole along the ground.
void MeasurePlanted(const OneHumanoid& s, std::uint32_t c, glm::vec3 heel, glm::vec3 toe,
                    double lowest, Motion& m) {
  const RigChain& chain = s.rig.chains[c];
  const JointPose& foot = s.pose[chain.joint[chain.effector]];
  const double ankle_limit = std::acos(static_cast<double>(s.rig.info.max_ankle_cos)) * kDegrees;
  ++m.planted;
  if (std::abs(lowest) > m.planted_max) m.planted_where = s.WhereFoot(c, foot.position_ws);
  m.planted_max = std::max(m.planted_max, std::abs(lowest));
  m.planted_sum += std::abs(lowest);
  // The ground the sole rests on: of the ground under heel, ankle and toe, the one whose normal
  // is nearest the sole's (at a slope's kink or a step edge the foot rests on one side of it,
  // docs/ALGORITHM.md GroundFeet).
  const glm::vec3 sole_normal = Rotate(foot.rotation_ws, glm::vec3(0.0f, 1.0f, 0.0f));
  glm::vec3 ground_normal(0.0f, 1.0f, 0.0f);
  double tilt = 180.0;
  for (const glm::vec3 at : {heel, foot.position_ws, toe}) {
    const glm::vec3 n = TerrainNormal(s.t, at.x, at.z);
    if (AngleDegrees(sole_normal, n) < tilt) {
      tilt = AngleDegrees(sole_normal, n);
      ground_normal = n;
    }
  }
  // The ground under the sole from heel to toe, a sample a centimetre: a rise of more than 1 cm
  // between two is a step edge under the foot.
  const glm::vec3 along = toe - heel;
  const int samples = static_cast<int>(glm::length(glm::vec2(along.x, along.z)) / 0.01f) + 1;
  bool outside = false;
  float previous = TerrainHeight(s.t, heel.x, heel.z, outside);
  for (int k = 1; k <= samples; ++k) {
    const glm::vec3 at = heel + along * (static_cast<float>(k) / static_cast<float>(samples));
    const float h = TerrainHeight(s.t, at.x, at.z, outside);
    if (std::abs(h - previous) > 0.01f) {
      if (m.over_edge++ == 0) m.over_edge_where = s.WhereFoot(c, foot.position_ws);
      break;
    }
    previous = h;
  }
  const double ground_tilt = AngleDegrees(ground_normal, glm::vec3(0.0f, 1.0f, 0.0f));
  if (ground_tilt > ankle_limit) return;
  ++m.tilt_checked;
  if (tilt > m.tilt_max) {
    m.worst_tilt_ground = ground_tilt;
    m.worst_tilt_animated = AnimatedFootTilt(s, chain);
  }
  m.tilt_max = std::max(m.tilt_max, tilt);
  m.tilt_sum += tilt;
}

// A planted ankle's drift along the ground (x, z) since its plant began, over the plants of
// unflagged humanoids (a flagged frame ends the plant).
void MeasureSlide(const OneHumanoid& s, std::uint32_t c, bool planted, Motion& m) {
  const RigChain& chain = s.rig.chains[c];
  const glm::vec3 ankle = s.pose[chain.joint[chain.effector]].position_ws;
  const std::size_t i = s.h * s.rig.chains.size() + c;
  if (planted) {
    if (!m.was_planted[i]) {
      m.plant_start[i] = {ankle.x, ankle.z};
      ++m.plants;
    }
    const double slide = glm::length(glm::vec2(ankle.x, ankle.z) - m.plant_start[i]);
    if (slide > m.slide_max) m.slide_where = s.WhereFoot(c, ankle);
    m.slide_max = std::max(m.slide_max, slide);
  }
  m.was_planted[i] = planted;
}

constexpr double kNoStanceYet = -2.0;  // Posture::swing_peak before the leg's first stance

// Leg c's posture (Posture): its knee's flexion at mid-stance, over a swing and at contact.
void MeasurePosture(const OneHumanoid& s, std::uint32_t c, glm::vec3 forward, Posture& p) {
  const RigChain& chain = s.rig.chains[c];
  const glm::vec3 hip = s.pose[chain.joint[0]].position_ws;
  const glm::vec3 knee = s.pose[chain.joint[1]].position_ws;
  const glm::vec3 ankle = s.pose[chain.joint[chain.effector]].position_ws;
  double leg = 0.0;
  for (std::uint32_t k = 1; k <= chain.effector; ++k)
    leg += glm::length(s.rig.joints[chain.joint[k]].offset_ls) * s.hu.scale;
  const double flexion = AngleDegrees(knee - hip, ankle - knee);
  const std::size_t i = s.h * s.rig.chains.size() + c;
  p.swing_peak.resize(s.a.humanoids.size() * s.rig.chains.size(), kNoStanceYet);
  p.take_off_y.resize(p.swing_peak.size(), 0.0f);
  if (!Planted(s, c)) {
    if (p.swing_peak[i] != kNoStanceYet && !s.flagged)  // a swing seen from its take-off
      p.swing_peak[i] = std::max(p.swing_peak[i], flexion);
    return;
  }
  if (p.swing_peak[i] >= 0.0 && !s.flagged) {  // foot contact
    p.swing_peak_knee.Add(p.swing_peak[i]);
    const double rise = static_cast<double>(ankle.y - p.take_off_y[i]);
    if (rise >= 0.05 * static_cast<double>(s.hu.scale)) p.climb_contact_knee.Add(flexion);
    if (rise <= -0.05 * static_cast<double>(s.hu.scale)) p.descent_contact_knee.Add(flexion);
  }
  p.swing_peak[i] = -1.0;
  p.take_off_y[i] = ankle.y;
  if (!s.flagged && std::abs(static_cast<double>(glm::dot(ankle - hip, forward))) <= 0.05 * leg) {
    p.mid_stance_knee.Add(flexion);
    p.mid_stance_extension.Add(static_cast<double>(glm::length(ankle - hip)) / leg);
  }
}

// Leg c: the sole against the ground and its slide (unflagged humanoids), and the knee's bend.
void MeasureLeg(const OneHumanoid& s, std::uint32_t c, glm::vec3 forward, Motion& m) {
  const RigChain& chain = s.rig.chains[c];
  const JointPose& foot = s.pose[chain.joint[chain.effector]];
  MeasureSlide(s, c, !s.flagged && Planted(s, c), m);
  if (!s.flagged) {
    const glm::vec3 heel = foot.position_ws + Rotate(foot.rotation_ws, chain.heel_ls * s.hu.scale);
    const glm::vec3 toe = foot.position_ws + Rotate(foot.rotation_ws, chain.toe_ls * s.hu.scale);
    const double heel_clear = Clearance(s.t, heel), toe_clear = Clearance(s.t, toe);
    if (std::max(-heel_clear, -toe_clear) > m.below_max) {
      m.below_max = std::max(-heel_clear, -toe_clear);
      m.below_where = s.WhereFoot(c, foot.position_ws);
    }
    if (Planted(s, c)) MeasurePlanted(s, c, heel, toe, std::min(heel_clear, toe_clear), m);
  }
  // The knee bends toward the chain direction (forward).
  const glm::vec3 hip = s.pose[chain.joint[0]].position_ws;
  const glm::vec3 knee = s.pose[chain.joint[1]].position_ws;
  const glm::vec3 u = glm::normalize(foot.position_ws - hip);
  const glm::vec3 k = knee - hip;
  const double along = glm::dot(k - u * glm::dot(k, u), forward);
  ++m.knee_checks;
  m.knee_flips += !(along > 0.0);
  m.knee_min = std::min(m.knee_min, along);
  MeasurePosture(s, c, forward, m.posture);
}

// Every joint's move since the previous frame, over the walker's scale: a small walker's joints
// are held to a bound as tight, for their size, as a large one's.
void MeasureMoves(const OneHumanoid& s, const std::vector<JointPose>& previous, Motion& m) {
  const std::size_t joints = s.rig.joints.size();
  for (std::size_t j = 0; j < joints; ++j) {
    const glm::vec3 from = previous[s.h * joints + j].position_ws, to = s.pose[j].position_ws;
    const double move = glm::length(to - from) / static_cast<double>(s.hu.scale);
    m.move_sum += move;
    ++m.move_count;
    m.moves_over_5cm += move > 0.05;
    m.unflagged_moves_over_5cm += move > 0.05 && !s.flagged;
    if (move <= m.move_max) continue;
    m.move_max = move;
    m.move_joint = j;
    m.move_walker = s.h;
    m.move_frame = s.frame;
    char text[160];
    std::snprintf(text, sizeof text, "from (%.3f, %.3f, %.3f) to (%.3f, %.3f, %.3f)",
                  static_cast<double>(from.x), static_cast<double>(from.y),
                  static_cast<double>(from.z), static_cast<double>(to.x), static_cast<double>(to.y),
                  static_cast<double>(to.z));
    m.move_where = text;
  }
}

// Every joint's move since the previous frame in the animated pose, the pose the solvers start
// from (what the animation itself asks of the joints), over the walker's scale.
void MeasureAnimatedMoves(const OneHumanoid& s, const std::vector<JointPose>& animated,
                          bool has_previous, Motion& m) {
  for (std::size_t j = 0; j < animated.size(); ++j) {
    glm::vec3& previous = m.animated_previous[s.h * animated.size() + j];
    if (has_previous)
      m.animated_move_max =
          std::max(m.animated_move_max,
                   static_cast<double>(glm::length(animated[j].position_ws - previous)) /
                       static_cast<double>(s.hu.scale));
    previous = animated[j].position_ws;
  }
}

// The pelvis offset docs/ALGORITHM.md (DropPelvis) asks for, from the solver's foot offsets and
// the animated pose, in doubles: each leg's vote (its offset plus the room its leg leaves the
// hips to rise, for a planted foot none above 0), the lowest (with no foot planted, the lowest
// offset), clamped, times the ground weight.
double ExpectedPelvis(const OneHumanoid& s, const std::vector<JointPose>& animated) {
  const RigInfo& info = s.rig.info;
  const double scale = s.hu.scale;
  double drop = 1e30, lowest = 1e30;
  bool planted = false;
  for (std::uint32_t c = 0; c < s.rig.chains.size(); ++c) {
    const RigChain& chain = s.rig.chains[c];
    if (chain.role != CROWDIK_ROLE_LEG) continue;
    const double offset = s.side.statuses[s.h].state.foot_offset[c];
    const glm::dvec3 t(s.a.targets[s.h * s.rig.chains.size() + c].position_ws);
    const glm::dquat foot(glm::normalize(animated[chain.joint[chain.effector]].rotation_ws));
    const double lift = (t.y - static_cast<double>(s.hu.floor_y[c])) +
                        std::min((foot * (glm::dvec3(chain.heel_ls) * scale)).y,
                                 (foot * (glm::dvec3(chain.toe_ls) * scale)).y);
    const bool lifted = lift > 1e-3 * scale;
    planted = planted || !lifted;
    double reach = 0.0;
    for (std::uint32_t k = 0; k < chain.effector; ++k)
      reach += glm::length(glm::dvec3(animated[chain.joint[k + 1]].position_ws) -
                           glm::dvec3(animated[chain.joint[k]].position_ws));
    reach *= 0.995 * static_cast<double>(info.soft_reach);
    const glm::dvec3 to = t - glm::dvec3(animated[chain.joint[0]].position_ws);
    const double room = to.y + std::sqrt(std::max(reach * reach - to.x * to.x - to.z * to.z, 0.0));
    const double vote = offset + (lifted ? room : std::min(room, 0.0));
    drop = std::min(drop, vote);
    lowest = std::min(lowest, offset);
  }
  return std::clamp(planted ? drop : lowest, -static_cast<double>(info.max_pelvis_drop) * scale,
                    static_cast<double>(info.max_step) * scale) *
         static_cast<double>(s.hu.ground_weight);
}

// The pelvis offset: what DropPelvis asks for (ExpectedPelvis, within 1e-5 m at scale 1 for the
// rounding of floats against doubles), where the speed limit (half of it rising) lets it be, and
// the root moved by it.
void MeasurePelvis(const OneHumanoid& s, const std::vector<JointPose>& animated, Motion& m) {
  const RigInfo& info = s.rig.info;
  const double expected = ExpectedPelvis(s, animated);
  const double got = s.side.statuses[s.h].state.pelvis_offset;
  const double before = s.states_in[s.h].pelvis_offset;
  // The speed limit, half of it rising.
  const double step = static_cast<double>(info.max_offset_speed * s.hu.scale * s.hu.dt) *
                      (expected > before ? 0.5 : 1.0);
  const double tolerance = 1e-5 * static_cast<double>(s.hu.scale);
  if (s.hu.dt > 0.0f && std::abs(expected - before) > step + tolerance) {
    ++m.pelvis_limited;
    m.pelvis_mismatches += std::abs(std::abs(got - before) - step) > 1e-6;
  } else if (!(s.hu.dt > 0.0f && std::abs(expected - before) > step - tolerance)) {
    ++m.pelvis_checked;
    m.pelvis_max = std::max(m.pelvis_max, std::abs(got - expected));
    m.pelvis_mismatches += std::abs(got - expected) > tolerance;
  }
  m.pelvis_mismatches +=
      s.pose[0].position_ws.y != s.hu.root_position_ws.y + s.side.statuses[s.h].state.pelvis_offset;
}

void Measure(const Rig& rig, const Terrain& t, const Animation& a, const Side& side,
             const std::vector<JointPose>& previous, bool has_previous,
             const std::vector<GroundState>& states_in, std::size_t frame, bool clip, Motion& m) {
  const std::size_t joints = rig.joints.size();
  ++m.frames;
  m.was_planted.resize(a.humanoids.size() * rig.chains.size());
  m.plant_start.resize(m.was_planted.size());
  m.animated_previous.resize(a.humanoids.size() * joints);
  for (std::size_t h = 0; h < a.humanoids.size(); ++h) {
    // A flagged frame may miss its target (a foot on a step too high, down a hole): its feet
    // are not measured against the ground, everything else is.
    const OneHumanoid s{rig,
                        t,
                        a,
                        side,
                        states_in,
                        h,
                        frame,
                        a.humanoids[h],
                        side.poses.data() + h * joints,
                        side.statuses[h].flags != 0,
                        clip};
    m.flagged += s.flagged;
    const glm::vec3 forward = Rotate(s.hu.root_rotation_ws, glm::vec3(0.0f, 0.0f, 1.0f));
    for (std::uint32_t c = 0; c < rig.chains.size(); ++c)
      if (rig.chains[c].role == CROWDIK_ROLE_LEG) MeasureLeg(s, c, forward, m);
    for (std::size_t j = 1; j < joints; ++j) {
      const double rest = glm::length(rig.joints[j].offset_ls) * s.hu.scale;
      const double got =
          glm::length(s.pose[j].position_ws - s.pose[rig.joints[j].parent].position_ws);
      m.bone_max = std::max(m.bone_max, std::abs(got - rest) / rest);
    }
    if (has_previous) MeasureMoves(s, previous, m);
    std::vector<JointPose> animated(joints);
    ForwardKinematics(rig, s.hu, std::span(a.locals).subspan(h * joints, joints), animated);
    MeasureAnimatedMoves(s, animated, has_previous, m);
    MeasurePelvis(s, animated, m);
  }
}

void ReportMotion(const char* solver, const Rig& rig, const Motion& m) {
  std::printf(
      "motion (%s): %zu frames; planted feet %zu: lowest sole point off the ground max %.6f m, "
      "mean %.6f m [worst: %s]; sole normal vs ground normal on %zu planted feet: max %.4f deg "
      "(ground tilt there %.2f deg, the animated foot's own tilt %.2f deg), mean %.4f deg; deepest "
      "sole point below ground %.6f m [%s]; knees: %zu checks, "
      "%zu flips, smallest forward offset %.4f m; bone length error max %.3g; joint moves "
      "between frames over the walker's scale: max %.4f m (%s of walker %zu at frame %zu, %s), "
      "mean %.4f m, %zu over 5 cm "
      "(%zu of them in frames not flagged), the animated pose's max %.4f m; %zu plants: ankle "
      "slide max %.6f m [%s]; "
      "pelvis drop: %zu checked (max error %.3g m), %zu speed-limited, %zu mismatches; planted "
      "soles over a step edge: %zu [%s]\n",
      solver, m.frames, m.planted, m.planted_max, m.planted_sum / static_cast<double>(m.planted),
      m.planted_where.c_str(), m.tilt_checked, m.tilt_max, m.worst_tilt_ground,
      m.worst_tilt_animated, m.tilt_sum / static_cast<double>(m.tilt_checked), m.below_max,
      m.below_where.c_str(), m.knee_checks, m.knee_flips, m.knee_min, m.bone_max, m.move_max,
      rig.joint_names[m.move_joint].c_str(), m.move_walker, m.move_frame, m.move_where.c_str(),
      m.move_sum / static_cast<double>(m.move_count), m.moves_over_5cm, m.unflagged_moves_over_5cm,
      m.animated_move_max, m.plants, m.slide_max, m.slide_where.c_str(), m.pelvis_checked,
      m.pelvis_max, m.pelvis_limited, m.pelvis_mismatches, m.over_edge, m.over_edge_where.c_str());
  const Posture& p = m.posture;
  const auto range = [](const Range& r) {
    char text[96];
    std::snprintf(text, sizeof text, "%.1f-%.1f (mean %.1f, %zu)", r.min, r.max, r.Mean(), r.count);
    return std::string(text);
  };
  std::printf(
      "posture (%s): knee flexion, degrees: mid-stance %s, swing peak %s, at contact climbing a "
      "step %s, descending %s; hip-ankle over leg length at mid-stance %.3f-%.3f (mean %.3f)\n",
      solver, range(p.mid_stance_knee).c_str(), range(p.swing_peak_knee).c_str(),
      range(p.climb_contact_knee).c_str(), range(p.descent_contact_knee).c_str(),
      p.mid_stance_extension.min, p.mid_stance_extension.max, p.mid_stance_extension.Mean());
}

// The criteria; `max_move` is the largest joint move per frame allowed (or 5 mm more than
// the animated pose's largest), `least` the fewest planted feet and pelvis drops measured.
void RequireMotion(const Motion& m, double max_move, std::size_t least = 1000) {
  CHECK(m.planted > least);
  CHECK(m.tilt_checked > least);
  CHECK(m.planted_max <= 1e-3);
  CHECK(m.tilt_max <= 2.0);
  CHECK(m.below_max <= 1e-3);
  CHECK(m.knee_flips == 0);
  CHECK(m.bone_max <= 1e-4);
  CHECK(m.move_max <= std::max(max_move, m.animated_move_max + 0.005));
  CHECK(m.slide_max <= 0.01);
  CHECK(m.pelvis_checked > least);
  CHECK(m.pelvis_mismatches == 0);
}

}  // namespace

// `solver` built for `rig` (and set to `t`). With `clip`, the walkers play it
// (AnimateClipCrowd) instead of the walk, `frames` frames.
Walk WalkOver(const Rig& rig, vk::HumanoidSolver& solver, const Terrain& t, float min_speed,
              float max_speed, std::uint32_t count, const Clip* clip, int frames) {
  CrowdDesc crowd;
  crowd.count = count;
  crowd.seed = 2026;
  crowd.area_min = {0.5f, -1.0f};
  crowd.area_max = {1.5f, 1.0f};
  crowd.min_speed = min_speed;
  crowd.max_speed = max_speed;
  crowd.max_heading = 0.05f;  // 10 s at <= 1.04 m/s: at most 0.52 m sideways, on the terrain
  const std::vector<Walker> walkers = MakeCrowd(crowd);
  Side cpu(rig, walkers.size()), gpu(rig, walkers.size());
  std::vector<JointPose> cpu_previous, gpu_previous;
  Animation a;
  Walk walk;
  std::vector<glm::vec3> roots(walkers.size());
  for (int frame = 0; frame < frames; ++frame) {
    const float time = static_cast<float>(frame) * kDt, dt = frame == 0 ? 0.0f : kDt;
    if (clip)
      AnimateClipCrowd(rig, *clip, t, walkers, time, dt, a.humanoids, a.locals, a.targets);
    else
      AnimateCrowd(rig, t, walkers, time, dt, a.humanoids, a.locals, a.targets);
    SolveCpu(rig, t, a, cpu);
    SolveVk(solver, rig, t, a, gpu);
    Measure(rig, t, a, cpu, cpu_previous, frame > 0, cpu.states, static_cast<std::size_t>(frame),
            clip != nullptr, walk.cpu);
    Measure(rig, t, a, gpu, gpu_previous, frame > 0, gpu.states, static_cast<std::size_t>(frame),
            clip != nullptr, walk.gpu);
    for (const HumanoidStatus& s : cpu.statuses) {
      walk.flagged += s.flags != 0;
      for (std::uint32_t bit = 0; bit < 8; ++bit) walk.flag_counts[bit] += (s.flags >> bit) & 1u;
    }
    walk.mismatched += HumanoidsDiffering(rig, cpu.View(), gpu.View(), walkers.size());
    for (std::size_t h = 0; h < a.humanoids.size(); ++h) {
      const glm::vec3 root = a.humanoids[h].root_position_ws;
      walk.furthest = std::max(walk.furthest, root.x);
      if (frame > 0)
        walk.fastest = std::max(
            walk.fastest, glm::length(glm::vec2(root.x - roots[h].x, root.z - roots[h].z)) / kDt);
      roots[h] = root;
    }
    cpu_previous = cpu.poses;
    gpu_previous = gpu.poses;
    cpu.FeedBack();
    gpu.FeedBack();
  }
  std::printf(
      "motion: %zu walkers at %.2f-%.2f m/s, furthest root x %.2f m, fastest root %.3f m/s, %zu "
      "flagged humanoid frames (off terrain %zu, step too high %zu, foot off ground %zu, foot "
      "unreached %zu), %zu humanoid-frames differing between the solvers\n",
      walkers.size(), static_cast<double>(min_speed), static_cast<double>(max_speed),
      static_cast<double>(walk.furthest), static_cast<double>(walk.fastest), walk.flagged,
      walk.flag_counts[1], walk.flag_counts[2], walk.flag_counts[3], walk.flag_counts[4],
      walk.mismatched);
  ReportMotion("CPU reference", rig, walk.cpu);
  ReportMotion(SharedHumanoidContext().device().name.c_str(), rig, walk.gpu);
  return walk;
}

// On the shared solver of the default rig (SharedDefaultSolver): one kernel for every walk.
Walk WalkOver(const Terrain& t, float min_speed, float max_speed) {
  return WalkOver(DefaultHumanoidRig(), SharedDefaultSolver(t), t, min_speed, max_speed,
                  static_cast<std::uint32_t>(test::Scaled(64)));
}

namespace {

constexpr float kRampTangent = 0.83909963f;  // tan 40 degrees, inside the ankle's 45

float RampsHeight(float x) {
  const float top = 1.2f * kRampTangent;
  if (x < 1.0f) return 0.0f;
  if (x < 2.2f) return (x - 1.0f) * kRampTangent;
  if (x < 3.2f) return top;
  if (x < 4.4f) return (4.4f - x) * kRampTangent;
  return 0.0f;
}

float NarrowStairsHeight(float x) {
  constexpr float kRises[12] = {0.06f, 0.09f, 0.07f, 0.10f, 0.08f, 0.06f,
                                0.10f, 0.09f, 0.07f, 0.08f, 0.10f, 0.06f};
  const auto climbed = [&](float u) {  // height after u metres of stairs
    float h = 0.0f;
    for (int k = 0; k < 12 && u >= 0.1f * static_cast<float>(k); ++k) h += kRises[k];
    return h;
  };
  if (x < 1.0f) return 0.0f;
  if (x < 2.2f) return climbed(x - 1.0f);
  if (x < 3.2f) return climbed(1.2f);
  if (x < 4.3f) return climbed(4.3f - x);
  return 0.0f;
}

}  // namespace

Terrain RampsTerrain() { return ProfileTerrain(14.0f, 4.0f, 0.01f, RampsHeight); }

Terrain NarrowStairsTerrain() { return ProfileTerrain(14.0f, 4.0f, 0.01f, NarrowStairsHeight); }

Terrain RollingHills() {
  Terrain t = PlaneTerrain(24.0f, 4.0f, 0.02f);
  const float k = 2.0f * std::numbers::pi_v<float> * t.cell;
  for (std::uint32_t z = 0; z < t.samples_z; ++z)
    for (std::uint32_t x = 0; x < t.samples_x; ++x)
      t.heights[z * t.samples_x + x] = 0.12f * std::sin(k * static_cast<float>(x) / 3.0f) +
                                       0.08f * std::sin(k * static_cast<float>(z) / 2.4f);
  return t;
}

// The criteria on both solvers' figures of a walk, and their outputs the same bits on lavapipe.
void RequireMotion(const Walk& walk, double max_move, std::size_t least) {
  if (SharedHumanoidContext().is_lavapipe()) CHECK(walk.mismatched == 0);
  {
    INFO("CPU reference");
    RequireMotion(walk.cpu, max_move, least);
  }
  {
    INFO("kernel on " << SharedHumanoidContext().device().name);
    RequireMotion(walk.gpu, max_move, least);
  }
}

TestCharacter ReadTestCharacter(const std::string& name, const Terrain& t) {
  SharedHumanoidContext();  // constructed first, destroyed after the solvers
  static std::map<std::string, std::pair<Character, std::unique_ptr<vk::HumanoidSolver>>> shared;
  auto& [character, solver] = shared[name];
  if (!solver) {
    const std::filesystem::path dir = CROWDIK_CHARACTER_DIR;
    const Error read =
        ReadGltfCharacter(dir / (name + ".gltf"), dir / (name + ".roles.json"), character);
    INFO(read.message);
    REQUIRE_FALSE(read);
    const Error created =
        vk::HumanoidSolver::Create(SharedHumanoidContext(), character.rig, t, {}, solver);
    INFO(created.message);
    REQUIRE(solver);
  }
  REQUIRE_FALSE(solver->SetTerrain(t));
  return {character, solver.get()};
}

}  // namespace crowdik::test
