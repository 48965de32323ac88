// Corpus rows of walkers: a walker the walk cannot animate (crowd.h, AnimateCrowd: a field not
// finite, stride not in (0, 10] m, scale not in (0, 100], speed not in [0, 20] m/s, step height
// not in [0, 2] m, a start beyond 1e6 m) becomes a humanoid with a NaN root, which both solvers
// flag INVALID; the other walkers animate and solve bit for bit as without it. And the walks at
// the ends of those ranges, which animate and solve.
#include "corpus_humanoids.h"

#include <cmath>

namespace crowdik::corpus {

namespace {

const std::vector<std::size_t> kSubjectOnly{kSubjectHumanoid};

Walker& Subject(HumanoidCase& c) { return c.walkers[kSubjectHumanoid]; }

// The table of this category's rows, one entry each: as long as the category has cases.
std::vector<HumanoidRow> Rows() {
  const Expected invalid = Invalid(kSubjectOnly);
  std::vector<HumanoidRow> rows = {
      // Too large to animate: a 1e8 m stride would profile 40 GB of terrain samples per swing.
      {"walker.stride.1e8", [](HumanoidCase& c) { Subject(c).stride = 1e8f; }, invalid},
      {"walker.stride.zero", [](HumanoidCase& c) { Subject(c).stride = 0.0f; }, invalid},
      {"walker.stride.10", [](HumanoidCase& c) { Subject(c).stride = 10.0f; }, Solved()},
      {"walker.scale.zero", [](HumanoidCase& c) { Subject(c).scale = 0.0f; }, invalid},
      {"walker.scale.-1", [](HumanoidCase& c) { Subject(c).scale = -1.0f; }, invalid},
      {"walker.scale.1e4", [](HumanoidCase& c) { Subject(c).scale = 1e4f; }, invalid},
      {"walker.scale.100", [](HumanoidCase& c) { Subject(c).scale = 100.0f; }, Solved()},
      {"walker.heading.nan", [](HumanoidCase& c) { Subject(c).heading = kNaN; }, invalid},
      {"walker.heading.1e30", [](HumanoidCase& c) { Subject(c).heading = 1e30f; }, Solved()},
      {"walker.phase.inf", [](HumanoidCase& c) { Subject(c).phase = kInf; }, invalid},
      {"walker.start.1e7", [](HumanoidCase& c) { Subject(c).start_xz.y = 1e7f; }, invalid},
      {"walker.start.inf", [](HumanoidCase& c) { Subject(c).start_xz.x = kInf; }, invalid},
      {"walker.speed.-0.5", [](HumanoidCase& c) { Subject(c).speed = -0.5f; }, invalid},
      {"walker.speed.1e3", [](HumanoidCase& c) { Subject(c).speed = 1e3f; }, invalid},
      {"walker.speed.zero", [](HumanoidCase& c) { Subject(c).speed = 0.0f; }, Solved()},
      {"walker.step_height.5", [](HumanoidCase& c) { Subject(c).step_height = 5.0f; }, invalid},
      {"walker.step_height.nan", [](HumanoidCase& c) { Subject(c).step_height = kNaN; }, invalid},
  };
  for (HumanoidRow& row : rows) row.reanimate = true;
  return rows;
}

[[maybe_unused]] const bool kRegistered = AddHumanoidRows("walkers", Rows());

}  // namespace

}  // namespace crowdik::corpus
