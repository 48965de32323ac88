// The folded-leg picture of `crowdik crowd`: a foot on a box too high for a straight leg.
#include "figure_scene.h"
#include "figures.h"

namespace crowdik::figures {

// The box of the folded-leg scene, under the left foot of a humanoid standing at x = 1 (its left
// side is -z, heading along +x).
constexpr float kBoxHeight = 0.40f;
constexpr glm::vec3 kBoxMin{0.80f, 0.0f, -0.35f}, kBoxMax{1.30f, kBoxHeight, -0.04f};

// A flat terrain with the box on it.
Terrain BoxTerrain() {
  Terrain t = PlaneTerrain(3.0f, 2.0f, 0.01f);
  for (std::uint32_t z = 0; z < t.samples_z; ++z)
    for (std::uint32_t x = 0; x < t.samples_x; ++x) {
      const float wx = t.origin_ws.x + static_cast<float>(x) * t.cell;
      const float wz = t.origin_ws.z + static_cast<float>(z) * t.cell;
      if (wx >= kBoxMin.x && wx <= kBoxMax.x && wz >= kBoxMin.z && wz <= kBoxMax.z)
        t.heights[std::size_t{z} * t.samples_x + x] = kBoxHeight;
    }
  return t;
}

// The humanoid of the folded-leg scene, solved: its frame, the animated pose the solvers start
// from, and its leg chains.
struct Standing {
  Frame frame;
  std::vector<JointPose> animated;
  std::size_t left = 0, right = 0;  // the chains leg_l and leg_r
};

// Standing: the walk at the left leg's mid-stance (its cycle 0.25), the right foot set down
// beside it instead of swinging. Returns an error message, empty on success.
Error Stand(Scene& scene, Standing& standing) {
  const Rig& rig = scene.rig;
  Walker w = Stroller(1.0f, 0.0f);
  w.phase = 0.25f;
  Frame& frame = standing.frame;
  AnimateCrowd(rig, scene.terrain, {w}, 0.0f, 0.0f, frame.humanoids, frame.locals, frame.targets);
  const int left = rig.ChainIndex("leg_l"), right = rig.ChainIndex("leg_r");
  if (left < 0 || right < 0)
    return {ErrorCode::kInvalidInput, "the default rig has no leg_l and leg_r chains"};
  standing.left = static_cast<std::size_t>(left);
  standing.right = static_cast<std::size_t>(right);
  HumanoidTarget& right_target = frame.targets[standing.right];
  right_target.position_ws = frame.targets[standing.left].position_ws;
  right_target.position_ws.z = -right_target.position_ws.z;
  frame.states.assign(1, GroundState{});
  if (Error e = scene.Solve(frame)) return e;
  standing.animated.resize(rig.joints.size());
  ForwardKinematics(rig, frame.humanoids[0], std::span(frame.locals).first(rig.joints.size()),
                    standing.animated);
  return {};
}

// One of the two panels: a view along `axis` (`sign` -1: mirrored), `left` pixels from the
// canvas's edge, `width` wide.
struct FoldedPanel {
  int axis;
  double sign, left;
  const char* name;
};

void DrawFoldedPanel(cairo_t* cr, const Scene& scene, const Standing& standing,
                     const FoldedPanel& p, double width, int height) {
  const Rig& rig = scene.rig;
  const std::span<const JointPose> pose = scene.Pose(standing.frame, 0);
  const std::vector<JointPose>& animated = standing.animated;
  Bounds b;
  for (std::size_t j = 0; j < pose.size(); ++j) {
    b.Add(p.sign * pose[j].position_ws[p.axis], pose[j].position_ws.y);
    b.Add(p.sign * animated[j].position_ws[p.axis], animated[j].position_ws.y);
  }
  b.Add(b.u_min, -0.1);
  const View v = Fit(b, 0.2, p.axis, p.sign, p.left, 100.0, width, height - 170.0);
  const glm::vec3 left_foot = standing.frame.targets[standing.left].position_ws;
  const glm::vec3 right_foot = standing.frame.targets[standing.right].position_ws;
  // The side view: the cut through the left foot (the box) behind, lighter, and the one
  // through the right foot in front. The front view: the cut through both feet.
  if (p.axis == 0) GroundAcross(cr, v, scene, left_foot, 0.45);
  GroundAcross(cr, v, scene, p.axis == 0 ? right_foot : left_foot);
  const Px corner = v(glm::vec3(kBoxMax.x, kBoxHeight, kBoxMin.z));  // top right in both views
  Label(cr, {corner.x + 8.0, corner.y - 6.0}, Format("box %.2f m", kBoxHeight), 13.0, kGroundEdge);
  Label(cr, {p.left + 10.0, 95.0}, p.name, 15.0);
  Dashed(cr, true);
  Skeleton(cr, v, rig, animated, kAnimated, 1.0, 2.0, p.axis == 0);
  Dashed(cr, false);
  Skeleton(cr, v, rig, pose, kBody, 1.0, 3.5, p.axis == 0);
  const RigChain& leg = rig.chains[standing.left];
  const Px knee = v(pose[leg.joint[1]].position_ws);
  Label(cr, {knee.x + 12.0, knee.y + 4.0}, "left knee", 13.0, kBody);
}

Error FoldedLegPicture(const std::string& path, vk::HumanoidSolver& solver, PictureReport& report) {
  Scene scene(BoxTerrain(), solver, report);
  Standing standing;
  if (Error e = Stand(scene, standing)) return e;
  const int width = 1400, height = 900;
  Canvas canvas(width, height);
  cairo_t* cr = canvas.cr();
  // Two panels: the side view (x right) and the front view (looking along -x: -z right).
  const double panel = (width - 60.0) / 2.0;
  for (const FoldedPanel& p :
       {FoldedPanel{0, 1.0, 20.0, "side view: the knee folds forward"},
        FoldedPanel{2, -1.0, 40.0 + panel, "front view: the left foot on the box"}})
    DrawFoldedPanel(cr, scene, standing, p, panel, height);
  const std::uint32_t flags = standing.frame.statuses[0].flags;
  Title(cr, "A foot on a platform too high for a straight leg",
        Format("box %.2f m under the left foot", kBoxHeight) +
            "; the leg chain folds toward its chain direction (pole: knee forward); dashed: the "
            "animated input; humanoid flags: " +
            (flags == 0 ? std::string("none") : std::to_string(flags)) +
            ". Solved by the Vulkan kernel.");
  return canvas.Save(path);
}

}  // namespace crowdik::figures
