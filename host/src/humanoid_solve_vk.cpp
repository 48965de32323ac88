// A Solve of the humanoid solver on a Vulkan device (humanoid_solver_impl.h), stage by stage:
// the batch's checks, then chunk by chunk its upload and order, the dispatches and the read
// back of the records and the iterations that order the next frame.
#include "humanoid_solver_impl.h"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <span>
#include <string>

namespace crowdik::vk {

using namespace humanoid;

namespace {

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

// Whether bytes [data, data + bytes) share a byte with the mapped buffer of a binding.
bool Overlaps(const Kernel& kernel, std::uint32_t binding, const void* data, std::size_t bytes) {
  const auto* begin = static_cast<const unsigned char*>(data);
  const auto* mapped = static_cast<const unsigned char*>(kernel.Mapped(binding));
  return mapped != nullptr && bytes > 0 && begin < mapped + kernel.MappedBytes(binding) &&
         mapped < begin + bytes;
}

}  // namespace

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

Error HumanoidSolver::Impl::SolveChunk(const HumanoidBatch& batch, std::size_t first,
                                       std::size_t n) {
  if (Error e = ReserveChunk(n)) return e;
  const std::uint32_t idle = UploadChunk(batch, first, n);
  return DispatchChunk({0, 0, terrain->Grid()}, first, static_cast<std::uint32_t>(n), idle);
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

}  // namespace crowdik::vk
