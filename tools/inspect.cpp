// `crowdik inspect` (inspect.h).
#include "inspect.h"

#include "terminal.h"

#include <crowdik/write_file.h>

#include <cstdio>

namespace crowdik {

namespace {

std::string Figure(double value, const char* format = "%.3f") {
  char text[64];
  std::snprintf(text, sizeof text, format, value);
  return text;
}

std::string AnimationName(const InspectedAnimation& a) {
  return a.name.empty() ? "animation " + std::to_string(a.index) +
                              " (unnamed: \"clip\": " + std::to_string(a.index) + ")"
                        : "'" + Printable(a.name) + "'";
}

}  // namespace

CLI::App* AddInspectCommand(CLI::App& app, InspectOptions& options) {
  CLI::App* command = app.add_subcommand(
      "inspect",
      "Inspect a glTF character (docs/CHARACTER_FORMAT.md): its skins, joints, size, facing, "
      "units, animations and the role map crowdik infers");
  command->add_option("file", options.file, "The glTF file (.glb or .gltf)")->required();
  command->add_option("--skin", options.skin, "Which of the file's skins");
  command->add_flag("--json", options.json, "JSON on stdout, for scripts");
  command->add_option("--roles-out", options.roles_out,
                      "Write the inferred role map to this file, to edit and name in a scene");
  return command;
}

std::string InspectionText(const GltfInspection& g, const std::string& file) {
  std::string out = Printable(file) + ": skin " + std::to_string(g.skin) + " of " +
                    std::to_string(g.skins) + ", " + std::to_string(g.joints.size()) + " joints\n";
  const double units = g.units > 0.0 ? g.units : 1.0;
  out += "units: " + Figure(units, "%g") + " m (the scale above the skeleton)\n";
  out += "height: " + Figure(g.height / units, "%.4g") + " units, " + Figure(g.height) +
         " m at the " + (g.bind_pose ? "bind" : "node") + " pose (from the " +
         (g.height_from_mesh ? "mesh" : "joints") + ")\n";
  out += "leg length: " + Figure(g.leg_length / units, "%.4g") + " units, " + Figure(g.leg_length) +
         " m (hip to ankle along the bones)\n";
  out += "facing: " + g.forward + "\n";
  if (g.bind_pose && !g.pose_gap_joint.empty())
    out += "node pose: " + Figure(g.pose_gap) + " m from the bind pose at '" +
           Printable(g.pose_gap_joint) + "'\n";
  out += "joints:\n";
  for (const InspectedJoint& j : g.joints)
    out +=
        "  " + std::string(2 * static_cast<std::size_t>(j.depth), ' ') + Printable(j.name) + "\n";
  out += "animations: " + std::to_string(g.animations.size()) + "\n";
  for (const InspectedAnimation& a : g.animations)
    out += "  " + AnimationName(a) + ": " + Figure(a.duration) + " s, " + std::to_string(a.keys) +
           " keys, root travel " + Figure(a.root_travel) + " m per loop, " +
           (a.in_place ? "in place" : "with root motion") + "\n";
  out += "inferred chains:\n";
  for (const std::string& line : g.chains) out += "  " + Printable(line) + "\n";
  for (const std::string& note : g.notes) out += "note: " + Printable(note) + "\n";
  out += "role map:\n" + g.roles + "\n";  // JSON: its control characters are escaped
  return out;
}

nlohmann::json InspectionJson(const GltfInspection& g) {
  using nlohmann::json;
  const double units = g.units > 0.0 ? g.units : 1.0;
  json joints = json::array();
  for (const InspectedJoint& j : g.joints)
    joints.push_back(
        {{"name", j.name},
         {"node", j.node},
         {"parent",
          j.parent < 0 ? json(nullptr) : json(g.joints[static_cast<std::size_t>(j.parent)].name)}});
  json animations = json::array();
  for (const InspectedAnimation& a : g.animations)
    animations.push_back({{"name", a.name.empty() ? json(nullptr) : json(a.name)},
                          {"index", a.index},
                          {"duration", a.duration},
                          {"keys", a.keys},
                          {"root_travel", a.root_travel},
                          {"in_place", a.in_place}});
  return {{"skins", g.skins},
          {"skin", g.skin},
          {"joints", joints},
          {"units", units},
          {"height", {{"file_units", g.height / units}, {"metres", g.height}}},
          {"leg_length", {{"file_units", g.leg_length / units}, {"metres", g.leg_length}}},
          {"height_from", g.height_from_mesh ? "mesh" : "joints"},
          {"forward", g.forward},
          {"rest_pose", g.bind_pose ? "bind" : "node"},
          {"pose_gap", g.pose_gap},
          {"animations", animations},
          {"chains", g.chains},
          {"notes", g.notes},
          {"roles", json::parse(g.roles)}};
}

int RunInspect(const InspectOptions& options) {
  GltfInspection inspection;
  if (const Error error = ReadGltfInspection(options.file, options.skin, inspection)) {
    std::fprintf(stderr, "crowdik: %s\n", Printable(error.message).c_str());
    return 1;
  }
  if (!options.roles_out.empty())
    if (const Error error = WriteBytes(options.roles_out, inspection.roles + "\n")) {
      std::fprintf(stderr, "crowdik: %s\n", Printable(error.message).c_str());
      return 1;
    }
  const std::string text = options.json ? InspectionJson(inspection).dump(2) + "\n"
                                        : InspectionText(inspection, options.file);
  std::fputs(text.c_str(), stdout);
  return 0;
}

}  // namespace crowdik
