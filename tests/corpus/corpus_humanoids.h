// Humanoid batches for the corpus: every use of the humanoid API that builds an input or a
// solver (the rig, the terrain and how it reaches the rig and the solvers, the crowd and its
// frame, the batch and output spans, vk::HumanoidSolver creation and SetTerrain) is in this
// header, so that a change of that API is adapted here alone. The rows (corpus_*_test.cpp)
// edit a HumanoidCase; corpus_humanoids.cpp checks them.
#pragma once

#include "corpus.h"

#include <crowdik/crowd.h>
#include <crowdik/humanoid.h>
#include <crowdik/humanoid_solver.h>
#include <crowdik/vk.h>

#include <algorithm>
#include <functional>
#include <glm/gtc/quaternion.hpp>
#include <memory>
#include <string>
#include <vector>

namespace crowdik::corpus {

// One frame of a crowd on a terrain, with what the rows may break: the rig (edited through the
// API), the terrain, the walkers the frame is animated from, the frame itself, the input ground
// states and the sizes of the output spans.
struct HumanoidCase {
  Rig rig;
  Terrain terrain;
  std::vector<Walker> walkers;
  std::vector<bool> reaching;  // per walker: its arms reach for a target (IK weight 1), or idle
  float time = 1.3f, dt = 1.0f / 60.0f;
  std::vector<Humanoid> humanoids;
  std::vector<glm::quat> locals;
  std::vector<HumanoidTarget> targets;
  std::vector<GroundState> states;
  std::size_t poses = 0, chain_statuses = 0, statuses = 0;
  bool no_rig = false;  // the batch's rig pointer null
  // An edit made after the terrain went to the kernel (SetTerrain); the CPU reference, which has
  // no such step, sees it before it solves.
  std::function<void(HumanoidCase&)> late_edit;

  std::size_t joints() const { return rig.joints.size(); }
  std::size_t chains() const { return rig.chains.size(); }
  HumanoidBatch Batch() const {
    return {no_rig ? nullptr : &rig, &terrain, humanoids, locals, targets, states};
  }
};

// The frame of the case's walkers at its time: AnimateCrowd, arm targets for the reaching ones
// (0.3 m up and forward of the animated hand, turned, IK weight 1, orientation weight 0.5), the
// output sizes fitted. The input ground states are kept.
inline void Animate(HumanoidCase& c) {
  AnimateCrowd(c.rig, c.terrain, c.walkers, c.time, c.dt, c.humanoids, c.locals, c.targets);
  for (std::size_t h = 0; h < c.walkers.size(); ++h)
    for (std::size_t k = 0; k < c.chains(); ++k) {
      if (!c.reaching[h] || c.rig.chains[k].role != CROWDIK_ROLE_ARM) continue;
      HumanoidTarget& t = c.targets[h * c.chains() + k];
      t.position_ws += glm::vec3(0.1f, 0.3f, 0.25f);
      t.weight = 1.0f;
      t.rotation_ws = glm::normalize(glm::quat(1.0f, 0.2f, -0.3f, 0.1f));
      t.rotation_weight = 0.5f;
    }
  c.poses = c.walkers.size() * c.joints();
  c.chain_statuses = c.walkers.size() * c.chains();
  c.statuses = c.walkers.size();
}

// The clean case: the default rig on stairs (StairsTerrain: a flat approach, 8 steps of 15 cm),
// 16 walkers (seeded) on the approach, the steps and the top, every third and humanoid
// kSubjectHumanoid reaching with both arms (so that both kernel pipelines run), mid-stride, each
// with a ground state of its own as a previous frame would leave it. Solved clean, none INVALID.
inline constexpr std::size_t kHumanoidCount = 16;
inline constexpr std::size_t kSubjectHumanoid = 5;
inline HumanoidCase BaseHumanoids() {
  HumanoidCase c;
  c.rig = DefaultHumanoidRig();
  c.terrain = StairsTerrain(6.0f, 4.0f, 0.02f, 1.0f, 8, 0.15f, 0.3f);
  CrowdDesc crowd;
  crowd.count = kHumanoidCount;
  crowd.seed = 4242;
  crowd.area_min = {0.6f, -1.8f};
  crowd.area_max = {3.6f, 1.8f};
  c.walkers = MakeCrowd(crowd);
  for (std::size_t h = 0; h < kHumanoidCount; ++h) {
    c.reaching.push_back(h % 3 == 0 || h == kSubjectHumanoid);
    const float f = static_cast<float>(h);
    c.states.push_back({-0.01f * f,
                        {0.02f, -0.01f * f, 0.0f, 0.0f},
                        {0.05f, -0.03f, 0.0f, 0.0f},
                        {0.01f * f, 0.02f, 0.0f, 0.0f}});
  }
  Animate(c);
  return c;
}

// The case without the humanoids `items` (and their walkers and states).
inline HumanoidCase Without(const HumanoidCase& c, const std::vector<std::size_t>& items) {
  HumanoidCase clean = c;
  clean.walkers.clear(), clean.reaching.clear(), clean.humanoids.clear(), clean.states.clear();
  clean.locals.clear(), clean.targets.clear();
  for (std::size_t h = 0; h < c.humanoids.size(); ++h) {
    if (std::find(items.begin(), items.end(), h) != items.end()) continue;
    if (h < c.walkers.size())
      clean.walkers.push_back(c.walkers[h]), clean.reaching.push_back(c.reaching[h]);
    clean.humanoids.push_back(c.humanoids[h]);
    clean.states.push_back(c.states[h]);
    clean.locals.insert(clean.locals.end(), c.locals.begin() + h * c.joints(),
                        c.locals.begin() + (h + 1) * c.joints());
    clean.targets.insert(clean.targets.end(), c.targets.begin() + h * c.chains(),
                         c.targets.begin() + (h + 1) * c.chains());
  }
  clean.poses = clean.humanoids.size() * c.joints();
  clean.chain_statuses = clean.humanoids.size() * c.chains();
  clean.statuses = clean.humanoids.size();
  return clean;
}

// The CPU reference on the case (late_edit applied first).
inline Error SolveOnCpu(HumanoidCase& c, const HumanoidOutput& output) {
  if (c.late_edit) c.late_edit(c);
  return cpu::SolveHumanoids(c.Batch(), output);
}

// The kernel, built once for the default rig on the clean case's terrain: each solve first hands
// it the case's terrain (SetTerrain).
struct HumanoidKernel {
  Terrain terrain;  // the solver's until the first SetTerrain, so declared before it
  std::unique_ptr<vk::Context> context;
  std::unique_ptr<vk::HumanoidSolver> solver;
};

inline vk::HumanoidSolverDesc KernelDesc() {
  vk::HumanoidSolverDesc desc;
  desc.poison_outputs = true;  // an output the kernel forgot reads NaN, not a stale value
  return desc;
}

inline Error MakeHumanoidKernel(HumanoidKernel& kernel) {
  if (Error error = vk::Context::Create({}, kernel.context)) return error;
  kernel.terrain = BaseHumanoids().terrain;
  return vk::HumanoidSolver::Create(*kernel.context, DefaultHumanoidRig(), kernel.terrain,
                                    KernelDesc(), kernel.solver);
}

inline Error SolveOnKernel(HumanoidKernel& kernel, HumanoidCase& c, const HumanoidOutput& output) {
  if (Error error = kernel.solver->SetTerrain(c.terrain)) return error;
  if (c.late_edit) c.late_edit(c);
  return kernel.solver->Solve(c.Batch(), output);
}

// A solver created for the case's rig and terrain (one of them refused: the refusal is the point).
inline Error CreateKernelFor(HumanoidKernel& kernel, const HumanoidCase& c) {
  std::unique_ptr<vk::HumanoidSolver> solver;
  return vk::HumanoidSolver::Create(*kernel.context, c.rig, c.terrain, KernelDesc(), solver);
}

// The validators' sentence for what the case breaks before any humanoid: its rig's (prefixed
// "rig: " by the solvers), else its terrain's; empty when both are usable.
inline std::string RigOrTerrainProblem(const HumanoidCase& c) {
  if (Error error = ValidateRig(c.rig)) return "rig: " + error.message;
  return c.terrain.Validate().message;
}

struct HumanoidRow {
  std::string name;
  std::function<void(HumanoidCase&)> edit;  // applied to BaseHumanoids()
  Expected expected;                        // items are humanoid indices
  const char* fixme = nullptr;              // RowInfo::fixme
  // The edit changes walkers: the frame is animated again after it, and the clean run is
  // animated from the walkers without the INVALID ones.
  bool reanimate = false;
};

// Checks the row on the CPU reference and, with a kernel, on the kernel too (and, for a rig
// edited wrong, vk::HumanoidSolver::Create), the outputs compared bit for bit. Returns the
// report's text (empty: as expected).
std::string CheckHumanoidRow(const HumanoidRow& row, HumanoidKernel* kernel);

// Adds a table's rows (category "humanoids", "walkers", "terrains" or "rig_api"): each a test
// case that checks it on the CPU reference; corpus.kernel.humanoids runs them on the kernel.
bool AddHumanoidRows(const char* category, std::vector<HumanoidRow> rows);
const std::vector<HumanoidRow>& HumanoidRows();

}  // namespace crowdik::corpus
