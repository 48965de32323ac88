// The four pictures of `crowdik crowd` (crowd_pictures.h), one file each. Each returns a
// solver's error or kIo naming a file that cannot be written.
#pragma once

#include "figure_scene.h"

#include <cstdint>
#include <string>
#include <vector>

namespace crowdik::figures {

Error StairsPicture(const std::string& path, const Scene& scene, const std::vector<Frame>& frames);
Error SlopePicture(const std::string& path, const Scene& scene, const std::vector<Frame>& frames);
Error FootPicture(const std::string& path, const Scene& scene, const std::vector<Frame>& frames);
Error FoldedLegPicture(const std::string& path, vk::HumanoidSolver& solver, PictureReport& report);

}  // namespace crowdik::figures
