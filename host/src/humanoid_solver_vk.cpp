// The humanoid solver on a Vulkan device: pipelines of shaders/humanoid_solver.comp specialised
// for one rig (its words as specialisation constants, layout.h CROWDIK_SPEC_*; one with the arms'
// solve, one without), the terrain's heights and one chunk of humanoids in eight buffers (the
// inputs and the order read as texel buffers), one dispatch per chunk and pipeline.
#include "kernel.h"

#include <humanoid_solver.spv.h>
#include <humanoid_solver_32.spv.h>

#include <algorithm>
#include <array>
#include <cassert>
#include <cstring>

namespace crowdik::vk {

namespace {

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
constexpr const char* kBindingNames[kBindingCount] = {
    "the terrain heights (in pairs)",
    "the humanoids",
    "the local rotations",
    "the chain targets",
    "the input ground states",
    "the output records (poses, chain and humanoid statuses)",
    "the humanoid order",
    "the humanoids' iterations per chain"};

// The inputs, read by the kernel as texel buffers (kernel.h).
constexpr std::uint32_t kTexelInputs = 1u << kHeights | 1u << kHumanoids | 1u << kLocals |
                                       1u << kTargets | 1u << kStatesIn | 1u << kOrder;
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

template <class T>
void PutWords(RigWords& words, std::uint32_t spec_base, std::span<const T> records) {
  if (!records.empty())
    std::memcpy(words.data() + (spec_base - CROWDIK_SPEC_RIG_INFO), records.data(),
                records.size_bytes());
}

RigWords WordsOf(const Rig& rig) {
  RigWords words{};
  PutWords(words, CROWDIK_SPEC_RIG_INFO, std::span<const RigInfo>(&rig.info, 1));
  PutWords(words, CROWDIK_SPEC_RIG_JOINTS, std::span<const RigJoint>(rig.joints));
  PutWords(words, CROWDIK_SPEC_RIG_CHAINS, std::span<const RigChain>(rig.chains));
  PutWords(words, CROWDIK_SPEC_RIG_LIMITS, std::span<const JointLimit>(rig.limits));
  return words;
}

// The specialisation constants of the words, unused ranges between the record arrays skipped.
std::vector<SpecConstant> ConstantsOf(const RigWords& words) {
  std::vector<SpecConstant> constants;
  for (const auto& [base, count] :
       {std::pair{CROWDIK_SPEC_RIG_INFO, CROWDIK_SPEC_RIG_INFO_WORDS},
        std::pair{CROWDIK_SPEC_RIG_JOINTS, CROWDIK_SPEC_RIG_JOINTS_WORDS},
        std::pair{CROWDIK_SPEC_RIG_CHAINS, CROWDIK_SPEC_RIG_CHAINS_WORDS},
        std::pair{CROWDIK_SPEC_RIG_LIMITS, CROWDIK_SPEC_RIG_LIMITS_WORDS}})
    for (std::uint32_t k = 0; k < static_cast<std::uint32_t>(count); ++k)
      constants.push_back({base + k, words[base - CROWDIK_SPEC_RIG_INFO + k]});
  return constants;
}

// The order the kernel solves a chunk in (`order` in humanoid_solver.comp): within windows of
// kOrderWindow humanoids, by their iterations in the last frame, chain by chain in rig order
// (the legs first): the humanoids of a SIMD group run each chain until their slowest lane is
// done, so each chain's loop costs a group the most iterations any of its lanes needs, and
// lanes sorted on every chain's count at once finish each loop together. A sum of the counts
// mixes a left leg of 3 and a right of 20 with the reverse. Windows keep neighbours near each
// other in memory. Only the speed depends on this order: a humanoid's results never do. (How
// many leg iterations a group runs in each order: docs/PERFORMANCE.md.)
constexpr std::size_t kOrderWindow = 4096;
constexpr std::uint8_t kMaxCost = 63;
// A humanoid's counts in the costs buffer (layout.h): a byte per chain.
constexpr std::size_t kCostBytes = CROWDIK_HUMANOID_COST_WORDS * sizeof(std::uint32_t);
static_assert(kCostBytes == CROWDIK_MAX_RIG_CHAINS);

// The order of humanoids [first, first + size) (one window): a least-significant-first radix
// sort, one stable counting sort per chain, from the last chain to the first, each count taken
// up to kMaxCost. `cost` holds kCostBytes counts per humanoid of the chunk.
void OrderWindow(std::span<const std::uint8_t> cost, std::size_t chains, std::size_t first,
                 std::size_t size, std::uint32_t* order) {
  const auto count = [cost](std::uint32_t h, std::size_t c) {
    return std::min(cost[h * kCostBytes + c], kMaxCost);
  };
  for (std::size_t k = 0; k < size; ++k) order[k] = static_cast<std::uint32_t>(first + k);
  std::array<std::uint32_t, kOrderWindow> sorted;
  for (std::size_t c = chains; c-- > 0;) {
    std::array<std::uint32_t, kMaxCost + 2> next{};
    for (std::size_t k = 0; k < size; ++k) ++next[count(order[k], c) + 1u];
    if (next[count(order[0], c) + 1u] == size) continue;  // all alike: nothing moves
    for (std::uint32_t v = 0; v <= kMaxCost; ++v) next[v + 1] += next[v];
    for (std::size_t k = 0; k < size; ++k) sorted[next[count(order[k], c)]++] = order[k];
    std::copy_n(sorted.begin(), size, order);
  }
}

// The two pipelines of a rig with arms (CROWDIK_SPEC_ARM_IK): the full solve, and the one for
// humanoids whose arms are idle (no arm target weight above 0), which gives them the same bits
// without running the arms' FABRIK under a mask.
enum Pipeline : std::uint32_t { kFullPipeline, kIdleArmsPipeline };

std::vector<std::uint32_t> ArmChains(const Rig& rig) {
  std::vector<std::uint32_t> arms;
  for (std::uint32_t c = 0; c < rig.chains.size(); ++c)
    if (rig.chains[c].role == CROWDIK_ROLE_ARM) arms.push_back(c);
  return arms;
}

}  // namespace

struct HumanoidSolver::Impl {
  Context::Impl& c;
  Kernel kernel;
  RigWords rig_words;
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

  Impl(Context::Impl& context, const Rig& rig, const HumanoidSolverDesc& desc)
      : c(context),
        rig_words(WordsOf(rig)),
        limit_count(static_cast<std::uint32_t>(rig.limits.size())),
        poison_outputs(desc.poison_outputs),
        arm_chains(desc.idle_arms_pipeline ? ArmChains(rig) : std::vector<std::uint32_t>{}),
        local_size(desc.local_size),
        sizes{rig.joints.size(), rig.chains.size(),
              CROWDIK_HUMANOID_RECORD_WORDS(rig.joints.size(), rig.chains.size()) *
                  sizeof(std::uint32_t)} {}
  Error SetTerrain(const Terrain& t);
  std::uint32_t Order(const HumanoidBatch& batch, std::size_t first, std::size_t n);
  Error Solve(const HumanoidBatch& batch, const HumanoidOutput& output);
  Error Solve(const HumanoidBatch& batch, HumanoidRecords& records);
  Error MapHumanoids(std::size_t count, MappedHumanoids& mapped);

  // The bytes one humanoid takes in a per-humanoid buffer (every binding but kHeights).
  std::uint64_t HumanoidBytes(Binding binding) const;
  // A batch's four inputs: their bindings, their first bytes and their names for messages.
  struct Input {
    Binding binding;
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
  Error DispatchChunk(const PushConstants& grid, std::size_t first, std::uint32_t count,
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

Error HumanoidSolver::Impl::SetTerrain(const Terrain& t) {
  if (Error error = t.Validate()) return error;  // refused: the solver keeps its terrain
  terrain = nullptr;                             // until these heights are all on the device
  // Each sample with its neighbour in x (the last of a row: itself, never read as a neighbour).
  const std::vector<float>& heights = t.heights;
  if (Error e = kernel.Reserve(
          kHeights, std::max<std::uint64_t>(2 * heights.size() * sizeof(float), kMinBinding),
          false))
    return e;
  float* pairs = static_cast<float*>(kernel.Mapped(kHeights));
  for (std::size_t i = 0; i < heights.size(); ++i) {
    pairs[2 * i] = heights[i];
    pairs[2 * i + 1] = heights[(i + 1) % t.samples_x == 0 ? i : i + 1];
  }
  terrain = &t;
  samples_x = t.samples_x;
  samples_z = t.samples_z;
  return {};
}

// Writes the order of the chunk batch[first, first + n) into the order buffer: the humanoids
// whose arms are idle first (when there is a pipeline for them), then the others, each part by its
// last frame's counts (OrderWindow) where there are some. Returns the size of the first part.
std::uint32_t HumanoidSolver::Impl::Order(const HumanoidBatch& batch, std::size_t first,
                                          std::size_t n) {
  const std::size_t chains = batch.rig->chains.size();
  by_cost.resize(n);
  if (chains > 0 && last_cost.size() == batch.humanoids.size() * kCostBytes) {
    const auto cost =
        std::span<const std::uint8_t>(last_cost).subspan(first * kCostBytes, n * kCostBytes);
    for (std::size_t at = 0; at < n; at += kOrderWindow)
      OrderWindow(cost, chains, at, std::min(kOrderWindow, n - at), by_cost.data() + at);
  } else {
    for (std::size_t k = 0; k < n; ++k) by_cost[k] = static_cast<std::uint32_t>(k);
  }
  auto* order = static_cast<std::uint32_t*>(kernel.Mapped(kOrder));
  if (arm_chains.empty()) {
    std::copy(by_cost.begin(), by_cost.end(), order);
    return 0;
  }
  const HumanoidTarget* targets = batch.targets.data() + first * chains;
  arms_idle.resize(n);
  for (std::size_t h = 0; h < n; ++h)
    arms_idle[h] = std::none_of(
        arm_chains.begin(), arm_chains.end(),
        [t = targets + h * chains](std::uint32_t arm) { return t[arm].weight > 0.0f; });
  std::uint32_t idle = 0;
  for (std::uint32_t h : by_cost)
    if (arms_idle[h]) order[idle++] = h;
  std::uint32_t busy = idle;
  for (std::uint32_t h : by_cost)
    if (!arms_idle[h]) order[busy++] = h;
  return idle;
}

Error HumanoidSolver::Impl::Solve(const HumanoidBatch& batch, const HumanoidOutput& output) {
  timings = {};
  balance = {};
  if (Error error = CheckBatch(batch, &output)) return error;
  const std::size_t total = batch.humanoids.size();
  if (total == 0) return {};
  std::size_t chunk = 0;
  if (Error e = ChunkSize(chunk)) return e;
  next_cost.resize(total * kCostBytes);
  for (std::size_t first = 0; first < total; first += chunk) {
    const std::size_t n = std::min(chunk, total - first);
    if (Error e = SolveChunk(batch, first, n)) return e;
    ReadBackChunk(output, first, n);
  }
  FinishSolve(total);
  return {};
}

Error HumanoidSolver::Impl::Solve(const HumanoidBatch& batch, HumanoidRecords& records) {
  timings = {};
  balance = {};
  records = {};
  if (Error error = CheckBatch(batch, nullptr)) return error;
  const std::size_t n = batch.humanoids.size();
  if (n == 0) return {};
  std::size_t chunk = 0;
  if (Error e = ChunkSize(chunk)) return e;
  if (n > chunk)
    return {ErrorCode::kInvalidInput,
            "a batch solved in place holds at most " + std::to_string(chunk) +
                " humanoids (one chunk, max_mapped_humanoids()); this one has " +
                std::to_string(n) + ": solve it into a HumanoidOutput"};
  next_cost.resize(n * kCostBytes);
  if (Error e = SolveChunk(batch, 0, n)) return e;
  FinishSolve(n);
  records.records_ = static_cast<const unsigned char*>(kernel.Mapped(kRecords));
  records.count_ = n;
  records.record_bytes_ = sizes.record_bytes;
  records.joints_ = sizes.joints;
  records.chains_ = sizes.chains;
  return {};
}

Error HumanoidSolver::Impl::MapHumanoids(std::size_t count, MappedHumanoids& mapped) {
  mapped = {};
  std::size_t chunk = 0;
  if (Error e = ChunkSize(chunk)) return e;
  if (count > chunk)
    return {ErrorCode::kInvalidInput,
            "MapHumanoids of " + std::to_string(count) + " humanoids: the solver maps at most " +
                std::to_string(chunk) + " (one chunk, max_mapped_humanoids())"};
  if (Error e = ReserveChunk(count)) return e;
  mapped_count = count;
  mapped.humanoids = {static_cast<Humanoid*>(kernel.Mapped(kHumanoids)), count};
  mapped.locals = {static_cast<glm::quat*>(kernel.Mapped(kLocals)), count * sizes.joints};
  mapped.targets = {static_cast<HumanoidTarget*>(kernel.Mapped(kTargets)), count * sizes.chains};
  mapped.states = {static_cast<GroundState*>(kernel.Mapped(kStatesIn)), count};
  return {};
}

namespace {

// Whether bytes [data, data + bytes) share a byte with the mapped buffer of a binding.
bool Overlaps(const Kernel& kernel, std::uint32_t binding, const void* data, std::size_t bytes) {
  const auto* begin = static_cast<const unsigned char*>(data);
  const auto* mapped = static_cast<const unsigned char*>(kernel.Mapped(binding));
  return mapped != nullptr && bytes > 0 && begin < mapped + kernel.MappedBytes(binding) &&
         mapped < begin + bytes;
}

}  // namespace

Error HumanoidSolver::Impl::CheckBatch(const HumanoidBatch& batch,
                                       const HumanoidOutput* output) const {
  // The same object with the grid it had: a grid resized in place would read past the heights.
  if (batch.terrain == nullptr || batch.terrain != terrain || terrain->samples_x != samples_x ||
      terrain->samples_z != samples_z)
    return {ErrorCode::kInvalidInput,
            "batch.terrain is not the solver's terrain: the solver keeps the heights on the device "
            "(give the terrain to Create or SetTerrain, and SetTerrain again after changing them)"};
  if (Error error = output ? ValidateHumanoidBatch(batch, *output, TerrainHeights::kChecked)
                           : ValidateHumanoidInputs(batch, TerrainHeights::kChecked))
    return error;
  if (WordsOf(*batch.rig) != rig_words || batch.rig->limits.size() != limit_count)
    return {ErrorCode::kInvalidInput,
            "batch.rig is not the rig this solver was created for: a HumanoidSolver runs a kernel "
            "specialised for one rig (create one per rig)"};
  // A span that is a mapped buffer's own is not copied, and holds at most what MapHumanoids
  // handed out; one elsewhere in it would be copied onto itself, in pieces on several threads.
  for (const auto& [binding, data, name] : Inputs(batch)) {
    const std::uint64_t unit = HumanoidBytes(binding), bytes = batch.humanoids.size() * unit;
    const bool at_start = data == kernel.Mapped(binding);
    if (at_start ? bytes > mapped_count * unit : Overlaps(kernel, binding, data, bytes))
      return {ErrorCode::kInvalidInput,
              std::string(name) +
                  (at_start ? " starts at the solver's mapped inputs but holds more than the " +
                                  std::to_string(mapped_count) + " humanoids MapHumanoids gave"
                            : std::string(" points into the solver's mapped inputs other than at "
                                          "their start")) +
                  " (give MapHumanoids' spans, or arrays of your own)"};
  }
  return {};
}

// Chunks: as many humanoids as the largest per-humanoid buffer (the records) and a dispatch allow.
Error HumanoidSolver::Impl::ChunkSize(std::size_t& chunk) const {
  std::uint64_t per_humanoid = 0;
  for (std::uint32_t binding = kHumanoids; binding < kBindingCount; ++binding)
    per_humanoid = std::max(per_humanoid, HumanoidBytes(static_cast<Binding>(binding)));
  chunk = static_cast<std::size_t>(
      std::min<std::uint64_t>(kernel.max_buffer_bytes > kTexelPadding
                                  ? (kernel.max_buffer_bytes - kTexelPadding) / per_humanoid
                                  : 0,
                              kernel.max_invocations));
  if (chunk == 0)
    return {ErrorCode::kUnsupported, "one humanoid needs " + std::to_string(per_humanoid) +
                                         " bytes in a buffer, more than the " +
                                         std::to_string(kernel.max_buffer_bytes) +
                                         " bytes one storage buffer may hold on " + c.info.name};
  return {};
}

std::uint64_t HumanoidSolver::Impl::HumanoidBytes(Binding binding) const {
  switch (binding) {
    case kHumanoids:
      return sizeof(Humanoid);
    case kLocals:
      return sizes.joints * sizeof(glm::quat);
    case kTargets:
      return sizes.chains * sizeof(HumanoidTarget);
    case kStatesIn:
      return sizeof(GroundState);
    case kRecords:
      return sizes.record_bytes;
    case kOrder:
      return sizeof(std::uint32_t);
    case kCosts:
      return kCostBytes;
    default:
      return 0;  // kHeights: the terrain's, not a humanoid's
  }
}

std::array<HumanoidSolver::Impl::Input, 4> HumanoidSolver::Impl::Inputs(
    const HumanoidBatch& batch) {
  return {{{kHumanoids, batch.humanoids.data(), "batch.humanoids"},
           {kLocals, batch.locals.data(), "batch.locals"},
           {kTargets, batch.targets.data(), "batch.targets"},
           {kStatesIn, batch.states.data(), "batch.states"}}};
}

Error HumanoidSolver::Impl::SolveChunk(const HumanoidBatch& batch, std::size_t first,
                                       std::size_t n) {
  if (Error e = ReserveChunk(n)) return e;
  const std::uint32_t idle = UploadChunk(batch, first, n);
  return DispatchChunk({0, 0, terrain->Grid()}, first, static_cast<std::uint32_t>(n), idle);
}

Error HumanoidSolver::Impl::ReserveChunk(std::size_t n) {
  for (std::uint32_t binding = kHumanoids; binding < kBindingCount; ++binding)
    if (Error e = kernel.Reserve(
            binding,
            std::max<std::uint64_t>(n * HumanoidBytes(static_cast<Binding>(binding)), kMinBinding),
            ReadBack(binding)))
      return e;
  return {};
}

std::uint32_t HumanoidSolver::Impl::UploadChunk(const HumanoidBatch& batch, std::size_t first,
                                                std::size_t n) {
  const auto start = std::chrono::steady_clock::now();
  std::array<CopyJob, 4> uploads;
  std::size_t copies = 0;
  for (const auto& [binding, data, name] : Inputs(batch))
    if (data != kernel.Mapped(binding)) {  // not written in place (MapHumanoids)
      const std::uint64_t unit = HumanoidBytes(binding);
      uploads[copies++] = {kernel.Mapped(binding), static_cast<const char*>(data) + first * unit,
                           n * unit};
    }
  CopyOnAllCores(std::span(uploads.data(), copies));
  const std::uint32_t idle = Order(batch, first, n);
  if (poison_outputs) {  // a result the kernel did not write shows as NaN, never as stale data
    std::memset(kernel.Mapped(kRecords), 0xff, n * sizes.record_bytes);
  }
  timings.upload_ms += Milliseconds(start);
  return idle;
}

Error HumanoidSolver::Impl::DispatchChunk(const PushConstants& grid, std::size_t first,
                                          std::uint32_t count, std::uint32_t idle) {
  const auto start = std::chrono::steady_clock::now();
  PushConstants idle_push = grid, full_push = grid;
  idle_push.order_count = idle;
  full_push.order_first = idle;
  full_push.order_count = count - idle;
  std::vector<Kernel::Dispatch> dispatches;
  if (idle > 0) dispatches.push_back({kIdleArmsPipeline, idle, &idle_push});
  if (idle < count) dispatches.push_back({kFullPipeline, count - idle, &full_push});
  if (Error e = kernel.Run(dispatches)) return e;
  timings.dispatches += static_cast<std::uint32_t>(dispatches.size());
  timings.dispatch_ms += Milliseconds(start);
  ++timings.chunks;
  RememberCosts(first, count, idle);
  return {};
}

void HumanoidSolver::Impl::ReadBackChunk(const HumanoidOutput& output, std::size_t first,
                                         std::size_t n) {
  const auto start = std::chrono::steady_clock::now();
  // Each record's three parts into the caller's three arrays (layout.h,
  // CROWDIK_HUMANOID_RECORD_WORDS).
  const std::size_t joints = sizes.joints, chains = sizes.chains;
  const std::size_t pose_bytes = joints * sizeof(JointPose),
                    chain_bytes = chains * sizeof(ChainStatus);
  const RecordPart parts[] = {
      {output.poses.data() + first * joints, 0, pose_bytes},
      {output.chain_statuses.data() + first * chains, pose_bytes, chain_bytes},
      {output.statuses.data() + first, pose_bytes + chain_bytes, sizeof(HumanoidStatus)}};
  ScatterRecords(kernel.Mapped(kRecords), sizes.record_bytes, n, parts);
  timings.readback_ms += Milliseconds(start);
}

void HumanoidSolver::Impl::RememberCosts(std::size_t first, std::size_t n, std::size_t idle) {
  const auto start = std::chrono::steady_clock::now();
  const auto* costs = static_cast<const std::uint8_t*>(kernel.Mapped(kCosts));
  std::memcpy(next_cost.data() + first * kCostBytes, costs, n * kCostBytes);
  // The balance, workgroup by workgroup of each pipeline's part of the order.
  const auto* order = static_cast<const std::uint32_t*>(kernel.Mapped(kOrder));
  for (const auto& [begin, end] : {std::pair{std::size_t{0}, idle}, std::pair{idle, n}})
    for (std::size_t group = begin; group < end; group += local_size) {
      std::array<std::uint8_t, kCostBytes> most{};
      for (std::size_t k = group; k < std::min(end, group + local_size); ++k)
        for (std::size_t chain = 0; chain < sizes.chains; ++chain) {
          const std::uint8_t count = costs[order[k] * kCostBytes + chain];
          most[chain] = std::max(most[chain], count);
          balance.humanoid += count;
        }
      for (std::size_t chain = 0; chain < sizes.chains; ++chain) balance.workgroup += most[chain];
      ++balance.groups;
    }
  timings.readback_ms += Milliseconds(start);
}

void HumanoidSolver::Impl::FinishSolve(std::size_t total) {
  last_cost.swap(next_cost);
  balance.Finish(total);
}

std::span<const JointPose> HumanoidRecords::poses(std::size_t h) const {
  assert(h < count_);
  return {reinterpret_cast<const JointPose*>(records_ + h * record_bytes_), joints_};
}

std::span<const ChainStatus> HumanoidRecords::chain_statuses(std::size_t h) const {
  assert(h < count_);
  return {reinterpret_cast<const ChainStatus*>(records_ + h * record_bytes_ +
                                               joints_ * sizeof(JointPose)),
          chains_};
}

const HumanoidStatus& HumanoidRecords::status(std::size_t h) const {
  assert(h < count_);
  return *reinterpret_cast<const HumanoidStatus*>(
      records_ + h * record_bytes_ + joints_ * sizeof(JointPose) + chains_ * sizeof(ChainStatus));
}

HumanoidSolver::HumanoidSolver(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
HumanoidSolver::~HumanoidSolver() = default;

Error HumanoidSolver::Create(Context& context, const Rig& rig, const Terrain& terrain,
                             const HumanoidSolverDesc& desc,
                             std::unique_ptr<HumanoidSolver>& solver) {
  if (Error error = ValidateRig(rig)) return {error.code, "rig: " + error.message};
  if (Error error = terrain.Validate()) return error;
  const auto start = std::chrono::steady_clock::now();
  Context::Impl& c = context.impl();
  auto impl = std::make_unique<Impl>(c, rig, desc);
  std::vector<SpecConstant> full_constants = ConstantsOf(impl->rig_words);
  full_constants.push_back({CROWDIK_SPEC_RIG_LIMIT_COUNT, impl->limit_count});
  std::vector<SpecConstant> idle_constants = full_constants;
  full_constants.push_back({CROWDIK_SPEC_ARM_IK, 1});
  idle_constants.push_back({CROWDIK_SPEC_ARM_IK, 0});
  const std::span<const std::uint32_t> spirv =
      desc.int64_words && c.int64 ? std::span<const std::uint32_t>(kHumanoidSolverSpv)
                                  : std::span<const std::uint32_t>(kHumanoidSolver32Spv);
  const PipelineDesc pipelines[] = {{spirv, full_constants},
                                    {spirv, idle_constants}};  // kFullPipeline, kIdleArmsPipeline
  const std::uint32_t pipeline_count = impl->arm_chains.empty() ? 1 : 2;
  Error error =
      impl->kernel.Create(c, {std::span(pipelines, pipeline_count), kBindingNames, kTexelInputs,
                              sizeof(PushConstants), desc.local_size, desc.max_buffer_bytes});
  // The driver compiles a pipeline at its first dispatch (lavapipe: seconds for an unrolled
  // rig): run each here, for no humanoid, so that no Solve pays for it.
  for (std::uint32_t binding = 0; binding < kBindingCount && !error; ++binding)
    error = impl->kernel.Reserve(binding, kMinBinding, ReadBack(binding));
  const PushConstants none{};
  const Kernel::Dispatch warm_up[] = {{kFullPipeline, 1, &none}, {kIdleArmsPipeline, 1, &none}};
  if (!error) error = impl->kernel.Run(std::span(warm_up, pipeline_count));
  if (!error) error = impl->SetTerrain(terrain);
  if (error) return error;
  impl->creation_ms = Milliseconds(start);
  solver.reset(new HumanoidSolver(std::move(impl)));
  return {};
}

Error HumanoidSolver::SetTerrain(const Terrain& terrain) { return impl_->SetTerrain(terrain); }

Error HumanoidSolver::Solve(const HumanoidBatch& batch, const HumanoidOutput& output) {
  return impl_->Solve(batch, output);
}

Error HumanoidSolver::Solve(HumanoidSession& session, const HumanoidFrame& frame,
                            const HumanoidOutput& output) {
  if (Error error = impl_->Solve(session.Batch(frame), output)) return error;
  return session.Advance(output.statuses);
}

Error HumanoidSolver::MapHumanoids(std::size_t count, MappedHumanoids& mapped) {
  return impl_->MapHumanoids(count, mapped);
}

std::size_t HumanoidSolver::max_mapped_humanoids() const {
  std::size_t chunk = 0;
  return impl_->ChunkSize(chunk) ? 0 : chunk;
}

Error HumanoidSolver::Solve(const HumanoidBatch& batch, HumanoidRecords& records) {
  return impl_->Solve(batch, records);
}

const SolveTimings& HumanoidSolver::last_timings() const { return impl_->timings; }

const IterationBalance& HumanoidSolver::last_iteration_balance() const { return impl_->balance; }

double HumanoidSolver::creation_ms() const { return impl_->creation_ms; }

}  // namespace crowdik::vk
