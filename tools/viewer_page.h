// The crowd viewer page (tools/viewer), embedded in crowdik at build time, written beside a .glb
// by `crowdik crowd --viewer`.
#pragma once

#include <string>

namespace crowdik {

// Writes <glb without .glb>.html and viewer.js beside `glb`, the page set to load that file;
// each whole or not at all. Returns empty, or why not (among others: a crowdik built without
// the viewer, whose packages npm had not installed).
std::string WriteViewerPage(const std::string& glb);

}  // namespace crowdik
