// The crowd viewer page (tools/viewer), embedded in crowdik at build time, written beside a .glb
// by `crowdik crowd --viewer`.
#pragma once

#include <crowdik/error.h>

#include <string>

namespace crowdik {

// Writes <glb without .glb>.html and viewer.js beside `glb`, the page set to load that file;
// each whole or not at all. kIo naming the file and the reason when one cannot be written;
// kUnsupported from a crowdik built without the viewer (npm had not installed its packages).
Error WriteViewerPage(const std::string& glb);

}  // namespace crowdik
