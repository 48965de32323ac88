// Mesh heightfields (crowdik/heightfield.h): every triangle of the file's meshes, in world space
// at rest, rasterised onto the grid from above, the highest surface kept per sample.
#include <crowdik/heightfield.h>

#include "gltf_model.h"
#include "json_reader.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace crowdik {

namespace {

// Bounds on the work a file may ask for: a small file whose nodes all name one large mesh, or
// whose triangles each span the whole grid, must be refused, not take hours or gigabytes.
constexpr std::size_t kMaxTriangles = std::size_t{1} << 21;
constexpr std::uint64_t kMaxCoverage = std::uint64_t{1} << 30;  // samples tested, all triangles

// The triangles of a primitive's index list: a list, a strip or a fan (glTF modes 4, 5, 6).
std::vector<std::uint32_t> Triangles(int mode, const std::vector<std::uint32_t>& index) {
  if (mode == TINYGLTF_MODE_TRIANGLES || mode == -1) return index;
  std::vector<std::uint32_t> out;
  for (std::size_t i = 2; i < index.size(); ++i) {
    if (mode == TINYGLTF_MODE_TRIANGLE_STRIP)
      out.insert(out.end(), {index[i - 2], index[i - 1], index[i]});
    else
      out.insert(out.end(), {index[0], index[i - 1], index[i]});
  }
  return out;
}

}  // namespace

Error LoadGltfHeightfield(std::span<const std::uint8_t> file, const std::filesystem::path& base,
                          float cell, glm::vec3 origin_ws, Terrain& out) {
  if (!(cell > 0.0f && cell <= 100.0f))
    return InvalidInput("mesh heightfield cell must be in (0, 100] m");
  if (!(std::abs(origin_ws.x) <= 1e6f && std::abs(origin_ws.y) <= 1e6f &&
        std::abs(origin_ws.z) <= 1e6f))
    return InvalidInput("mesh heightfield origin must be finite, within 1e6 m");
  return json_reader::ReadBoundary("glTF", [&]() -> Error {
    const tinygltf::Model m = gltf::ReadModel(file, base);
    std::vector<int> parent;
    const std::vector<glm::dmat4> world = gltf::WorldMatrices(m, parent);
    // Every triangle's corners in world space.
    std::vector<glm::dvec3> corners;
    for (std::size_t n = 0; n < m.nodes.size(); ++n) {
      const int mesh = m.nodes[n].mesh;
      if (mesh < 0) continue;
      if (static_cast<std::size_t>(mesh) >= m.meshes.size())
        throw json_reader::ReadError("glTF node '" + gltf::NodeName(m, n) +
                                     "' names a mesh that does not exist");
      for (const tinygltf::Primitive& p : m.meshes[static_cast<std::size_t>(mesh)].primitives) {
        // Triangles (-1: the default), strips and fans; points and lines are no ground.
        if (p.mode != -1 && p.mode != TINYGLTF_MODE_TRIANGLES &&
            p.mode != TINYGLTF_MODE_TRIANGLE_STRIP && p.mode != TINYGLTF_MODE_TRIANGLE_FAN)
          continue;
        const auto position = p.attributes.find("POSITION");
        if (position == p.attributes.end()) continue;
        const std::string& mesh_name = m.meshes[static_cast<std::size_t>(mesh)].name;
        const std::string what =
            mesh_name.empty() ? "mesh " + std::to_string(mesh) : "mesh '" + mesh_name + "'";
        const std::vector<glm::vec3> v = gltf::ReadVec3(m, position->second, what + " POSITION");
        std::vector<std::uint32_t> list;
        if (p.indices >= 0) {
          list = gltf::ReadIndices(m, p.indices, what + " indices");
        } else {
          list.resize(v.size());
          for (std::size_t i = 0; i < v.size(); ++i) list[i] = static_cast<std::uint32_t>(i);
        }
        const std::vector<std::uint32_t> index = Triangles(p.mode, list);
        if (corners.size() / 3 + index.size() / 3 > kMaxTriangles)
          throw json_reader::ReadError("the meshes have more than " +
                                       std::to_string(kMaxTriangles) +
                                       " triangles, the most a heightfield is made of");
        for (std::size_t i = 0; i + 2 < index.size(); i += 3)
          for (std::size_t k = 0; k < 3; ++k) {
            if (index[i + k] >= v.size())
              throw json_reader::ReadError(what + " has an index past its vertices");
            const glm::dvec4 w = world[n] * glm::dvec4(glm::dvec3(v[index[i + k]]), 1.0);
            if (!(std::abs(w.x) <= 1e6 && std::abs(w.y) <= 1e6 && std::abs(w.z) <= 1e6))
              throw json_reader::ReadError(what + " has a vertex beyond 1e6 m or not finite");
            corners.push_back(glm::dvec3(w));
          }
      }
    }
    if (corners.empty())
      throw json_reader::ReadError("glTF file has no triangles to make ground of");
    glm::dvec3 lo(std::numeric_limits<double>::max()), hi(-std::numeric_limits<double>::max());
    for (const glm::dvec3& c : corners) lo = glm::min(lo, c), hi = glm::max(hi, c);
    const double side = static_cast<double>(kMaxHeightfieldSide - 1) * cell;
    if (hi.x - lo.x > side || hi.z - lo.z > side)
      throw json_reader::ReadError(
          "the meshes span " + std::to_string(hi.x - lo.x) + " x " + std::to_string(hi.z - lo.z) +
          " m: at a cell of " + std::to_string(cell) + " m that is more than " +
          std::to_string(kMaxHeightfieldSide) + " samples a side; use a larger cell");
    Terrain t;
    t.cell = cell;
    t.origin_ws = origin_ws + glm::vec3(glm::dvec3(lo.x, 0.0, lo.z));
    // Within a millionth of a cell counts as on a sample: 4 m at 0.1f is 40 cells, not 39.99.
    constexpr double kSnap = 1e-6;
    t.samples_x =
        std::max(static_cast<std::uint32_t>(std::floor((hi.x - lo.x) / cell + kSnap)) + 1u, 2u);
    t.samples_z =
        std::max(static_cast<std::uint32_t>(std::floor((hi.z - lo.z) / cell + kSnap)) + 1u, 2u);
    const double unset = -std::numeric_limits<double>::max();
    std::vector<double> top(std::size_t{t.samples_x} * t.samples_z, unset);
    // Each triangle's samples: those of its box in xz (none for one seen edge-on from above),
    // all counted before any is tested, so that a file asking for too much is refused at once.
    struct Box {
      std::uint32_t x0, z0, x1, z1;
      double area;
    };
    std::vector<Box> boxes(corners.size() / 3);
    std::uint64_t coverage = 0;
    for (std::size_t i = 0; i < corners.size(); i += 3) {
      const glm::dvec3 a = corners[i], b = corners[i + 1], c = corners[i + 2];
      Box& box = boxes[i / 3];
      box.area = (b.x - a.x) * (c.z - a.z) - (c.x - a.x) * (b.z - a.z);
      const double x0 = std::min({a.x, b.x, c.x}) - lo.x, x1 = std::max({a.x, b.x, c.x}) - lo.x;
      const double z0 = std::min({a.z, b.z, c.z}) - lo.z, z1 = std::max({a.z, b.z, c.z}) - lo.z;
      box.x0 = static_cast<std::uint32_t>(std::max(std::ceil(x0 / cell - kSnap), 0.0));
      box.z0 = static_cast<std::uint32_t>(std::max(std::ceil(z0 / cell - kSnap), 0.0));
      box.x1 = std::min(static_cast<std::uint32_t>(std::floor(x1 / cell + kSnap)), t.samples_x - 1);
      box.z1 = std::min(static_cast<std::uint32_t>(std::floor(z1 / cell + kSnap)), t.samples_z - 1);
      if (std::abs(box.area) < 1e-12 || box.x0 > box.x1 || box.z0 > box.z1) {
        box.area = 0.0;
        continue;
      }
      coverage += std::uint64_t{box.x1 - box.x0 + 1} * (box.z1 - box.z0 + 1);
    }
    if (coverage > kMaxCoverage)
      throw json_reader::ReadError(
          "the meshes' triangles cover more than 2^30 samples between them: use a larger cell");
    for (std::size_t i = 0; i < corners.size(); i += 3) {
      const glm::dvec3 a = corners[i], b = corners[i + 1], c = corners[i + 2];
      const Box& box = boxes[i / 3];
      if (box.area == 0.0) continue;
      for (std::uint32_t z = box.z0; z <= box.z1; ++z)
        for (std::uint32_t x = box.x0; x <= box.x1; ++x) {
          // Barycentric weights in xz.
          const double px = lo.x + x * static_cast<double>(cell),
                       pz = lo.z + z * static_cast<double>(cell);
          const double wb = ((px - a.x) * (c.z - a.z) - (c.x - a.x) * (pz - a.z)) / box.area;
          const double wc = ((b.x - a.x) * (pz - a.z) - (px - a.x) * (b.z - a.z)) / box.area;
          const double wa = 1.0 - wb - wc;
          // Samples on an edge (within a millionth of the triangle) belong to it.
          constexpr double kEdge = -kSnap;
          if (wa < kEdge || wb < kEdge || wc < kEdge) continue;
          double& h = top[std::size_t{z} * t.samples_x + x];
          h = std::max(h, wa * a.y + wb * b.y + wc * c.y);
        }
    }
    t.heights.resize(top.size());
    for (std::size_t i = 0; i < top.size(); ++i)
      t.heights[i] = static_cast<float>(top[i] == unset ? lo.y : top[i]);
    if (Error invalid = t.Validate()) return invalid;
    out = std::move(t);
    return {};
  });
}

}  // namespace crowdik
