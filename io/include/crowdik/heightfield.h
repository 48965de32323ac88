// crowdik/heightfield.h: ground from the user's files (crowdik::io): a 16-bit grayscale PNG
// read as a heightfield, placed in the world by where its first sample lies, the distance
// between samples and the height that white stands for; or the meshes of a glTF file rasterised
// into a heightfield of their top surface.
#pragma once

#include <crowdik/error.h>
#include <crowdik/humanoid.h>

#include <cstdint>
#include <filesystem>
#include <span>

namespace crowdik {

// Where a heightfield image lies: pixel (column x, row z) is the sample at origin_ws + (x * cell,
// value / 65535 * height, z * cell), so the image's top row is the terrain's -z edge.
struct HeightfieldPlacement {
  glm::vec3 origin_ws{0.0f};  // metres, within 1e6 m
  float cell = 0.05f;         // metres between samples, in [kMinTerrainCell, 100]
  float height = 1.0f;        // metres at the value 65535 (white), in [0, 1e4]
};

// The largest image a heightfield may be, per side (4097 x 4097 samples: 64 MiB of heights).
inline constexpr std::uint32_t kMaxHeightfieldSide = 4097;

// Reads a PNG file's bytes as a heightfield. kInvalidInput, `terrain` untouched, with a sentence
// naming what is wrong: not a PNG (no PNG signature), damaged (a chunk whose CRC is wrong or
// whose length runs past the file, named with its byte offset; no IHDR first; no IEND: cut
// short), a side under 2 or above kMaxHeightfieldSide (its size named, from IHDR, before any
// pixel is decoded), not 16-bit grayscale (its bit depth and channels named), pixel data that
// does not decode, a placement out of range.
Error LoadPngHeightfield(std::span<const std::uint8_t> png, const HeightfieldPlacement& placement,
                         Terrain& terrain);

// Rasterises the triangles (lists, strips, fans) of every mesh of a glTF file (a .glb's bytes or a
// .gltf's text, its external buffers read from `base_dir`), placed by their nodes, into a
// heightfield of cell `cell` metres over their extent in x and z: each sample is the highest
// surface above it (the top of a box, not its floor), plus `origin_ws` (moving the whole ground). A
// sample no triangle covers (a hole, a gap between meshes) takes the lowest height of the mesh.
// Points and lines are skipped. kInvalidInput, `terrain` untouched, with a sentence naming what is
// wrong: not glTF or truncated, no triangles, an accessor out of its buffer, a cell not in (0,
// 100], a grid of more than kMaxHeightfieldSide samples a side, coordinates beyond 1e6 m, more than
// 2^21 triangles or 2^30 samples covered by them together (a small file asking for hours).
Error LoadGltfHeightfield(std::span<const std::uint8_t> gltf, const std::filesystem::path& base_dir,
                          float cell, glm::vec3 origin_ws, Terrain& terrain);

}  // namespace crowdik
