// The `crowdik picture` subcommand.
#pragma once

#include <string>

namespace crowdik {

// Writes an SVG of a few chains solved by the CPU reference to `path`. Returns false when the
// file cannot be written.
bool WritePicture(const std::string& path);

}  // namespace crowdik
