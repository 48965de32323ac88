// `crowdik inspect FILE.glb|.gltf`: what crowdik makes of a glTF character on its own
// (crowdik/role_map.h): its skins, the joint tree with the names a role map uses, its height
// and leg length at the rest pose in the file's units and in metres, its facing, its units,
// its animations (duration, keys, root travel per loop, in place or not) and the role map
// crowdik infers, as plain text for a person or JSON for a script; `--roles-out FILE` writes
// that role map, which `crowdik run` and LoadGltfCharacter take unchanged.
#pragma once

#include <crowdik/role_map.h>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>

namespace crowdik {

struct InspectOptions {
  std::string file;        // the glTF file
  std::uint32_t skin = 0;  // which of its skins
  bool json = false;       // JSON on stdout instead of text
  std::string roles_out;   // where the inferred role map is written, when set
};

CLI::App* AddInspectCommand(CLI::App& app, InspectOptions& options);

// Prints the inspection of options.file (and writes the role map). Returns 0, or 1 with the
// error's sentence on stderr.
int RunInspect(const InspectOptions& options);

// The inspection as a person reads it: one fact a line, the joint tree indented, the role map
// last. Names from the file are printed with control characters as '?'.
std::string InspectionText(const GltfInspection& inspection, const std::string& file);

// The inspection as JSON: skins, skin, joints [{name, node, parent}], units, height and
// leg_length {file_units, metres}, height_from, forward, rest_pose, pose_gap, animations
// [{name, index, duration, keys, root_travel, in_place}], chains (lines), notes, roles (the
// role-map document).
nlohmann::json InspectionJson(const GltfInspection& inspection);

}  // namespace crowdik
