// Corpus rows of terrains: grids Terrain::Validate refuses (too few samples, a size mismatch,
// heights not finite or beyond 1e6 m, an origin or extent beyond 1e9 m, a cell not a number of
// at least 1e-6 m), refused by both solvers in its sentence (the kernel by Create and
// SetTerrain) and, where the row animates the frame on it, by the walk; and odd grids that are
// still valid. Each row edits the terrain of BaseHumanoids().
#include "corpus_humanoids.h"

#include <cmath>
#include <limits>
#include <vector>

namespace crowdik::corpus {

namespace {

// Edits the case's terrain.
std::function<void(HumanoidCase&)> EditTerrain(std::function<void(Terrain&)> edit) {
  return [edit](HumanoidCase& c) { edit(c.terrain); };
}

// The table of this category's rows, one entry each: as long as the category has cases.
std::vector<HumanoidRow> Rows() {
  const Expected samples = Refused("a terrain needs at least 2 x 2 height samples");
  const Expected size = Refused("terrain heights has ");
  const Expected cell = Refused("terrain cell must be a positive number of at least 1e-6 m");
  const Expected origin = Refused("terrain origin and extent must be finite, within 1e9 m");
  std::vector<HumanoidRow> rows = {
      {"terrain.samples.0x0",
       EditTerrain([](Terrain& t) { t.samples_x = t.samples_z = 0, t.heights.clear(); }), samples},
      {"terrain.samples.1x201", EditTerrain([](Terrain& t) {
         t.samples_x = 1;
         t.heights.resize(t.samples_z);
       }),
       samples},
      {"terrain.samples.301x1", EditTerrain([](Terrain& t) {
         t.samples_z = 1;
         t.heights.resize(t.samples_x);
       }),
       samples},
      {"terrain.samples.2x2", EditTerrain([](Terrain& t) {
         t.samples_x = t.samples_z = 2;
         t.heights = {0.0f, 0.1f, 0.2f, 0.3f};
       }),
       Solved()},
      {"terrain.samples.uint32_max", EditTerrain([](Terrain& t) { t.samples_x = UINT32_MAX; }),
       size},
      {"terrain.heights.one_short", EditTerrain([](Terrain& t) { t.heights.pop_back(); }),
       Refused("terrain heights has 60500 values, samples_x * samples_z is 60501")},
      {"terrain.heights.one_extra", EditTerrain([](Terrain& t) { t.heights.push_back(0.0f); }),
       size},
      {"terrain.heights.empty", EditTerrain([](Terrain& t) { t.heights.clear(); }),
       Refused("terrain heights has 0 values")},
      {"terrain.height.1e6", EditTerrain([](Terrain& t) { t.heights[0] = 1e6f; }), Solved()},
      {"terrain.height.past_1e6",
       EditTerrain([](Terrain& t) { t.heights[7] = std::nextafter(1e6f, 2e6f); }),
       Refused("terrain height 7 is not a finite number within 1e6 m")},
      {"terrain.height.last.nan", EditTerrain([](Terrain& t) { t.heights.back() = kNaN; }),
       Refused("terrain height 60500 is not a finite number")},
      {"terrain.origin.-1e30", EditTerrain([](Terrain& t) { t.origin_ws.x = -1e30f; }), origin},
      {"terrain.origin.y.nan", EditTerrain([](Terrain& t) { t.origin_ws.y = kNaN; }), origin},
      {"terrain.origin.z.inf", EditTerrain([](Terrain& t) { t.origin_ws.z = kInf; }), origin},
      // The origin within 1e9 m, the far corner past it.
      {"terrain.extent.past_1e9", EditTerrain([](Terrain& t) { t.origin_ws.x = 1e9f - 1.0f; }),
       origin},
      {"terrain.cell.zero", EditTerrain([](Terrain& t) { t.cell = 0.0f; }), cell},
      {"terrain.cell.negative", EditTerrain([](Terrain& t) { t.cell = -0.02f; }), cell},
      {"terrain.cell.nan", EditTerrain([](Terrain& t) { t.cell = kNaN; }), cell},
      {"terrain.cell.inf", EditTerrain([](Terrain& t) { t.cell = kInf; }), cell},
      {"terrain.cell.1e-3", EditTerrain([](Terrain& t) { t.cell = 1e-3f; }), Solved()},
      // The smallest cell, kMinTerrainCell: valid, every foot off the grid, where the edge is
      // extended. Below it the slopes between heights overflow float and the ground's normal
      // comes out NaN or zero; a denormal may be flushed to zero on a device.
      {"terrain.cell.1e-6", EditTerrain([](Terrain& t) { t.cell = kMinTerrainCell; }), Solved()},
      {"terrain.cell.below_1e-6",
       EditTerrain([](Terrain& t) { t.cell = std::nextafter(kMinTerrainCell, 0.0f); }), cell},
      {"terrain.cell.1e-30", EditTerrain([](Terrain& t) { t.cell = 1e-30f; }),
       Refused("terrain cell must be a positive number of at least 1e-6 m, not 1e-30")},
      {"terrain.cell.flt_min",
       EditTerrain([](Terrain& t) { t.cell = std::numeric_limits<float>::min(); }), cell},
      {"terrain.cell.denormal", EditTerrain([](Terrain& t) { t.cell = kDenormal; }), cell},
      // The frame animated on the terrain too: the walk refuses it (every walker a NaN root),
      // and the solvers refuse the terrain in its sentence.
      {"terrain.cell.1e-40.animated", EditTerrain([](Terrain& t) { t.cell = 1e-40f; }), cell,
       nullptr, true},
      // Its memory released, so that a sample read past it cannot find the old heights there.
      {"terrain.heights.empty.animated",
       EditTerrain([](Terrain& t) { t.heights = std::vector<float>(); }),
       Refused("terrain heights has 0 values"), nullptr, true},
      // A terrain resized in place after the kernel took it: the kernel refuses it rather than
      // read past its heights, in the sentence the CPU reference's Validate gives.
      {"terrain.heights.resized_after_set",
       [](HumanoidCase& c) {
         c.late_edit = [](HumanoidCase& late) { late.terrain.heights.pop_back(); };
       },
       Refused("terrain heights has 60500 values, samples_x * samples_z is 60501")},
  };
  // Every height of the grid meets the bad values (a denormal is a valid height).
  for (const BadFloat& bad : kBadFloats) {
    const float value = bad.value;
    rows.push_back({std::string("terrain.height.") + bad.name,
                    EditTerrain([value](Terrain& t) { t.heights[5] = value; }),
                    value == kDenormal
                        ? Solved()
                        : Refused("terrain height 5 is not a finite number within 1e6 m")});
  }
  return rows;
}

[[maybe_unused]] const bool kRegistered = AddHumanoidRows("terrains", Rows());

}  // namespace

}  // namespace crowdik::corpus
