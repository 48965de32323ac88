// A skin's rest pose (role_map_internal.h): its bind pose from the inverse bind matrices, read
// with an accessor reader of any component type, and a file's Draco primitives made readable
// for tinygltf so that its skeleton can be read without its mesh.
#include "gltf_checks.h"
#include "role_map_internal.h"

#include <glm/gtc/quaternion.hpp>

#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>

namespace crowdik::gltf {

using json_reader::ReadError;

// The elements of accessor `index`, `components` numbers each (1 SCALAR, 4 VEC4, 16 MAT4), of
// float or unsigned integer components (normalised when the accessor says so), every range
// checked.
std::vector<double> ReadNumbers(const tinygltf::Model& m, int index, int components,
                                const std::string& what) {
  if (index < 0 || static_cast<std::size_t>(index) >= m.accessors.size())
    throw ReadError(what + " names accessor " + std::to_string(index) + ", which does not exist");
  const tinygltf::Accessor& a = m.accessors[static_cast<std::size_t>(index)];
  const int type = components == 1    ? TINYGLTF_TYPE_SCALAR
                   : components == 4  ? TINYGLTF_TYPE_VEC4
                   : components == 16 ? TINYGLTF_TYPE_MAT4
                                      : -1;
  std::size_t size = 0;
  if (a.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT) size = 4;
  if (a.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE) size = 1;
  if (a.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT) size = 2;
  if (a.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT) size = 4;
  if (a.type != type || size == 0)
    throw ReadError(what + ": accessor " + std::to_string(index) + " is not of the type it needs");
  const std::size_t element = size * static_cast<std::size_t>(components);
  const Span span = AccessorSpan(m, index, element, what);
  const unsigned char* data = span.data;
  const std::size_t count = span.count, stride = span.stride;
  std::vector<double> out(count * static_cast<std::size_t>(components));
  for (std::size_t i = 0; i < count; ++i)
    for (std::size_t k = 0; k < static_cast<std::size_t>(components); ++k) {
      const unsigned char* p = data + i * stride + k * size;
      double value = 0.0;
      if (a.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT) {
        float f;
        std::memcpy(&f, p, 4);
        value = f;
      } else {
        std::uint32_t u = 0;
        for (std::size_t b = 0; b < size; ++b) u |= static_cast<std::uint32_t>(p[b]) << (8 * b);
        value = u;
        if (a.normalized) value /= size == 1 ? 255.0 : size == 2 ? 65535.0 : 4294967295.0;
      }
      out[i * static_cast<std::size_t>(components) + k] = value;
    }
  return out;
}

std::span<const std::uint8_t> WithoutDracoIndices(std::span<const std::uint8_t> file,
                                                  std::string& storage) {
  const std::string_view text(reinterpret_cast<const char*>(file.data()), file.size());
  if (text.find("KHR_draco_mesh_compression") == std::string_view::npos) return file;
  json doc;
  std::string_view chunk;
  try {
    chunk = GltfJson(file);
    CheckNesting(chunk);
    doc = json::parse(chunk);
  } catch (...) {
    return file;  // the reader that follows says what is wrong with it
  }
  bool changed = false;
  if (doc.contains("meshes") && doc["meshes"].is_array())
    for (json& mesh : doc["meshes"]) {
      if (!mesh.is_object() || !mesh.contains("primitives") || !mesh["primitives"].is_array())
        continue;
      for (json& p : mesh["primitives"])
        if (p.is_object() && p.contains("extensions") && p["extensions"].is_object() &&
            p["extensions"].contains("KHR_draco_mesh_compression") && p.contains("indices")) {
          p.erase("indices");
          changed = true;
        }
    }
  if (!changed) return file;
  std::string rebuilt = doc.dump(-1, ' ', false, json::error_handler_t::replace);
  const bool binary = file.size() >= 20 && text.substr(0, 4) == "glTF";
  if (!binary) {
    storage = std::move(rebuilt);
  } else {
    while (rebuilt.size() % 4 != 0) rebuilt += ' ';
    const std::size_t rest_at = 20 + chunk.size();  // the chunks after the JSON chunk, as they are
    const std::string_view rest =
        rest_at <= text.size() ? text.substr(rest_at) : std::string_view();
    const auto word = [](std::uint32_t v) {
      std::string w(4, '\0');
      for (int b = 0; b < 4; ++b) w[static_cast<std::size_t>(b)] = static_cast<char>(v >> (8 * b));
      return w;
    };
    storage =
        "glTF" + word(2) + word(static_cast<std::uint32_t>(20 + rebuilt.size() + rest.size())) +
        word(static_cast<std::uint32_t>(rebuilt.size())) + "JSON" + rebuilt + std::string(rest);
  }
  return {reinterpret_cast<const std::uint8_t*>(storage.data()), storage.size()};
}

glm::dquat ToCrowdik(const std::string& forward) {
  const double quarter = std::numbers::pi / 2.0;
  const glm::dvec3 up(0.0, 1.0, 0.0);
  if (forward == "+z") return glm::dquat(1.0, 0.0, 0.0, 0.0);
  if (forward == "-z") return glm::angleAxis(2.0 * quarter, up);
  if (forward == "+x") return glm::angleAxis(-quarter, up);
  if (forward == "-x") return glm::angleAxis(quarter, up);
  throw ReadError("role map forward must be +z, -z, +x or -x, not '" + forward + "'");
}

RestPose ReadRestPose(const tinygltf::Model& m, std::size_t skin_index, bool node_pose) {
  RestPose p;
  p.world = WorldMatrices(m, p.parent);
  p.in_skin.assign(m.nodes.size(), 0);
  const tinygltf::Skin& skin = m.skins[skin_index];
  for (const int j : skin.joints) {
    if (j < 0 || static_cast<std::size_t>(j) >= m.nodes.size())
      throw ReadError("glTF skin " + std::to_string(skin_index) + " names node " +
                      std::to_string(j) + ", which does not exist");
    p.in_skin[static_cast<std::size_t>(j)] = 1;
  }
  if (skin.inverseBindMatrices < 0 || skin.joints.empty()) return p;
  // A node pose whose joints are not turned and evenly scaled frames (an uneven or mirrored
  // scale, a joint beyond float) is kept: the reader refuses it, naming the joint, as it
  // refuses such a joint in a clip, which poses the nodes.
  for (const int j : skin.joints) {
    try {
      JointFrame(p.world[static_cast<std::size_t>(j)], "", "");
    } catch (const ReadError&) {
      return p;
    }
    if (!std::isfinite(Position(p.world[static_cast<std::size_t>(j)]).x) ||
        !std::isfinite(Position(p.world[static_cast<std::size_t>(j)]).y) ||
        !std::isfinite(Position(p.world[static_cast<std::size_t>(j)]).z))
      return p;
  }
  const std::vector<double> ibm =
      ReadNumbers(m, skin.inverseBindMatrices, 16,
                  "glTF skin " + std::to_string(skin_index) + " inverseBindMatrices");
  if (ibm.size() < 16 * skin.joints.size())
    throw ReadError("glTF skin " + std::to_string(skin_index) +
                    " has fewer inverse bind matrices than joints");
  std::vector<glm::dmat4> bind(skin.joints.size());
  for (std::size_t j = 0; j < skin.joints.size(); ++j) {
    glm::dmat4 inverse_bind;
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r)
        inverse_bind[c][r] = ibm[16 * j + static_cast<std::size_t>(c * 4 + r)];
    bind[j] = glm::inverse(inverse_bind);
  }
  // The space the matrices are in: the file's world, or the skeleton's parent's (the parent of
  // the first joint whose parent is no joint), whichever puts the joints nearer their nodes.
  glm::dmat4 space_parent(1.0);
  for (const int j : skin.joints) {
    const int up = p.parent[static_cast<std::size_t>(j)];
    if (up < 0 || !p.in_skin[static_cast<std::size_t>(up)]) {
      if (up >= 0) space_parent = p.world[static_cast<std::size_t>(up)];
      break;
    }
  }
  glm::dvec3 lo(std::numeric_limits<double>::infinity()), hi(-lo);
  for (const int j : skin.joints) {
    lo = glm::min(lo, Position(p.world[static_cast<std::size_t>(j)]));
    hi = glm::max(hi, Position(p.world[static_cast<std::size_t>(j)]));
  }
  const double size = std::isfinite(glm::length(hi - lo)) ? glm::length(hi - lo) : 0.0;
  const auto gap = [&](const glm::dmat4& space, int& where) {
    double most = 0.0;
    for (std::size_t j = 0; j < skin.joints.size(); ++j) {
      const double d = glm::length(Position(space * bind[j]) -
                                   Position(p.world[static_cast<std::size_t>(skin.joints[j])]));
      if (!std::isfinite(d)) return std::numeric_limits<double>::infinity();
      if (d > most) most = d, where = skin.joints[j];
    }
    return most;
  };
  int where_world = -1, where_parent = -1;
  const double in_world = gap(glm::dmat4(1.0), where_world);
  const double in_parent = gap(space_parent, where_parent);
  const bool world_space = !(in_parent < in_world);
  p.bind_space = world_space ? glm::dmat4(1.0) : space_parent;
  p.gap = world_space ? in_world : in_parent;
  p.gap_node = world_space ? where_world : where_parent;
  if (!std::isfinite(p.gap))
    throw ReadError("glTF skin " + std::to_string(skin_index) +
                    " has inverse bind matrices that cannot be inverted");
  // Joint frames compared as well as places: a joint turned in place is another pose.
  double turned = 0.0;
  for (std::size_t j = 0; j < skin.joints.size(); ++j) {
    const glm::dmat4 a = p.bind_space * bind[j];
    const glm::dmat4& b = p.world[static_cast<std::size_t>(skin.joints[j])];
    const double s = std::max(UniformScale(b), 1e-300);
    for (int c = 0; c < 3; ++c) turned = std::max(turned, glm::length(a[c] - b[c]) / s);
  }
  if (p.gap <= 1e-6 * size && turned <= 1e-6) {
    p.gap = 0.0, p.gap_node = -1;
    p.from_bind = true;
    return p;  // the same pose: the node pose's matrices, without the inverse's rounding
  }
  if (node_pose) return p;
  for (std::size_t j = 0; j < skin.joints.size(); ++j)
    p.world[static_cast<std::size_t>(skin.joints[j])] = p.bind_space * bind[j];
  p.from_bind = true;
  return p;
}

}  // namespace crowdik::gltf
