// WriteHumanoidBvh and BvhJointNames (crowdik/bvh.h): the BVH text, its joint names made safe
// for the readers that split it at white space.
#include <crowdik/bvh.h>

#include <crowdik/write_file.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <glm/gtc/quaternion.hpp>
#include <numbers>
#include <set>
#include <string_view>
#include <vector>

namespace crowdik {

namespace {

// The rig's joints depth first from the root (BVH's order for hierarchy and channels alike);
// the rig's own order only puts parents before children.
void DepthFirst(const Rig& rig, std::uint32_t joint, std::vector<std::uint32_t>& order) {
  order.push_back(joint);
  for (std::uint32_t c = 0; c < rig.joints.size(); ++c)
    if (rig.joints[c].parent == joint) DepthFirst(rig, c, order);
}

// Z, X and Y angles (radians) with R = Rz * Rx * Ry, in double. x from atan2 rather than asin,
// which loses digits near +-90 degrees; there (cos x ~ 0) the split between z and y is free and
// y is taken as 0.
glm::dvec3 EulerZxy(glm::quat q) {
  const glm::dmat3 r = glm::mat3_cast(glm::dquat(q.w, q.x, q.y, q.z));
  // glm is column-major: r[column][row].
  const double r00 = r[0][0], r01 = r[1][0], r10 = r[0][1], r11 = r[1][1];
  const double r20 = r[0][2], r21 = r[1][2], r22 = r[2][2];
  const double x = std::atan2(r21, std::hypot(r01, r11));
  if (std::hypot(r01, r11) < 1e-12) return {std::atan2(r10, r00), x, 0.0};
  return {std::atan2(-r01, r11), x, std::atan2(-r20, r22)};
}

// The code point of the UTF-8 sequence at text[at] and its length in bytes; for a byte that
// starts no valid sequence (a stray continuation, an overlong or truncated form, a surrogate,
// past U+10FFFF) the length is 1 and the code point kInvalid.
constexpr char32_t kInvalid = 0xFFFFFFFF;
char32_t DecodeUtf8(std::string_view text, std::size_t at, std::size_t& length) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[at + k]); };
  length = 1;
  const unsigned char b0 = byte(0);
  if (b0 < 0x80) return b0;
  const std::size_t n = b0 >= 0xF0 ? 4 : b0 >= 0xE0 ? 3 : b0 >= 0xC0 ? 2 : 0;
  if (n == 0 || b0 > 0xF4 || at + n > text.size()) return kInvalid;
  char32_t c = b0 & (0x7F >> n);
  for (std::size_t k = 1; k < n; ++k) {
    if ((byte(k) & 0xC0) != 0x80) return kInvalid;
    c = (c << 6) | (byte(k) & 0x3F);
  }
  constexpr char32_t kSmallest[] = {0, 0, 0x80, 0x800, 0x10000};
  if (c < kSmallest[n] || c > 0x10FFFF || (c >= 0xD800 && c <= 0xDFFF)) return kInvalid;
  length = n;
  return c;
}

// A code point that some BVH reader splits a line or a name at: the C0 and C1 controls and DEL,
// and every character that JavaScript's \s (three.js's BVHLoader), Python's str.split
// (Blender's importer) or C's isspace takes for white space.
bool Separates(char32_t c) {
  if (c <= 0x20 || (c >= 0x7F && c <= 0xA0)) return true;
  switch (c) {
    case 0x1680:
    case 0x180E:
    case 0x2028:
    case 0x2029:
    case 0x202F:
    case 0x205F:
    case 0x3000:
    case 0xFEFF:
      return true;
    default:
      return c >= 0x2000 && c <= 0x200A;
  }
}

}  // namespace

std::vector<std::string> BvhJointNames(const Rig& rig) {
  std::vector<std::string> names;
  std::set<std::string> taken;
  for (std::size_t j = 0; j < rig.joints.size(); ++j) {
    const std::string_view given =
        j < rig.joint_names.size() ? std::string_view(rig.joint_names[j]) : std::string_view();
    std::string name;
    for (std::size_t at = 0, length = 1; at < given.size(); at += length) {
      const char32_t c = DecodeUtf8(given, at, length);
      if (c == kInvalid || Separates(c))
        name += '_';
      else
        name.append(given.substr(at, length));
    }
    if (name.empty()) name = "joint_" + std::to_string(j);
    // A clash with an earlier joint's name (two joints named alike, or "Left Arm" beside
    // "Left_Arm") takes the first free suffix.
    std::string unique = name;
    for (std::size_t k = 2; taken.count(unique) != 0; ++k) unique = name + "_" + std::to_string(k);
    taken.insert(unique);
    names.push_back(std::move(unique));
  }
  return names;
}

Error WriteHumanoidBvh(const CrowdRecording& r, std::size_t humanoid, const std::string& path) {
  if (r.frames() == 0 || humanoid >= r.humanoids())
    return InvalidInput("recording: no frame, or no humanoid " + std::to_string(humanoid) +
                        ", to write to " + path);
  // BVH has no rest rotations: a joint's frame at rest is the world's, its OFFSET in its
  // parent's frame. The rig's rest rotations are left out, so that the rotations WorldToLocal
  // gives turn each joint from that rest.
  Rig rig = r.rig();
  rig.rest_rotations.clear();
  const std::size_t joints = rig.joints.size();
  if (Error error = ValidateRig(rig))
    return InvalidInput("recording rig: " + error.message + "; nothing written to " + path);
  const std::vector<std::string> names = BvhJointNames(rig);
  std::vector<std::uint32_t> order;
  DepthFirst(rig, 0, order);
  const float scale = r.scale(humanoid);
  constexpr double kDegrees = 180.0 / std::numbers::pi;

  return WriteWhole(path, [&](const std::string& part) -> Error {
    std::FILE* f = std::fopen(part.c_str(), "w");
    if (!f) return IoError("write", part);
    std::fprintf(f, "HIERARCHY\n");
    // Open joints: close each one's brace once the next joint in order is not its descendant.
    std::vector<std::uint32_t> open;
    const auto has_children = [&](std::uint32_t j) {
      return std::any_of(rig.joints.begin(), rig.joints.end(),
                         [&](const RigJoint& c) { return c.parent == j; });
    };
    const auto close_to = [&](std::uint32_t parent) {
      while (!open.empty() && open.back() != parent) {
        const std::string indent(2 * (open.size() - 1), ' ');
        if (!has_children(open.back()))
          std::fprintf(f, "%s  End Site\n%s  {\n%s    OFFSET 0 0 0\n%s  }\n", indent.c_str(),
                       indent.c_str(), indent.c_str(), indent.c_str());
        std::fprintf(f, "%s}\n", indent.c_str());
        open.pop_back();
      }
    };
    for (std::uint32_t j : order) {
      const std::uint32_t parent = rig.joints[j].parent;
      if (parent != CROWDIK_NO_PARENT) close_to(parent);
      const std::string indent(2 * open.size(), ' ');
      const glm::vec3 offset =
          parent == CROWDIK_NO_PARENT ? glm::vec3(0.0f) : rig.joints[j].offset_ls * scale;
      std::fprintf(f, "%s%s %s\n%s{\n%s  OFFSET %.9g %.9g %.9g\n", indent.c_str(),
                   parent == CROWDIK_NO_PARENT ? "ROOT" : "JOINT", names[j].c_str(), indent.c_str(),
                   indent.c_str(), static_cast<double>(offset.x), static_cast<double>(offset.y),
                   static_cast<double>(offset.z));
      // Positions on the root only: three.js's BVHLoader adds a joint's position channels to its
      // OFFSET where Blender and assimp replace the OFFSET with them, so a joint with both poses
      // differently in each; with rotations alone every reader places it at its OFFSET.
      std::fprintf(f, "%s  CHANNELS %s\n", indent.c_str(),
                   parent == CROWDIK_NO_PARENT
                       ? "6 Xposition Yposition Zposition Zrotation Xrotation Yrotation"
                       : "3 Zrotation Xrotation Yrotation");
      open.push_back(j);
    }
    close_to(CROWDIK_NO_PARENT);
    std::fprintf(f, "MOTION\nFrames: %zu\nFrame Time: %.9g\n", r.frames(),
                 1.0 / static_cast<double>(r.fps()));
    std::vector<glm::quat> rotations(joints);
    std::vector<glm::vec3> translations(joints);
    for (std::size_t frame = 0; frame < r.frames(); ++frame) {
      WorldToLocal(rig, r.Poses(frame, humanoid), rotations, translations);
      for (std::size_t k = 0; k < order.size(); ++k) {
        const std::uint32_t j = order[k];
        const glm::dvec3 e = EulerZxy(rotations[j]) * kDegrees;
        if (k == 0)
          std::fprintf(f, "%.9g %.9g %.9g ", static_cast<double>(translations[j].x),
                       static_cast<double>(translations[j].y),
                       static_cast<double>(translations[j].z));
        std::fprintf(f, "%s%.9g %.9g %.9g", k ? " " : "", e.x, e.y, e.z);
      }
      std::fprintf(f, "\n");
    }
    const bool ok = std::ferror(f) == 0;
    if (std::fclose(f) != 0 || !ok) return IoError("write", part);
    return {};
  });
}

}  // namespace crowdik
