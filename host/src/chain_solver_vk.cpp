// The chain solver on a Vulkan device: seven storage buffers (layout.h) and the kernel
// shaders/chain_solver.comp, generic and built for each shape of ChainSolverDesc::shapes; per
// chunk of chains, one dispatch per shape present (more for long solves), in one submission.
#include "kernel.h"

#include <chain_solver.spv.h>
#include <chain_solver_shaped.spv.h>
#include <chain_solver_shaped_32.spv.h>
#include <parallel.h>

#include <algorithm>
#include <array>
#include <bit>
#include <chrono>
#include <cstring>
#include <vector>

namespace crowdik::vk {

namespace {

// Buffer bindings of shaders/chain_solver.comp, in binding order.
// kPoses and kStatuses are the generic kernel's outputs, kRecords the shaped kernels'
// (CROWDIK_CHAIN_RECORD_WORDS, layout.h).
enum Binding : std::uint32_t {
  kChains,
  kJoints,
  kLimits,
  kPoses,
  kStatuses,
  kOrder,
  kRecords,
  kBindingCount
};
constexpr const char* kBindingNames[kBindingCount] = {"the chains",
                                                      "the joints",
                                                      "the joint limits",
                                                      "the output poses",
                                                      "the chain statuses",
                                                      "the chain order",
                                                      "the shaped chains' output records"};
constexpr std::uint64_t kRecordSize[kBindingCount] = {sizeof(Chain),
                                                      sizeof(Joint),
                                                      sizeof(JointLimit),
                                                      sizeof(JointPose),
                                                      sizeof(ChainStatus),
                                                      sizeof(std::uint32_t),
                                                      1};

// The inputs the shaped kernel reads as texel buffers (kernel.h).
constexpr std::uint32_t kTexelInputs = 1u << kChains | 1u << kJoints | 1u << kLimits;
// The address space the build of one pipeline of the kernel may take in the driver, checked
// under an address-space limit (address_space.h): lavapipe's peak for the largest shape,
// with room to spare.
constexpr std::uint64_t kBuildBytes = std::uint64_t{32} << 20;

struct PushConstants {  // `Dispatch` in the kernel
  std::uint32_t order_first;
  std::uint32_t order_count;
  std::uint32_t joint_base;
  std::uint32_t limit_count;
  std::uint32_t iteration_begin;
  std::uint32_t iteration_end;
  std::uint32_t record_first;  // in blocks of block_words
  std::uint32_t limit_base;    // the batch's first limit record in the limit buffer
};

// Iterations one dispatch may run for chains of up to `joints` joints, so that no SIMD group
// exceeds CROWDIK_LOOP_TRIP_BUDGET loop trips (layout.h). Per iteration the kernel's loops make
// at most 3 * joints + 4 trips (AlignToPole, BackwardReach, ForwardReach, each entered once even
// with every lane done, and the iteration loop itself); the rest of a solve (Validate, Setup,
// Rotations, CarryTail, BlendWithInput, the stores) at most 16 * joints.
std::uint32_t IterationsPerDispatch(std::uint32_t joints) {
  return std::max(1u, (CROWDIK_LOOP_TRIP_BUDGET - 16u * joints) / (3u * joints + 4u));
}

// Specialisation constant ids of the shaped build (shaders/chain_solver.comp).
constexpr std::uint32_t kShapeJointsId = 1, kShapeEffectorId = 2;
constexpr std::uint32_t kShapeSide = CROWDIK_MAX_SHAPE_JOINTS + 1;  // of the pipeline table
static_assert(CROWDIK_MAX_ITERATIONS == 1024,
              "IterationClass gives caps up to 1024 the classes 1 .. 12");
static_assert(CROWDIK_MAX_SHAPE_JOINTS * (CROWDIK_MAX_SHAPE_JOINTS - 1) / 2 + 1 <= 255,
              "every pipeline's index fits a byte (Impl::pipeline_of_chain)");

// Within a pipeline's run the chains are ordered by how they are likely to iterate, so that the
// 8 chains of a SIMD group, which runs until its slowest chain is done, tend to finish together:
// first the chains whose target lies beyond their reach (they stretch without iterating), then
// by the iterations each ran in the last Solve of a batch of the same size (a frame of the same
// chains), or else by iteration cap. Only the speed depends on this order, never a result. A
// frame's chains iterate about as often as they did the frame before, so the last count
// predicts a group's slowest chain better than the cap does; windows keep neighbours near each
// other in memory (how many iterations a group runs in each order: docs/PERFORMANCE.md).
constexpr std::uint32_t kMostCounted = 63;  // iterations counted up to this in the order
// 0 (beyond reach), and 1 + the last count (up to kMostCounted) or 1 + bit_width(cap) (caps up
// to 1024: 1 .. 12).
constexpr std::uint32_t kIterationClasses = kMostCounted + 2;
constexpr std::size_t kOrderWindow = 1024;
bool BeyondReach(std::span<const Joint> joints, const Chain& chain) {
  if (chain.joint_count < 2)
    return false;  // ValidateBatch kept the chain's joints inside the batch
  const Joint* joint = joints.data() + chain.joint_offset;
  const std::uint32_t effector = std::min(chain.effector, chain.joint_count - 1);
  float reach = 0.0f;
  for (std::uint32_t k = 0; k < effector; ++k)
    reach += glm::length(joint[k + 1].position_ws - joint[k].position_ws);
  return glm::length(chain.target_position_ws - joint[0].position_ws) > reach;
}
// `last`: the chain's iterations in the last frame, or a negative number where there is none.
std::uint32_t IterationClass(std::span<const Joint> joints, const Chain& chain, int last) {
  if (BeyondReach(joints, chain)) return 0;
  if (last >= 0) return 1 + std::min<std::uint32_t>(static_cast<std::uint32_t>(last), kMostCounted);
  return 1 + static_cast<std::uint32_t>(std::bit_width(
                 std::min<std::uint32_t>(chain.max_iterations, CROWDIK_MAX_ITERATIONS)));
}

// One past the chain's last joint, without overflow.
std::uint64_t JointEnd(const Chain& chain) {
  return std::uint64_t{chain.joint_offset} + chain.joint_count;
}

std::string CheckShapes(std::span<const ChainShape> shapes) {
  for (std::size_t k = 0; k < shapes.size(); ++k) {
    const ChainShape& s = shapes[k];
    const std::string name = "shapes[" + std::to_string(k) + "]";
    if (s.joint_count < 2 || s.joint_count > CROWDIK_MAX_SHAPE_JOINTS)
      return name + ": joint_count " + std::to_string(s.joint_count) + " is outside 2 .. " +
             std::to_string(CROWDIK_MAX_SHAPE_JOINTS) + " (CROWDIK_MAX_SHAPE_JOINTS)";
    if (s.effector < 1 || s.effector >= s.joint_count)
      return name + ": effector " + std::to_string(s.effector) +
             " is outside 1 .. joint_count - 1 (" + std::to_string(s.joint_count - 1) + ")";
    for (std::size_t j = 0; j < k; ++j)
      if (shapes[j].joint_count == s.joint_count && shapes[j].effector == s.effector)
        return name + " repeats shapes[" + std::to_string(j) + "]";
  }
  return {};
}

}  // namespace

struct ChainSolver::Impl {
  Context::Impl& c;
  Kernel kernel;
  // The pipeline of each shape, by joint_count * kShapeSide + effector; 0 (the generic
  // kernel) for a shape without one.
  std::vector<std::uint32_t> pipeline_of = std::vector<std::uint32_t>(kShapeSide * kShapeSide, 0);
  std::uint32_t pipeline_count = 1;
  std::vector<std::uint32_t> shape_joints = {0};  // of each pipeline; 0: the generic kernel
  std::uint32_t block_words = 8;                  // the shaped kernels' store (CROWDIK_INT64)
  std::uint64_t most_record_bytes = 0;            // of the shapes
  // A chunk's chains: each one's pipeline and iteration class, and their indices by pipeline.
  std::vector<std::uint8_t> pipeline_of_chain, class_of_chain;
  // Each chain's iterations (up to kMostCounted) in the last Solve, to order the next batch of
  // the same size by them (written once every chunk is solved).
  std::vector<std::uint8_t> last_iterations;
  std::vector<std::uint32_t> by_pipeline, order, place_of_chain;  // place_of_chain: in order
  std::vector<CopyJob> readbacks;  // a chunk's runs of adjacent generic chains' statuses and poses
  SolveTimings timings;
  double creation_ms = 0.0;
  bool poison_outputs = false;

  // One chunk of a Solve: the chains [first, last) of the batch, the joint_count joints from
  // joint_base on that they reference and, when the batch's limits do not fit one buffer
  // (limits_whole false), the limits [limit_first, limit_end) that those joints index. Per
  // pipeline p: its run [run_first[p], run_first[p + 1])
  // of the order buffer, the longest chain and the highest iteration cap in it, and the first
  // block of its records (record_bytes in all).
  struct Chunk {
    std::size_t first = 0, last = 0;
    std::uint64_t joint_base = 0, joint_count = 0;
    std::uint64_t limit_first = 0, limit_end = 0;
    std::vector<std::uint32_t> run_first, most_joints, most_iterations, record_first;
    std::uint64_t record_bytes = 0;
    std::size_t chains() const { return last - first; }
  };

  explicit Impl(Context::Impl& context, bool poison) : c(context), poison_outputs(poison) {}
  std::uint32_t PipelineOf(const Chain& chain) const {
    return chain.joint_count < kShapeSide && chain.effector < kShapeSide
               ? pipeline_of[chain.joint_count * kShapeSide + chain.effector]
               : 0;
  }
  // At least one record: a binding of size 0 is not allowed.
  Error Reserve(Binding binding, std::uint64_t records) {
    return kernel.Reserve(binding, std::max<std::uint64_t>(records, 1) * kRecordSize[binding],
                          binding == kPoses || binding == kStatuses || binding == kRecords);
  }
  Error Solve(const ChainBatch& batch, const ChainOutput& output);
  std::uint64_t BufferRoom() const;
  Error PlanChunk(const ChainBatch& batch, std::size_t first, bool limits_whole,
                  Chunk& chunk) const;
  Error UploadChunk(const ChainBatch& batch, bool limits_whole, const Chunk& chunk);
  void ClassifyChunk(const ChainBatch& batch, Chunk& chunk);
  void OrderChunk(const Chunk& chunk);
  Error ReserveRecords(Chunk& chunk);
  void PoisonOutputs(const Chunk& chunk);
  Error DispatchChunk(const ChainBatch& batch, const Chunk& chunk);
  void ReadBackChunk(const ChainBatch& batch, const ChainOutput& output, const Chunk& chunk);
  void ReadBackGeneric(const ChainBatch& batch, const ChainOutput& output, const Chunk& chunk);
  void ReadBackShaped(const ChainBatch& batch, const ChainOutput& output, const Chunk& chunk) const;
};

Error ChainSolver::Impl::Solve(const ChainBatch& batch, const ChainOutput& output) {
  timings = {};
  if (Error error = ValidateBatch(batch, output)) return error;
  if (batch.chains.empty()) return {};
  // The limit array goes up once when one buffer holds it, else each chunk's part of it.
  const bool limits_whole = batch.limits.size_bytes() <= BufferRoom();
  if (limits_whole) {
    if (Error e = Reserve(kLimits, batch.limits.size())) return e;
    if (!batch.limits.empty())
      std::memcpy(kernel.Mapped(kLimits), batch.limits.data(), batch.limits.size_bytes());
  }
  for (std::size_t first = 0; first < batch.chains.size();) {
    Chunk chunk;
    if (Error e = PlanChunk(batch, first, limits_whole, chunk)) return e;
    if (Error e = UploadChunk(batch, limits_whole, chunk)) return e;
    ClassifyChunk(batch, chunk);
    OrderChunk(chunk);
    if (Error e = ReserveRecords(chunk)) return e;
    if (poison_outputs) PoisonOutputs(chunk);
    if (Error e = DispatchChunk(batch, chunk)) return e;
    ReadBackChunk(batch, output, chunk);
    ++timings.chunks;
    first = chunk.last;
  }
  last_iterations.resize(batch.chains.size());
  for (std::size_t k = 0; k < batch.chains.size(); ++k)
    last_iterations[k] =
        static_cast<std::uint8_t>(std::min(output.statuses[k].iterations, kMostCounted));
  return {};
}

// The bytes one buffer may hold: the buffer limit less the texel padding.
std::uint64_t ChainSolver::Impl::BufferRoom() const {
  return kernel.max_buffer_bytes - std::min<std::uint64_t>(kernel.max_buffer_bytes, kTexelPadding);
}

// Makes `chunk` the chains from `first` on: as many as fit the buffer limit (less the texel
// padding) and one dispatch's workgroup count, and unless `limits_whole`, whose limits (the
// span of the limit array their joints index) fit it too. Fails when chain `first` alone does
// not fit.
Error ChainSolver::Impl::PlanChunk(const ChainBatch& batch, std::size_t first, bool limits_whole,
                                   Chunk& chunk) const {
  const std::uint64_t room = BufferRoom();
  const std::uint64_t max_limits = room / sizeof(JointLimit);
  const std::uint64_t max_chains = std::min(
      room / std::max<std::uint64_t>(sizeof(Chain), most_record_bytes), kernel.max_invocations);
  const std::uint64_t max_joints = room / std::max(sizeof(Joint), sizeof(JointPose));
  const std::uint64_t joint_base = batch.chains[first].joint_offset;
  std::size_t last = first;  // one past the chunk's last chain
  // The limits the chunk's joints index, [limit_first, limit_end) (none: empty at the batch's
  // end), when the limit array goes up in parts.
  std::uint64_t limit_first = batch.limits.size(), limit_end = 0;
  bool limits_fit = true;
  while (last < batch.chains.size() && last - first < max_chains &&
         JointEnd(batch.chains[last]) - joint_base <= max_joints) {
    if (!limits_whole) {
      std::uint64_t lo = limit_first, end = limit_end;
      const Chain& chain = batch.chains[last];
      for (std::uint64_t j = chain.joint_offset; j < JointEnd(chain); ++j) {
        const std::uint32_t limit = batch.joints[j].limit;
        if (limit >= batch.limits.size()) continue;  // none, or a chain the solve flags INVALID
        lo = std::min<std::uint64_t>(lo, limit);
        end = std::max<std::uint64_t>(end, std::uint64_t{limit} + 1);
      }
      if (end > lo && end - lo > max_limits) {
        limits_fit = last > first;
        break;
      }
      limit_first = lo;
      limit_end = end;
    }
    ++last;
  }
  if (!limits_fit)
    return {ErrorCode::kUnsupported,
            "chain " + std::to_string(first) +
                "'s joints index joint limits further apart than one storage buffer of " +
                std::to_string(kernel.max_buffer_bytes) + " bytes holds on " + c.info.name +
                " (a chunk uploads the span of the limit array its chains index)"};
  if (last == first)
    return {ErrorCode::kUnsupported, "chain " + std::to_string(first) + " has " +
                                         std::to_string(batch.chains[first].joint_count) +
                                         " joints, more than one storage buffer of " +
                                         std::to_string(kernel.max_buffer_bytes) +
                                         " bytes holds on " + c.info.name};
  chunk.first = first;
  chunk.last = last;
  chunk.joint_base = joint_base;
  chunk.joint_count = JointEnd(batch.chains[last - 1]) - joint_base;
  chunk.limit_first = limit_end > limit_first ? limit_first : 0;
  chunk.limit_end = limit_end > limit_first ? limit_end : 0;
  return {};
}

// Reserves the chunk's buffers (but the records') and copies its chains, joints and, unless
// `limits_whole`, its limits in.
Error ChainSolver::Impl::UploadChunk(const ChainBatch& batch, bool limits_whole,
                                     const Chunk& chunk) {
  for (const auto& [binding, records] :
       {std::pair{kChains, chunk.chains()}, std::pair{kStatuses, chunk.chains()},
        std::pair{kOrder, chunk.chains()}, std::pair{kJoints, chunk.joint_count},
        std::pair{kPoses, chunk.joint_count}})
    if (Error e = Reserve(binding, records)) return e;
  const std::uint64_t limits = chunk.limit_end - chunk.limit_first;
  if (!limits_whole)
    if (Error e = Reserve(kLimits, limits)) return e;
  const auto start = std::chrono::steady_clock::now();
  std::vector<CopyJob> uploads = {
      {kernel.Mapped(kChains), batch.chains.data() + chunk.first, chunk.chains() * sizeof(Chain)},
      {kernel.Mapped(kJoints), batch.joints.data() + chunk.joint_base,
       chunk.joint_count * sizeof(Joint)}};
  if (!limits_whole && limits > 0)
    uploads.push_back({kernel.Mapped(kLimits), batch.limits.data() + chunk.limit_first,
                       limits * sizeof(JointLimit)});
  CopyOnAllCores(uploads);
  timings.upload_ms += Milliseconds(start);
  return {};
}

// Finds each chain's pipeline and iteration class (pipeline_of_chain, class_of_chain) and, per
// pipeline, where its run starts, its longest chain and its highest iteration cap: these two
// decide how many dispatches the run takes (one, unless long chains iterate long).
// One pass in batch order, the chains and their joints read once, front to back: found in
// pipeline order instead (every 7th chain for 7 shapes), the reads would jump through memory
// (docs/PERFORMANCE.md).
void ChainSolver::Impl::ClassifyChunk(const ChainBatch& batch, Chunk& chunk) {
  std::vector<std::uint32_t>& run_first = chunk.run_first;
  run_first.assign(pipeline_count + 1, 0);
  chunk.most_joints.assign(pipeline_count, 0);
  chunk.most_iterations.assign(pipeline_count, 0);
  pipeline_of_chain.resize(chunk.chains());
  class_of_chain.resize(chunk.chains());
  for (std::size_t k = chunk.first; k < chunk.last; ++k) {
    const Chain& chain = batch.chains[k];
    const std::uint32_t p = PipelineOf(chain);
    pipeline_of_chain[k - chunk.first] = static_cast<std::uint8_t>(p);
    class_of_chain[k - chunk.first] = static_cast<std::uint8_t>(IterationClass(
        batch.joints, chain,
        last_iterations.size() == batch.chains.size() ? int{last_iterations[k]} : -1));
    ++run_first[p + 1];
    chunk.most_joints[p] = std::max(chunk.most_joints[p], chain.joint_count);
    chunk.most_iterations[p] =
        std::max(chunk.most_iterations[p],
                 std::min<std::uint32_t>(chain.max_iterations, CROWDIK_MAX_ITERATIONS));
  }
  for (std::uint32_t p = 0; p < pipeline_count; ++p) run_first[p + 1] += run_first[p];
}

// Writes the order buffer: the chunk's chains by pipeline (a counting sort of their indices),
// then by iteration class within windows of each pipeline's run; place_of_chain: the inverse.
void ChainSolver::Impl::OrderChunk(const Chunk& chunk) {
  const std::vector<std::uint32_t>& run_first = chunk.run_first;
  by_pipeline.resize(chunk.chains());
  std::vector<std::uint32_t> next(run_first.begin(), run_first.end() - 1);
  for (std::size_t k = 0; k < chunk.chains(); ++k)
    by_pipeline[next[pipeline_of_chain[k]]++] = static_cast<std::uint32_t>(k);
  order.resize(chunk.chains());
  place_of_chain.resize(chunk.chains());
  for (std::uint32_t p = 0; p < pipeline_count; ++p)
    for (std::size_t window = run_first[p]; window < run_first[p + 1]; window += kOrderWindow) {
      const std::size_t end = std::min<std::size_t>(run_first[p + 1], window + kOrderWindow);
      std::array<std::uint32_t, kIterationClasses + 1> place{};
      for (std::size_t k = window; k < end; ++k) ++place[class_of_chain[by_pipeline[k]] + 1u];
      for (std::uint32_t i = 0; i < kIterationClasses; ++i) place[i + 1] += place[i];
      for (std::size_t k = window; k < end; ++k) {
        const std::size_t at = window + place[class_of_chain[by_pipeline[k]]]++;
        order[at] = by_pipeline[k];
        place_of_chain[by_pipeline[k]] = static_cast<std::uint32_t>(at);
      }
    }
  std::memcpy(kernel.Mapped(kOrder), order.data(), order.size() * sizeof(std::uint32_t));
}

// Lays each shaped pipeline's run of records out, one after the other (in blocks), and
// reserves the records' buffer.
Error ChainSolver::Impl::ReserveRecords(Chunk& chunk) {
  std::vector<std::uint32_t>& record_first = chunk.record_first;
  record_first.assign(pipeline_count + 1, 0);
  for (std::uint32_t p = 1; p < pipeline_count; ++p)
    record_first[p + 1] =
        record_first[p] + (chunk.run_first[p + 1] - chunk.run_first[p]) *
                              (CROWDIK_CHAIN_RECORD_WORDS(shape_joints[p]) / block_words);
  chunk.record_bytes =
      std::uint64_t{record_first[pipeline_count]} * block_words * sizeof(std::uint32_t);
  return Reserve(kRecords, chunk.record_bytes);
}

// Fills the chunk's outputs with NaN: a result the kernel did not write shows as NaN, never as
// stale data.
void ChainSolver::Impl::PoisonOutputs(const Chunk& chunk) {
  std::memset(kernel.Mapped(kPoses), 0xff, chunk.joint_count * sizeof(JointPose));
  std::memset(kernel.Mapped(kStatuses), 0xff, chunk.chains() * sizeof(ChainStatus));
  std::memset(kernel.Mapped(kRecords), 0xff, chunk.record_bytes);
}

// Runs each pipeline's run of the chunk, in as many dispatches as its iterations need
// (IterationsPerDispatch), all in one submission, and waits for them.
Error ChainSolver::Impl::DispatchChunk(const ChainBatch& batch, const Chunk& chunk) {
  const std::vector<std::uint32_t>& run_first = chunk.run_first;
  std::vector<PushConstants> pushes;
  std::vector<Kernel::Dispatch> dispatches;  // their push constants pointed at once all are made
  for (std::uint32_t p = 0; p < pipeline_count; ++p) {
    if (run_first[p + 1] == run_first[p]) continue;
    const std::uint32_t step = IterationsPerDispatch(chunk.most_joints[p]);
    std::uint32_t begin = 0;
    do {
      pushes.push_back({run_first[p], run_first[p + 1] - run_first[p],
                        static_cast<std::uint32_t>(chunk.joint_base),
                        static_cast<std::uint32_t>(batch.limits.size()), begin, begin + step,
                        chunk.record_first[p], static_cast<std::uint32_t>(chunk.limit_first)});
      dispatches.push_back({p, pushes.back().order_count, nullptr});
      begin += step;
    } while (begin < chunk.most_iterations[p]);
  }
  for (std::size_t k = 0; k < pushes.size(); ++k) dispatches[k].push = &pushes[k];
  const auto start = std::chrono::steady_clock::now();
  if (Error e = kernel.Run(dispatches)) return e;
  timings.dispatches += static_cast<std::uint32_t>(dispatches.size());
  timings.dispatch_ms += Milliseconds(start);
  return {};
}

// Copies the chunk's results into the caller's poses and statuses.
void ChainSolver::Impl::ReadBackChunk(const ChainBatch& batch, const ChainOutput& output,
                                      const Chunk& chunk) {
  const auto start = std::chrono::steady_clock::now();
  ReadBackGeneric(batch, output, chunk);
  ReadBackShaped(batch, output, chunk);
  timings.readback_ms += Milliseconds(start);
}

// The generic kernel's chains' statuses and poses. Poses come back only for joints a chain
// references: runs of adjacent chains of the generic kernel are copied in one go, and joints
// between chains keep what the caller had there.
void ChainSolver::Impl::ReadBackGeneric(const ChainBatch& batch, const ChainOutput& output,
                                        const Chunk& chunk) {
  const std::size_t first = chunk.first, last = chunk.last;
  readbacks.clear();
  const auto* poses = static_cast<const JointPose*>(kernel.Mapped(kPoses));
  const auto* statuses = static_cast<const ChainStatus*>(kernel.Mapped(kStatuses));
  for (std::size_t run = first; run < last;) {
    std::size_t end = run + 1;
    if (pipeline_of_chain[run - first] == 0) {
      while (end < last && pipeline_of_chain[end - first] == 0 &&
             batch.chains[end].joint_offset == JointEnd(batch.chains[end - 1]))
        ++end;
      const std::uint64_t begin_joint = batch.chains[run].joint_offset;
      readbacks.push_back({output.poses.data() + begin_joint,
                           poses + (begin_joint - chunk.joint_base),
                           (JointEnd(batch.chains[end - 1]) - begin_joint) * sizeof(JointPose)});
      readbacks.push_back({output.statuses.data() + run, statuses + (run - first),
                           (end - run) * sizeof(ChainStatus)});
    }
    run = end;
  }
  CopyOnAllCores(readbacks);
}

// The shaped chains' records (CROWDIK_CHAIN_RECORD_WORDS), in batch order: the caller's arrays
// are written front to back, not scattered in the order of the order buffer.
void ChainSolver::Impl::ReadBackShaped(const ChainBatch& batch, const ChainOutput& output,
                                       const Chunk& chunk) const {
  std::vector<const char*> run_records(pipeline_count);
  std::vector<std::size_t> run_record_bytes(pipeline_count);
  for (std::uint32_t p = 1; p < pipeline_count; ++p) {
    run_record_bytes[p] = CROWDIK_CHAIN_RECORD_WORDS(shape_joints[p]) * sizeof(std::uint32_t);
    run_records[p] = static_cast<const char*>(kernel.Mapped(kRecords)) +
                     std::size_t{chunk.record_first[p]} * block_words * sizeof(std::uint32_t);
  }
  const auto copy_records = [&](std::size_t begin, std::size_t count) {
    for (std::size_t k = begin; k < begin + count; ++k) {
      const std::uint32_t p = pipeline_of_chain[k];
      if (p == 0) continue;
      const char* record =
          run_records[p] + (place_of_chain[k] - chunk.run_first[p]) * run_record_bytes[p];
      const std::size_t pose_bytes = shape_joints[p] * sizeof(JointPose);
      std::memcpy(output.poses.data() + batch.chains[chunk.first + k].joint_offset, record,
                  pose_bytes);
      std::memcpy(output.statuses.data() + chunk.first + k, record + pose_bytes,
                  sizeof(ChainStatus));
    }
  };
  detail::ParallelFor(chunk.chains(), chunk.record_bytes > kCopySplitAbove ? 0u : 1u, copy_records);
}

ChainSolver::ChainSolver(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
ChainSolver::~ChainSolver() = default;

Error ChainSolver::Create(Context& context, const ChainSolverDesc& desc,
                          std::unique_ptr<ChainSolver>& solver) {
  if (Error error = InvalidInput(CheckShapes(desc.shapes))) return error;
  const auto start = std::chrono::steady_clock::now();
  Context::Impl& c = context.impl();
  auto impl = std::make_unique<Impl>(c, desc.poison_outputs);
  // Pipeline 0: the generic kernel; 1 + s: shape s.
  std::vector<std::array<SpecConstant, 2>> constants;
  std::vector<PipelineDesc> pipelines{{kChainSolverSpv, {}}};
  const bool int64 = desc.int64_words && c.int64;
  const std::span<const std::uint32_t> shaped =
      int64 ? std::span<const std::uint32_t>(kChainSolverShapedSpv)
            : std::span<const std::uint32_t>(kChainSolverShaped32Spv);
  impl->block_words = int64 ? 8 : 4;
  for (const ChainShape& shape : desc.shapes) {
    constants.push_back({SpecConstant{kShapeJointsId, shape.joint_count},
                         SpecConstant{kShapeEffectorId, shape.effector}});
    impl->shape_joints.push_back(shape.joint_count);
    impl->most_record_bytes = std::max<std::uint64_t>(
        impl->most_record_bytes,
        CROWDIK_CHAIN_RECORD_WORDS(shape.joint_count) * sizeof(std::uint32_t));
  }
  for (std::size_t s = 0; s < desc.shapes.size(); ++s) {
    pipelines.push_back({shaped, constants[s]});
    impl->pipeline_of[desc.shapes[s].joint_count * kShapeSide + desc.shapes[s].effector] =
        static_cast<std::uint32_t>(s + 1);
  }
  Error error = impl->kernel.Create(
      c, {pipelines, kBindingNames, kTexelInputs, sizeof(PushConstants), desc.local_size,
          desc.max_buffer_bytes, "the chain kernel", kBuildBytes});
  impl->pipeline_count = static_cast<std::uint32_t>(pipelines.size());
  // The driver compiles a pipeline at its first dispatch (lavapipe does, longer for a shaped
  // kernel than the generic one): run each here, for no chain, so that no Solve pays.
  for (std::uint32_t binding = 0; binding < kBindingCount && !error; ++binding)
    error = impl->Reserve(static_cast<Binding>(binding), 1);
  const PushConstants none{};
  std::vector<Kernel::Dispatch> warm_up;
  for (std::uint32_t p = 0; p < impl->pipeline_count; ++p) warm_up.push_back({p, 1, &none});
  if (!error) error = impl->kernel.Run(warm_up);
  if (error) return error;
  impl->creation_ms = Milliseconds(start);
  solver.reset(new ChainSolver(std::move(impl)));
  return {};
}

Error ChainSolver::Solve(const ChainBatch& batch, const ChainOutput& output) {
  return impl_->Solve(batch, output);
}

double ChainSolver::creation_ms() const { return impl_->creation_ms; }

const SolveTimings& ChainSolver::last_timings() const { return impl_->timings; }

}  // namespace crowdik::vk
