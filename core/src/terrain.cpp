// The terrain of docs/ALGORITHM.md, "Terrain" (crowdik/humanoid.h): its checks, and the
// bilinear height and ground normal under a point for callers (terrain.h samples it).
#include <crowdik/humanoid.h>

#include "terrain.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

namespace crowdik {

using namespace detail;

namespace {

// At least kMinTerrainCell and finite: a smaller cell (a denormal among them, which a device may
// flush to zero) divides the slopes of heights 2e6 m apart past float's range, and the ground's
// normal comes out NaN or zero.
bool CellUsable(float cell) { return cell >= kMinTerrainCell && std::isfinite(cell); }

// What TerrainHeight and TerrainNormal index by, checked in constant time (Validate reads every
// height): the samples, their count and the cell.
bool GridUsable(const Terrain& t) {
  return t.samples_x >= 2 && t.samples_z >= 2 &&
         t.heights.size() == std::size_t{t.samples_x} * t.samples_z && CellUsable(t.cell);
}

// Terrain::Validate's sentence, empty when the terrain is usable.
std::string TerrainProblem(const Terrain& t) {
  if (t.samples_x < 2 || t.samples_z < 2) return "a terrain needs at least 2 x 2 height samples";
  if (t.heights.size() != std::size_t{t.samples_x} * t.samples_z)
    return "terrain heights has " + std::to_string(t.heights.size()) +
           " values, samples_x * samples_z is " +
           std::to_string(std::size_t{t.samples_x} * t.samples_z);
  if (!CellUsable(t.cell)) {
    char cell[32];
    std::snprintf(cell, sizeof cell, "%g", static_cast<double>(t.cell));
    return "terrain cell must be a positive number of at least 1e-6 m, not " + std::string(cell);
  }
  // Within the coordinate range the solvers accept (1e9 m), the far corner too: a ground at
  // -1e30 would make every leg INVALID and feed -1e30 offsets to the next frame.
  const auto within = [](double v) { return std::isfinite(v) && std::abs(v) <= 1e9; };
  if (!within(t.origin_ws.x) || !within(t.origin_ws.y) || !within(t.origin_ws.z) ||
      !within(t.origin_ws.x + static_cast<double>(t.cell) * (t.samples_x - 1)) ||
      !within(t.origin_ws.z + static_cast<double>(t.cell) * (t.samples_z - 1)))
    return "terrain origin and extent must be finite, within 1e9 m";
  for (std::size_t i = 0; i < t.heights.size(); ++i)
    if (!std::isfinite(t.heights[i]) || std::abs(t.heights[i]) > 1e6f)
      return "terrain height " + std::to_string(i) + " is not a finite number within 1e6 m";
  return {};
}

}  // namespace

Error Terrain::Validate() const { return InvalidInput(TerrainProblem(*this)); }

float TerrainHeight(const Terrain& terrain, float x, float z, bool& outside) {
  if (!GridUsable(terrain) || std::isnan(x) || std::isnan(z)) {
    outside = true;
    return std::numeric_limits<float>::quiet_NaN();
  }
  const TerrainGrid grid = terrain.Grid();
  const Cell c = TerrainCell(grid, terrain.heights, x, z);
  outside = c.outside;
  return CellHeight(grid, c);
}

glm::vec3 TerrainNormal(const Terrain& terrain, float x, float z) {
  if (!GridUsable(terrain) || std::isnan(x) || std::isnan(z))
    return glm::vec3(std::numeric_limits<float>::quiet_NaN());
  const TerrainGrid grid = terrain.Grid();
  return CellNormal(grid, TerrainCell(grid, terrain.heights, x, z));
}

}  // namespace crowdik
