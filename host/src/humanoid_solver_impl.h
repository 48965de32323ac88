// The humanoid solver's state between the files that implement it: humanoid_solver_vk.cpp
// (creation, the buffers and their sizes, the API) and humanoid_solve_vk.cpp (a Solve's stages,
// chunk by chunk). Private to host/src.
#pragma once

#include "kernel.h"

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace crowdik::vk {
namespace humanoid {

// Buffer bindings of shaders/humanoid_solver.comp, in binding order.
enum Binding : std::uint32_t {
  kHeights,
  kHumanoids,
  kLocals,
  kTargets,
  kStatesIn,
  kRecords,
  kOrder,
  kCosts,
  kBindingCount
};
// The buffers the host reads back: host-cached memory where there is some.
constexpr bool ReadBack(std::uint32_t binding) { return binding == kRecords || binding == kCosts; }
// Every binding gets a buffer, even for a rig without chains: a binding of size 0 is not allowed.
constexpr std::uint64_t kMinBinding = 16;

struct PushConstants {  // `Dispatch` in the kernel: the terrain's grid is not part of the pipeline
  std::uint32_t order_first, order_count;
  TerrainGrid grid;
};
static_assert(sizeof(PushConstants) == 32);

// The rig's words in the order of the specialisation constant ids (layout.h). Two rigs that
// give the same words are solved by the same pipeline.
constexpr std::size_t kRigWords =
    CROWDIK_SPEC_RIG_LIMITS + CROWDIK_SPEC_RIG_LIMITS_WORDS - CROWDIK_SPEC_RIG_INFO;
using RigWords = std::array<std::uint32_t, kRigWords>;
RigWords WordsOf(const Rig& rig);

// A humanoid's counts in the costs buffer (layout.h): a byte per chain.
constexpr std::size_t kCostBytes = CROWDIK_HUMANOID_COST_WORDS * sizeof(std::uint32_t);
static_assert(kCostBytes == CROWDIK_MAX_RIG_CHAINS);

// The two pipelines of a rig with arms (CROWDIK_SPEC_ARM_IK): the full solve, and the one for
// humanoids whose arms are idle (no arm target weight above 0), which gives them the same bits
// without running the arms' FABRIK under a mask.
enum Pipeline : std::uint32_t { kFullPipeline, kIdleArmsPipeline };

}  // namespace humanoid

struct HumanoidSolver::Impl {
  Context::Impl& c;
  Kernel kernel;
  humanoid::RigWords rig_words;
  std::uint32_t limit_count;  // the rig's, CROWDIK_SPEC_RIG_LIMIT_COUNT (its words end in zeros)
  const Terrain* terrain = nullptr;  // the one SetTerrain copied to the device, and its grid
  std::uint32_t samples_x = 0, samples_z = 0;
  SolveTimings timings;
  double creation_ms = 0.0;
  bool poison_outputs = false;
  // The rig's arm chains when kIdleArmsPipeline exists (asked for, and the rig has arms).
  std::vector<std::uint32_t> arm_chains;
  // Each humanoid's FABRIK iterations per chain in the last Solve (kCostBytes, as the kernel
  // wrote them), to order the next one: empty when there is none of the same size.
  std::vector<std::uint8_t> last_cost;
  std::vector<std::uint8_t> next_cost;  // this Solve's, last_cost once it is done
  std::vector<std::uint32_t> by_cost;   // a chunk's order before the pipelines' parts are made
  std::vector<std::uint8_t> arms_idle;  // per humanoid of a chunk: no arm target weighs above 0
  std::uint32_t local_size;
  std::size_t mapped_count = 0;  // humanoids the last MapHumanoids gave
  // The last Solve's balance: sums while it runs (RememberCosts), means once it is done.
  struct Balance : IterationBalance {
    void Finish(std::size_t humanoids) {
      humanoid /= static_cast<double>(humanoids);
      workgroup /= static_cast<double>(std::max<std::size_t>(groups, 1));
    }
    std::size_t groups = 0;
  } balance;

  Impl(Context::Impl& context, const Rig& rig, const HumanoidSolverDesc& desc);
  Error SetTerrain(const Terrain& t);
  std::uint32_t Order(const HumanoidBatch& batch, std::size_t first, std::size_t n);
  Error Solve(const HumanoidBatch& batch, const HumanoidOutput& output);
  Error Solve(const HumanoidBatch& batch, HumanoidRecords& records);
  Error MapHumanoids(std::size_t count, MappedHumanoids& mapped);

  // The bytes one humanoid takes in a per-humanoid buffer (every binding but kHeights).
  std::uint64_t HumanoidBytes(humanoid::Binding binding) const;
  // A batch's four inputs: their bindings, their first bytes and their names for messages.
  struct Input {
    humanoid::Binding binding;
    const void* data;
    const char* name;
  };
  static std::array<Input, 4> Inputs(const HumanoidBatch& batch);

  // The stages of Solve, in order. No error when the batch is valid (and fits the output, when
  // there is one), for this solver's terrain (the same object and grid) and rig, and none of
  // its spans points into the mapped inputs other than at their start.
  Error CheckBatch(const HumanoidBatch& batch, const HumanoidOutput* output) const;
  // The most humanoids one chunk may hold; fails when not even one fits a buffer.
  Error ChunkSize(std::size_t& chunk) const;
  // Solves the chunk batch[first, first + n): ReserveChunk, UploadChunk, DispatchChunk.
  Error SolveChunk(const HumanoidBatch& batch, std::size_t first, std::size_t n);
  // Makes every per-humanoid buffer hold n humanoids.
  Error ReserveChunk(std::size_t n);
  // Copies the chunk batch[first, first + n) in (a span that is the mapped buffer's own: not)
  // and writes its order (Order); returns the size of its first part, the humanoids whose arms
  // are idle.
  std::uint32_t UploadChunk(const HumanoidBatch& batch, std::size_t first, std::size_t n);
  // Solves the chunk's `count` humanoids, the first `idle` of the order on kIdleArmsPipeline and
  // the others on kFullPipeline, in one submission, and waits for them; then keeps their
  // iterations (RememberCosts).
  Error DispatchChunk(const humanoid::PushConstants& grid, std::size_t first, std::uint32_t count,
                      std::uint32_t idle);
  // Copies the chunk's records into the caller's poses, chain statuses and statuses.
  void ReadBackChunk(const HumanoidOutput& output, std::size_t first, std::size_t n);
  // Keeps the iterations of the chunk's humanoids [first, first + n) of the batch from the
  // costs buffer (next_cost), to order the next frame, and adds them to the balance (`idle`:
  // the size of the order's first part, Order).
  void RememberCosts(std::size_t first, std::size_t n, std::size_t idle);
  // A Solve of `total` humanoids went through: its counts order the next one, and the balance
  // becomes means.
  void FinishSolve(std::size_t total);

  // What one humanoid takes: the rig's joints and chains, and the bytes of its output record
  // (CROWDIK_HUMANOID_RECORD_WORDS).
  struct HumanoidSizes {
    std::size_t joints, chains, record_bytes;
  } sizes;
};

}  // namespace crowdik::vk
