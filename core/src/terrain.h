// Sampling the terrain of docs/ALGORITHM.md, "Terrain": the cell under a point, the bilinear
// height and the ground normal in it. shaders/terrain.glsl, its twin, does the same operations.
// Inline, in a header: grounding samples the terrain several times per foot, and a call into
// another translation unit (not inlined without LTO) cost the humanoid solve 2 %.
#pragma once

#include <crowdik/layout.h>

#include "fabrik_math.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>

namespace crowdik::detail {

// The grid cell under (x, z) and the position inside it (docs/ALGORITHM.md, "Terrain").
struct Cell {
  float h00, h10, h01, h11;  // heights at (ix, iz), (ix+1, iz), (ix, iz+1), (ix+1, iz+1)
  float fx, fz;              // 0..1 inside the cell
  bool outside;
};

inline Cell TerrainCell(const TerrainGrid& grid, std::span<const float> heights, float x, float z) {
  float gx = (x - grid.origin_ws.x) / grid.cell;
  float gz = (z - grid.origin_ws.z) / grid.cell;
  const float max_x = static_cast<float>(grid.samples_x - 1);
  const float max_z = static_cast<float>(grid.samples_z - 1);
  Cell c{};
  c.outside = gx < 0.0f || gz < 0.0f || gx > max_x || gz > max_z;
  gx = Min(Max(gx, 0.0f), max_x);
  gz = Min(Max(gz, 0.0f), max_z);
  const std::uint32_t ix = std::min(static_cast<std::uint32_t>(std::floor(gx)), grid.samples_x - 2);
  const std::uint32_t iz = std::min(static_cast<std::uint32_t>(std::floor(gz)), grid.samples_z - 2);
  c.fx = gx - static_cast<float>(ix);
  c.fz = gz - static_cast<float>(iz);
  const std::size_t row = std::size_t{iz} * grid.samples_x + ix;
  c.h00 = heights[row];
  c.h10 = heights[row + 1];
  c.h01 = heights[row + grid.samples_x];
  c.h11 = heights[row + grid.samples_x + 1];
  return c;
}

// The bilinear height at the cell's point, plus the terrain origin's y.
inline float CellHeight(const TerrainGrid& grid, const Cell& c) {
  const float h0 = c.h00 * (1.0f - c.fx) + c.h10 * c.fx;
  const float h1 = c.h01 * (1.0f - c.fx) + c.h11 * c.fx;
  return grid.origin_ws.y + (h0 * (1.0f - c.fz) + h1 * c.fz);
}

// The ground normal at the cell's point: the bilinear surface's slopes, normalised.
inline Vec3 CellNormal(const TerrainGrid& grid, const Cell& c) {
  const float dhdx = ((c.h10 - c.h00) * (1.0f - c.fz) + (c.h11 - c.h01) * c.fz) / grid.cell;
  const float dhdz = ((c.h01 - c.h00) * (1.0f - c.fx) + (c.h11 - c.h10) * c.fx) / grid.cell;
  return SafeNormalize(Vec3(-dhdx, 1.0f, -dhdz), Vec3(0.0f, 1.0f, 0.0f));
}

}  // namespace crowdik::detail
