// The four pictures of `crowdik crowd` (crowd_pictures.h), one file each. Each returns an error
// message (a solver error, a file that cannot be written), empty on success.
#pragma once

#include "figure_scene.h"

#include <cstdint>
#include <string>
#include <vector>

namespace crowdik::figures {

std::string StairsPicture(const std::string& path, const Scene& scene,
                          const std::vector<Frame>& frames);
std::string SlopePicture(const std::string& path, const Scene& scene,
                         const std::vector<Frame>& frames);
std::string FootPicture(const std::string& path, const Scene& scene,
                        const std::vector<Frame>& frames);
std::string FoldedLegPicture(const std::string& path, vk::HumanoidSolver& solver,
                             PictureReport& report);

}  // namespace crowdik::figures
