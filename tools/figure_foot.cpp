// The foot picture of `crowdik crowd`: a planted foot at a step edge, its sole and the ground
// normal grounding used.
#include "figure_scene.h"
#include "figures.h"

#include <algorithm>
#include <limits>

namespace crowdik::figures {

// The frame and leg of walker 0 (the stairs walker) whose planted foot best shows a step edge:
// in contact with its tread, with a riser (a change of over 5 cm) within 6 cm beyond its toe or
// behind its heel; the middle of the longest such run of frames. Returns false when no frame
// qualifies.
bool FindFootOnEdge(const Scene& scene, const std::vector<Frame>& frames, std::uint32_t& frame,
                    std::uint32_t& leg) {
  std::uint32_t best_length = 0;
  for (std::uint32_t l = 0; l < scene.rig.info.leg_count; ++l) {
    std::uint32_t run = 0;
    for (std::uint32_t f = 0; f <= frames.size(); ++f) {
      bool on_edge = false;
      if (f < frames.size()) {
        const float scale = frames[f].humanoids[0].scale;
        const Sole sole = SoleOf(scene.rig, l, scene.Pose(frames[f], 0), scale);
        const float heel_ground = GroundAt(scene, sole.heel),
                    toe_ground = GroundAt(scene, sole.toe);
        const float clearance = std::min(sole.heel.y - heel_ground, sole.toe.y - toe_ground);
        glm::vec3 forward = sole.toe - sole.heel;
        forward.y = 0.0f;
        forward = glm::normalize(forward) * 0.06f;
        const bool riser = std::abs(GroundAt(scene, sole.toe + forward) - toe_ground) > 0.05f ||
                           std::abs(GroundAt(scene, sole.heel - forward) - heel_ground) > 0.05f;
        on_edge = std::abs(clearance) < 0.003f && riser;
      }
      if (on_edge) {
        ++run;
      } else {
        if (run > best_length) {
          best_length = run;
          frame = f - 1 - run / 2;
          leg = l;
        }
        run = 0;
      }
    }
  }
  return best_length > 0;
}

// What the foot picture shows of one frame's leg: its lowest joints, its sole, the animation's
// ankle target, the ground normal grounding used and the step edge.
struct FootOnEdge {
  glm::vec3 thigh_end, knee, ankle, toe_joint;  // thigh_end: 10 cm up the thigh from the knee
  Sole sole;
  glm::vec3 target;        // the animation's ankle target
  glm::vec3 ground_point;  // the ground under the target
  glm::vec3 normal;        // the ground normal the sole took (grounding's, from the output)
  bool clamped;            // whether it lies at max_ankle_angle
  glm::vec3 edge;          // where the higher tread begins
};

// The ground normal grounding gave the sole: the solver's own, from the frame's ground state
// (GroundState::foot_tilt_x and _z, with y making it a unit vector), and whether it lies at
// max_ankle_angle (within 1e-5 of its cosine).
glm::vec3 GroundingNormal(const Scene& scene, const Frame& frame, std::uint32_t leg,
                          bool& clamped) {
  const GroundState& state = frame.statuses[0].state;
  const float x = state.foot_tilt_x[leg], z = state.foot_tilt_z[leg];
  const glm::vec3 normal(x, std::sqrt(std::max(1.0f - x * x - z * z, 0.0f)), z);
  clamped = normal.y <= scene.rig.info.max_ankle_cos + 1e-5f;
  return normal;
}

// The step edge: the first point, going from the sole end over the lower tread toward the
// other, where the ground reaches the higher tread (a millimetre at a time).
glm::vec3 StepEdge(const Scene& scene, const Sole& sole) {
  const bool heel_low = GroundAt(scene, sole.heel) < GroundAt(scene, sole.toe);
  const glm::vec3 low_end = heel_low ? sole.heel : sole.toe,
                  high_end = heel_low ? sole.toe : sole.heel;
  const float high = GroundAt(scene, high_end);
  const int steps = static_cast<int>(std::ceil(glm::length(high_end - low_end) * 1000.0f));
  for (int k = 0; k <= steps; ++k) {
    const glm::vec3 p =
        glm::mix(low_end, high_end, static_cast<float>(k) / static_cast<float>(steps));
    if (GroundAt(scene, p) >= high - 1e-4f) return glm::vec3(p.x, high, p.z);
  }
  return high_end;
}

FootOnEdge FootOf(const Scene& scene, const Frame& frame, std::uint32_t leg) {
  const RigChain& chain = scene.rig.chains[leg];
  const std::span<const JointPose> pose = scene.Pose(frame, 0);
  FootOnEdge foot{};
  foot.knee = pose[chain.joint[1]].position_ws;
  foot.ankle = pose[chain.joint[chain.effector]].position_ws;
  foot.toe_joint = pose[chain.joint[chain.effector + 1]].position_ws;
  foot.thigh_end = foot.knee + glm::normalize(pose[chain.joint[0]].position_ws - foot.knee) * 0.1f;
  foot.sole = SoleOf(scene.rig, leg, pose, frame.humanoids[0].scale);
  foot.target = scene.Targets(frame, 0)[leg].position_ws;
  foot.ground_point = glm::vec3(foot.target.x, GroundAt(scene, foot.target), foot.target.z);
  foot.normal = GroundingNormal(scene, frame, leg, foot.clamped);
  foot.edge = StepEdge(scene, foot.sole);
  return foot;
}

// The close-up's view: the foot, the lowest 10 cm of the thigh and the normal, with ground
// below them.
View FootView(const FootOnEdge& foot, int width, int height) {
  Bounds b;
  for (const glm::vec3 p :
       {foot.thigh_end, foot.knee, foot.ankle, foot.toe_joint, foot.sole.heel, foot.sole.toe,
        foot.target, foot.ground_point, foot.ground_point + foot.normal * 0.12f})
    b.Add(p.x, p.y);
  b.Add(b.u_min - 0.08, std::min(foot.sole.heel.y, foot.sole.toe.y) - 0.12);
  return Fit(b, 0.06, 0, 1.0, 20.0, 70.0, width - 40.0, height - 130.0);
}

void DrawFoot(cairo_t* cr, const View& v, const FootOnEdge& foot) {
  const Sole& sole = foot.sole;
  Line(cr, v, foot.thigh_end, foot.knee, kBody, 6.0);  // the thigh's lowest 10 cm
  Line(cr, v, foot.knee, foot.ankle, kBody, 6.0);
  Line(cr, v, foot.ankle, foot.toe_joint, kBody, 5.0);
  Dashed(cr, true);
  Line(cr, v, sole.heel, sole.toe, kSole, 2.5);
  Line(cr, v, foot.ankle, sole.heel, kSole, 1.5);
  Line(cr, v, foot.ankle, sole.toe, kSole, 1.5);
  Dashed(cr, false);
  for (const glm::vec3 p : {foot.knee, foot.ankle, foot.toe_joint}) Dot(cr, v, p, 6.0, kBody);
  Dot(cr, v, sole.heel, 6.0, kSole);
  Dot(cr, v, sole.toe, 6.0, kSole);
  Arrow(cr, v, foot.ground_point, foot.normal, 0.12f, kNormal, 3.0);
  Dot(cr, v, foot.ground_point, 4.0, kNormal);
  Cross(cr, v, foot.target, 7.0, kTarget);
}

void LabelFoot(cairo_t* cr, const View& v, const FootOnEdge& foot, const RigInfo& info) {
  auto label = [&](glm::vec3 p, double dx, double dy, const std::string& text, Colour c) {
    const Px at = v(p);
    Label(cr, {at.x + dx, at.y + dy}, text, 15.0, c, dx < 0.0 ? 1.0 : 0.0);
  };
  label(foot.thigh_end, 14.0, 5.0, "thigh", kBody);
  label(foot.knee, 14.0, 5.0, "knee", kBody);
  label(foot.edge, 10.0, 24.0, "step edge", kGroundEdge);
  label(0.5f * (foot.knee + foot.ankle), 14.0, 5.0, "shin (calf to ankle)", kBody);
  label(foot.ankle, -14.0, -8.0, "ankle", kBody);
  label(foot.toe_joint, 12.0, -10.0, "toe joint", kBody);
  label(foot.sole.heel, -12.0, 20.0, "heel", kSole);
  label(foot.sole.toe, 12.0, 20.0, "toe", kSole);
  const double max_ankle_degrees =
      std::atan2(info.max_ankle_sin, info.max_ankle_cos) * 180.0 / std::numbers::pi;
  label(foot.ground_point + foot.normal * 0.06f, -12.0, 5.0,
        foot.clamped
            ? Format("ground normal grounding used (at the %.0f deg limit)", max_ankle_degrees)
            : "ground normal grounding used",
        kNormal);
  label(foot.target, -12.0, 22.0, "animation's ankle target", kTarget);
}

Error FootPicture(const std::string& path, const Scene& scene, const std::vector<Frame>& frames) {
  std::uint32_t f = 0, leg = 0;
  if (!FindFootOnEdge(scene, frames, f, leg))
    return {ErrorCode::kInvalidInput, "no frame of the stairs walk has a foot on a step edge"};
  const FootOnEdge foot = FootOf(scene, frames[f], leg);
  const int width = 900, height = 1000;
  const View v = FootView(foot, width, height);
  Canvas canvas(width, height);
  cairo_t* cr = canvas.cr();
  GroundAcross(cr, v, scene, foot.target);
  DrawFoot(cr, v, foot);
  LabelFoot(cr, v, foot, scene.rig.info);

  const Px legend = {20.0, height - 40.0};
  Label(
      cr, legend,
      "Sole points: heel and toe, rotated with the ankle (dashed). Grounding lifts the ankle until "
      "neither is below the ground,",
      13.0);
  Label(cr, {legend.x, legend.y + 20.0},
        "and tilts it to the flattest ground under heel, ankle and toe; the walk plants feet on "
        "treads. "
        "One 1 cm cell makes a riser.",
        13.0);
  Title(cr,
        "A foot on a step edge (" + scene.rig.chain_names[leg] + ", " +
            Format("%.2f s", static_cast<double>(f) / kFps) + " into the stairs walk)",
        "side view, x to the right, y up; close-up, 1 m = " + Format("%.0f px", v.scale) +
            "; solved by the Vulkan kernel");
  return canvas.Save(path);
}

}  // namespace crowdik::figures
