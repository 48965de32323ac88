// The terrain of docs/ALGORITHM.md, "Terrain" (crowdik/humanoid.h): its checks, and the
// bilinear height and ground normal under a point. shaders/terrain.glsl, its twin, samples the
// same grid with the same operations.
#include <crowdik/humanoid.h>

#include "fabrik_math.h"

#include <algorithm>
#include <cmath>

namespace crowdik {

using namespace detail;

namespace {

// Terrain::Validate's sentence, empty when the terrain is usable.
std::string TerrainProblem(const Terrain& t) {
  const auto& [origin_ws, cell, samples_x, samples_z, heights] = t;
  if (samples_x < 2 || samples_z < 2) return "a terrain needs at least 2 x 2 height samples";
  if (heights.size() != std::size_t{samples_x} * samples_z)
    return "terrain heights has " + std::to_string(heights.size()) + " values, samples_x * samples_z is " +
           std::to_string(std::size_t{samples_x} * samples_z);
  if (!(cell > 0.0f) || !std::isfinite(cell)) return "terrain cell must be a positive number";
  // Within the coordinate range the solvers accept (1e9 m), the far corner too: a ground at
  // -1e30 would make every leg INVALID and feed -1e30 offsets to the next frame.
  const auto within = [](double v) { return std::isfinite(v) && std::abs(v) <= 1e9; };
  if (!within(origin_ws.x) || !within(origin_ws.y) || !within(origin_ws.z) ||
      !within(origin_ws.x + static_cast<double>(cell) * (samples_x - 1)) ||
      !within(origin_ws.z + static_cast<double>(cell) * (samples_z - 1)))
    return "terrain origin and extent must be finite, within 1e9 m";
  for (std::size_t i = 0; i < heights.size(); ++i)
    if (!std::isfinite(heights[i]) || std::abs(heights[i]) > 1e6f)
      return "terrain height " + std::to_string(i) + " is not a finite number within 1e6 m";
  return {};
}

}  // namespace

Error Terrain::Validate() const { return InvalidInput(TerrainProblem(*this)); }

void Terrain::Apply(RigInfo& info) const {
  info.terrain_origin_ws = origin_ws;
  info.terrain_cell = cell;
  info.terrain_samples_x = samples_x;
  info.terrain_samples_z = samples_z;
}

namespace {

// The grid cell under (x, z) and the position inside it (docs/ALGORITHM.md, "Terrain").
struct Cell {
  float h00, h10, h01, h11;  // heights at (ix, iz), (ix+1, iz), (ix, iz+1), (ix+1, iz+1)
  float fx, fz;              // 0..1 inside the cell
  bool outside;
};

Cell TerrainCell(const RigInfo& info, std::span<const float> heights, float x, float z) {
  float gx = (x - info.terrain_origin_ws.x) / info.terrain_cell;
  float gz = (z - info.terrain_origin_ws.z) / info.terrain_cell;
  const float max_x = static_cast<float>(info.terrain_samples_x - 1);
  const float max_z = static_cast<float>(info.terrain_samples_z - 1);
  Cell c{};
  c.outside = gx < 0.0f || gz < 0.0f || gx > max_x || gz > max_z;
  gx = Min(Max(gx, 0.0f), max_x);
  gz = Min(Max(gz, 0.0f), max_z);
  const std::uint32_t ix = std::min(static_cast<std::uint32_t>(std::floor(gx)), info.terrain_samples_x - 2);
  const std::uint32_t iz = std::min(static_cast<std::uint32_t>(std::floor(gz)), info.terrain_samples_z - 2);
  c.fx = gx - static_cast<float>(ix);
  c.fz = gz - static_cast<float>(iz);
  const std::size_t row = std::size_t{iz} * info.terrain_samples_x + ix;
  c.h00 = heights[row];
  c.h10 = heights[row + 1];
  c.h01 = heights[row + info.terrain_samples_x];
  c.h11 = heights[row + info.terrain_samples_x + 1];
  return c;
}

}  // namespace

float TerrainHeight(const RigInfo& info, std::span<const float> heights, float x, float z,
                    bool& outside) {
  const Cell c = TerrainCell(info, heights, x, z);
  outside = c.outside;
  const float h0 = c.h00 * (1.0f - c.fx) + c.h10 * c.fx;
  const float h1 = c.h01 * (1.0f - c.fx) + c.h11 * c.fx;
  return info.terrain_origin_ws.y + (h0 * (1.0f - c.fz) + h1 * c.fz);
}

glm::vec3 TerrainNormal(const RigInfo& info, std::span<const float> heights, float x, float z) {
  const Cell c = TerrainCell(info, heights, x, z);
  const float dhdx = ((c.h10 - c.h00) * (1.0f - c.fz) + (c.h11 - c.h01) * c.fz) / info.terrain_cell;
  const float dhdz = ((c.h01 - c.h00) * (1.0f - c.fx) + (c.h11 - c.h10) * c.fx) / info.terrain_cell;
  return SafeNormalize(Vec3(-dhdx, 1.0f, -dhdz), Vec3(0.0f, 1.0f, 0.0f));
}

}  // namespace crowdik
