// The pictures of `crowdik crowd`, drawn with cairo's image surface and toy text API.
//
// Each scene is solved by the Vulkan kernel, frame after frame with the ground state fed back,
// and by the CPU reference on the same input; the pictures show the kernel's poses. Views are
// orthographic: side views put world x to the right and y up (the walkers head along +x, so
// their right side faces the viewer and the left side is drawn lighter, behind); the front
// view of the folded leg looks along -x, the humanoid's left on the picture's right.
#include "crowd_pictures.h"

#include "figures.h"

#include <filesystem>
#include <memory>

namespace crowdik {

using namespace figures;

Error WriteCrowdPictures(vk::Context& context, const std::string& out_dir, PictureReport& report) {
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec) return {ErrorCode::kIo, "cannot create " + out_dir + ": " + ec.message()};
  auto file = [&](const char* name) { return (std::filesystem::path(out_dir) / name).string(); };

  // The pictures' own solver, for the default rig: the scenes move it from terrain to terrain.
  std::unique_ptr<vk::HumanoidSolver> solver;
  const Terrain course_terrain = CourseTerrain();
  if (Error e =
          vk::HumanoidSolver::Create(context, DefaultHumanoidRig(), course_terrain, {}, solver))
    return e;
  // Two walkers on the course: one from before the stairs, one from the landing onto the slopes.
  Scene course(course_terrain, *solver, report);
  std::vector<Frame> frames;
  if (Error e = Walk(course, {Stroller(1.0f, 0.0f), Stroller(4.6f, 0.0f)}, 480, frames)) return e;
  for (const auto& [name, result] :
       {std::pair{"crowd_stairs.png", StairsPicture(file("crowd_stairs.png"), course, frames)},
        std::pair{"crowd_slope.png", SlopePicture(file("crowd_slope.png"), course, frames)},
        std::pair{"foot_step_edge.png", FootPicture(file("foot_step_edge.png"), course, frames)},
        std::pair{"folded_leg.png", FoldedLegPicture(file("folded_leg.png"), *solver, report)}}) {
    if (result) return result;
    report.files.push_back(file(name));
  }
  return {};
}

}  // namespace crowdik
