// The scenes of the pictures of `crowdik crowd` (crowd_pictures.h): walkers solved frame after
// frame by the Vulkan kernel and checked against the CPU reference, and how a scene's terrain
// and skeletons are drawn.
#pragma once

#include "crowd_pictures.h"
#include "figure_canvas.h"

#include <crowdik/compare.h>
#include <crowdik/crowd.h>
#include <crowdik/humanoid_solver.h>
#include <crowdik/vk.h>

#include <span>
#include <string>
#include <vector>

namespace crowdik::figures {

constexpr float kFps = 60.0f;

// One frame of a scene: its input and the kernel's output.
struct Frame {
  std::vector<Humanoid> humanoids;
  std::vector<glm::quat> locals;
  std::vector<HumanoidTarget> targets;
  std::vector<GroundState> states;
  std::vector<JointPose> poses;
  std::vector<ChainStatus> chain_statuses;
  std::vector<HumanoidStatus> statuses;
};

// The default rig fitted to a terrain, and the solver whose agreement with the CPU is counted.
struct Scene {
  Rig rig;
  Terrain terrain;
  vk::HumanoidSolver& solver;
  PictureReport& report;
  bool on_terrain = false;  // the solver has this scene's terrain

  Scene(Terrain t, vk::HumanoidSolver& s, PictureReport& r)
      : rig(DefaultHumanoidRig()), terrain(std::move(t)), solver(s), report(r) {}

  std::span<const JointPose> Pose(const Frame& f, std::size_t humanoid) const {
    return std::span(f.poses).subspan(humanoid * rig.joints.size(), rig.joints.size());
  }
  std::span<const HumanoidTarget> Targets(const Frame& f, std::size_t humanoid) const {
    return std::span(f.targets).subspan(humanoid * rig.chains.size(), rig.chains.size());
  }

  // Solves the frame's input on the kernel into its outputs, and on the CPU reference, and
  // counts the humanoids whose outputs differ in any bit.
  Error Solve(Frame& f) {
    const std::size_t n = f.humanoids.size(), joints = rig.joints.size(),
                      chains = rig.chains.size();
    f.poses.resize(n * joints);
    f.chain_statuses.resize(n * chains);
    f.statuses.resize(n);
    const HumanoidBatch batch{&rig, &terrain, f.humanoids, f.locals, f.targets, f.states};
    // The scenes share the solver, one scene after the other: each gives it its terrain at its
    // first solve (the course's grid has 640,000 heights: not copied every frame).
    if (!on_terrain)
      if (Error e = solver.SetTerrain(terrain)) return e;
    on_terrain = true;
    if (Error e = solver.Solve(batch, {f.poses, f.chain_statuses, f.statuses})) return e;
    std::vector<JointPose> poses(f.poses.size());
    std::vector<ChainStatus> chain_statuses(f.chain_statuses.size());
    std::vector<HumanoidStatus> statuses(n);
    const HumanoidOutput cpu{poses, chain_statuses, statuses};
    if (Error e = cpu::SolveHumanoids(batch, cpu)) return e;
    report.humanoid_frames += n;
    report.mismatches += HumanoidsDiffering(rig, cpu, {f.poses, f.chain_statuses, f.statuses}, n);
    return {};
  }
};

// `count` frames of the walkers at 60 fps from time 0, each solved from the previous one's
// ground state.
inline Error Walk(Scene& scene, const std::vector<Walker>& walkers, std::uint32_t count,
                  std::vector<Frame>& frames) {
  frames.assign(count, Frame{});
  for (std::uint32_t f = 0; f < count; ++f) {
    Frame& frame = frames[f];
    AnimateCrowd(scene.rig, scene.terrain, walkers, static_cast<float>(f) / kFps,
                 f == 0 ? 0.0f : 1.0f / kFps, frame.humanoids, frame.locals, frame.targets);
    frame.states.assign(walkers.size(), GroundState{});
    if (f > 0)
      for (std::size_t i = 0; i < walkers.size(); ++i)
        frame.states[i] = frames[f - 1].statuses[i].state;
    if (Error e = scene.Solve(frame)) return e;
  }
  return {};
}

// A walker of average build and pace along +x from (x, z).
inline Walker Stroller(float x, float z) {
  Walker w;
  w.start_xz = glm::vec2(x, z);
  w.speed = 1.0f;
  w.stride = 1.25f;  // MakeCrowd's: speed times its 1.25 s cycle
  w.step_height = 0.12f;
  return w;
}

// The terrain's cut along the segment from `from` to `to` (world xz, y ignored), filled down to
// `bottom_y`: exact, as heights are bilinear between the samples a cell apart.
inline void Ground(cairo_t* cr, const View& v, const Scene& scene, glm::vec3 from, glm::vec3 to,
                   float bottom_y, double fade = 0.0) {
  const float length = glm::length(glm::vec2(to.x - from.x, to.z - from.z));
  const int steps = std::max(static_cast<int>(std::ceil(length / (0.5f * scene.terrain.cell))), 1);
  auto point = [&](int k) {
    const glm::vec3 p = from + (to - from) * (static_cast<float>(k) / static_cast<float>(steps));
    bool outside = false;
    return glm::vec3(p.x, TerrainHeight(scene.terrain, p.x, p.z, outside), p.z);
  };
  const Px start = v(glm::vec3(from.x, bottom_y, from.z));
  cairo_move_to(cr, start.x, start.y);
  for (int k = 0; k <= steps; ++k) {
    const Px at = v(point(k));
    cairo_line_to(cr, at.x, at.y);
  }
  const Px end = v(glm::vec3(to.x, bottom_y, to.z));
  cairo_line_to(cr, end.x, end.y);
  cairo_close_path(cr);
  SetColour(cr, Mix(kGround, Colour{1, 1, 1}, fade));
  cairo_fill_preserve(cr);
  SetColour(cr, Mix(kGroundEdge, Colour{1, 1, 1}, fade));
  cairo_set_line_width(cr, 1.5);
  cairo_stroke(cr);
}

// The terrain's cut through `through` along the view's horizontal axis, across the view's
// rectangle and down to its bottom edge; `fade` toward white (0: none) for a cut behind another.
inline void GroundAcross(cairo_t* cr, const View& v, const Scene& scene, glm::vec3 through,
                         double fade = 0.0) {
  glm::vec3 from = through, to = through;
  from[v.axis] = static_cast<float>(v.sign * v.UAt(v.left));
  to[v.axis] = static_cast<float>(v.sign * v.UAt(v.left + v.width));
  cairo_save(cr);
  cairo_rectangle(cr, v.left, v.bottom - v.height, v.width, v.height);
  cairo_clip(cr);
  Ground(cr, v, scene, from, to, static_cast<float>(v.y0), fade);
  cairo_restore(cr);
}

inline bool FarSide(const Rig& rig, std::size_t joint) {
  const std::string& name = rig.joint_names[joint];
  return name.size() > 2 && name.compare(name.size() - 2, 2, "_l") == 0;
}

// Bones as lines from each joint to its parent, joints as dots. With `side_view` the left
// side, behind, is drawn lighter.
inline void Skeleton(cairo_t* cr, const View& v, const Rig& rig, std::span<const JointPose> pose,
                     Colour c, double alpha, double width, bool side_view) {
  for (int pass = 0; pass < 2; ++pass)  // the far side first, under the near side
    for (std::size_t j = 1; j < rig.joints.size(); ++j) {
      const bool far = side_view && FarSide(rig, j);
      if (far != (pass == 0)) continue;
      const Colour shade = far ? Mix(c, Colour{1, 1, 1}, 0.45) : c;
      Line(cr, v, pose[rig.joints[j].parent].position_ws, pose[j].position_ws, shade, width, alpha);
      Dot(cr, v, pose[j].position_ws, width * 1.1, shade, alpha);
    }
  Dot(cr, v, pose[0].position_ws, width * 1.4, c, alpha);
}

// A leg's sole points (heel, toe) in world space from its solved ankle.
struct Sole {
  glm::vec3 heel, toe;
};
inline Sole SoleOf(const Rig& rig, std::uint32_t leg, std::span<const JointPose> pose,
                   float scale) {
  const RigChain& chain = rig.chains[leg];
  const JointPose& ankle = pose[chain.joint[chain.effector]];
  return {ankle.position_ws + ankle.rotation_ws * (chain.heel_ls * scale),
          ankle.position_ws + ankle.rotation_ws * (chain.toe_ls * scale)};
}

// The soles of the legs (heel to toe, the points grounding keeps on the ground), thin.
inline void Soles(cairo_t* cr, const View& v, const Rig& rig, std::span<const JointPose> pose,
                  float scale, Colour c, bool side_view) {
  for (std::uint32_t leg = 0; leg < rig.info.leg_count; ++leg) {
    const RigChain& chain = rig.chains[leg];
    const bool far = side_view && FarSide(rig, chain.joint[chain.effector]);
    const Sole sole = SoleOf(rig, leg, pose, scale);
    Line(cr, v, sole.heel, sole.toe, far ? Mix(c, Colour{1, 1, 1}, 0.45) : c, 1.5);
  }
}

inline float GroundAt(const Scene& scene, glm::vec3 p) {
  bool outside = false;
  return TerrainHeight(scene.terrain, p.x, p.z, outside);
}

}  // namespace crowdik::figures
