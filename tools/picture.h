// The `crowdik picture` subcommand.
#pragma once

#include <crowdik/error.h>

#include <string>

namespace crowdik {

// Writes an SVG of a few chains solved by the CPU reference to `path`: the solver's error, or
// kIo naming the file and the reason when it cannot be written.
Error WritePicture(const std::string& path);

}  // namespace crowdik
