// The walking pictures of `crowdik crowd`: one walker at several frames overlaid.
#include "figure_scene.h"
#include "figures.h"

namespace crowdik::figures {

// Walker `who` of `frames` at `shown` frames overlaid, older ones lighter, over the terrain's
// cut along its path, each labelled with its time.
Error WalkPicture(const std::string& path, const Scene& scene, const std::vector<Frame>& frames,
                  std::size_t who, const std::vector<std::uint32_t>& shown,
                  const std::string& title, int width, int height) {
  Bounds b;
  for (std::uint32_t f : shown)
    for (const JointPose& p : scene.Pose(frames[f], who)) b.Add(p.position_ws.x, p.position_ws.y);
  b.Add(b.u_min, b.y_min - 0.15);  // some ground under the lowest foot
  const View v = Fit(b, 0.25, 0, 1.0, 20.0, 70.0, width - 40.0, height - 110.0);
  Canvas canvas(width, height);
  cairo_t* cr = canvas.cr();
  GroundAcross(cr, v, scene, frames[0].humanoids[who].root_position_ws);
  for (std::size_t k = 0; k < shown.size(); ++k) {
    const double age =
        shown.size() > 1 ? static_cast<double>(k) / static_cast<double>(shown.size() - 1) : 1.0;
    const Colour c = FrameColour(age);
    const std::span<const JointPose> pose = scene.Pose(frames[shown[k]], who);
    Skeleton(cr, v, scene.rig, pose, c, 1.0, 3.0, true);
    Soles(cr, v, scene.rig, pose, frames[shown[k]].humanoids[who].scale, c, true);
    const int head = scene.rig.JointIndex("head");
    const Px top = v(pose[static_cast<std::size_t>(std::max(head, 0))].position_ws);
    Label(cr, {top.x, top.y - 14.0}, Format("%.2f s", static_cast<double>(shown[k]) / kFps), 12.0,
          Mix(kInk, c, 0.5), 0.5);
  }
  Title(cr, title,
        "side view, x to the right, y up; " + std::to_string(shown.size()) +
            " frames of one walk at 60 fps, green to purple the latest; the far (left) limbs "
            "lighter; "
            "thin lines: the soles. Solved by the Vulkan kernel, bit for bit the CPU reference's.");
  return canvas.Save(path);
}

Error StairsPicture(const std::string& path, const Scene& scene, const std::vector<Frame>& frames) {
  std::vector<std::uint32_t> shown;
  for (std::uint32_t k = 0; k < 8; ++k) shown.push_back(51 + 18 * k);  // 0.85 s to 2.95 s
  return WalkPicture(path, scene, frames, 0, shown, "Walking up the stairs of the course", 1400,
                     900);
}

Error SlopePicture(const std::string& path, const Scene& scene, const std::vector<Frame>& frames) {
  std::vector<std::uint32_t> shown;
  for (std::uint32_t k = 0; k < 8; ++k) shown.push_back(30 + 60 * k);  // 0.5 s to 7.5 s
  return WalkPicture(path, scene, frames, 1, shown,
                     "Walking the course's slopes: 12 degrees down, flat, 10 degrees up", 1600,
                     700);
}

}  // namespace crowdik::figures
