// The chain solver on a Vulkan device: five storage buffers (layout.h) and the kernel
// shaders/chain_solver.comp, one dispatch per chunk of chains.
#include "kernel.h"

#include <chain_solver.spv.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <vector>

namespace crowdik::vk {

namespace {

// Buffer bindings of shaders/chain_solver.comp, in binding order.
enum Binding : std::uint32_t { kChains, kJoints, kLimits, kPoses, kStatuses, kBindingCount };
constexpr const char* kBindingNames[kBindingCount] = {"the chains", "the joints", "the joint limits",
                                                      "the output poses", "the chain statuses"};
constexpr std::uint64_t kRecordSize[kBindingCount] = {sizeof(Chain), sizeof(Joint),
                                                       sizeof(JointLimit), sizeof(JointPose),
                                                       sizeof(ChainStatus)};

struct PushConstants {  // `Dispatch` in the kernel
  std::uint32_t chain_count;
  std::uint32_t joint_base;
  std::uint32_t limit_count;
  std::uint32_t iteration_begin;
  std::uint32_t iteration_end;
};

// Iterations one dispatch may run for chains of up to `joints` joints, so that no SIMD group
// exceeds CROWDIK_LOOP_TRIP_BUDGET loop trips (layout.h). Per iteration the kernel's loops make
// at most 3 * joints + 4 trips (AlignToPole, BackwardReach, ForwardReach, each entered once even
// with every lane done, and the iteration loop itself); the rest of a solve (Validate, Setup,
// Rotations, CarryTail, BlendWithInput, the stores) at most 16 * joints.
std::uint32_t IterationsPerDispatch(std::uint32_t joints) {
  return std::max(1u, (CROWDIK_LOOP_TRIP_BUDGET - 16u * joints) / (3u * joints + 4u));
}

}  // namespace

struct ChainSolver::Impl {
  Context::Impl& c;
  Kernel kernel;
  SolveTimings timings;
  bool poison_outputs = false;

  explicit Impl(Context::Impl& context, bool poison) : c(context), poison_outputs(poison) {}
  // At least one record: a binding of size 0 is not allowed.
  Error Reserve(Binding binding, std::uint64_t records) {
    return kernel.Reserve(binding, std::max<std::uint64_t>(records, 1) * kRecordSize[binding],
                          binding == kPoses || binding == kStatuses);
  }
  Error Solve(const ChainBatch& batch, const ChainOutput& output);
};

Error ChainSolver::Impl::Solve(const ChainBatch& batch, const ChainOutput& output) {
  timings = {};
  if (std::string message = ValidateBatch(batch, output); !message.empty()) return {message};
  if (batch.chains.empty()) return {};
  if (Error e = Reserve(kLimits, batch.limits.size())) return e;
  if (!batch.limits.empty())
    std::memcpy(kernel.Mapped(kLimits), batch.limits.data(), batch.limits.size_bytes());

  // Chunks: as many chains as fit the buffer limit and one dispatch's workgroup count.
  const std::uint64_t max_chains = std::min(kernel.max_buffer_bytes / std::max(sizeof(Chain),
                                                                         sizeof(ChainStatus)),
                                            kernel.max_invocations);
  const std::uint64_t max_joints = kernel.max_buffer_bytes / std::max(sizeof(Joint), sizeof(JointPose));
  auto end_of = [&](std::size_t chain) {  // one past the chain's last joint, without overflow
    return std::uint64_t{batch.chains[chain].joint_offset} + batch.chains[chain].joint_count;
  };
  std::size_t first = 0;
  while (first < batch.chains.size()) {
    const std::uint64_t joint_base = batch.chains[first].joint_offset;
    std::size_t last = first;  // one past the chunk's last chain
    while (last < batch.chains.size() && last - first < max_chains &&
           end_of(last) - joint_base <= max_joints)
      ++last;
    if (last == first)
      return {"chain " + std::to_string(first) + " has " +
              std::to_string(batch.chains[first].joint_count) +
              " joints, more than one storage buffer of " + std::to_string(kernel.max_buffer_bytes) +
              " bytes holds on " + c.info.name};
    const std::uint64_t joint_count = end_of(last - 1) - joint_base;
    for (const auto& [binding, records] :
         {std::pair{kChains, last - first}, std::pair{kStatuses, last - first},
          std::pair{kJoints, joint_count}, std::pair{kPoses, joint_count}})
      if (Error e = Reserve(binding, records)) return e;

    auto start = std::chrono::steady_clock::now();
    std::memcpy(kernel.Mapped(kChains), batch.chains.data() + first, (last - first) * sizeof(Chain));
    std::memcpy(kernel.Mapped(kJoints), batch.joints.data() + joint_base, joint_count * sizeof(Joint));
    if (poison_outputs) {  // a result the kernel did not write shows as NaN, never as stale data
      std::memset(kernel.Mapped(kPoses), 0xff, joint_count * sizeof(JointPose));
      std::memset(kernel.Mapped(kStatuses), 0xff, (last - first) * sizeof(ChainStatus));
    }
    timings.upload_ms += Milliseconds(start);

    // The longest chain and the highest iteration cap of the chunk decide how many dispatches
    // the solve takes: one, unless long chains iterate long.
    std::uint32_t most_joints = 0, most_iterations = 0;
    for (std::size_t k = first; k < last; ++k) {
      most_joints = std::max(most_joints, batch.chains[k].joint_count);
      most_iterations = std::max(most_iterations, std::min<std::uint32_t>(
                                                      batch.chains[k].max_iterations,
                                                      CROWDIK_MAX_ITERATIONS));
    }
    const std::uint32_t step = IterationsPerDispatch(most_joints);
    start = std::chrono::steady_clock::now();
    std::uint32_t begin = 0;
    do {
      const PushConstants push{static_cast<std::uint32_t>(last - first),
                               static_cast<std::uint32_t>(joint_base),
                               static_cast<std::uint32_t>(batch.limits.size()), begin,
                               begin + step};
      if (Error e = kernel.Run(push.chain_count, &push)) return e;
      ++timings.dispatches;
      begin += step;
    } while (begin < most_iterations);
    timings.dispatch_ms += Milliseconds(start);

    // Poses come back only for joints a chain references: runs of adjacent chains are copied
    // in one go, and joints between chains keep what the caller had there.
    start = std::chrono::steady_clock::now();
    std::memcpy(output.statuses.data() + first, kernel.Mapped(kStatuses),
                (last - first) * sizeof(ChainStatus));
    const auto* poses = static_cast<const JointPose*>(kernel.Mapped(kPoses));
    for (std::size_t run = first; run < last;) {
      std::size_t end = run + 1;
      while (end < last && batch.chains[end].joint_offset == end_of(end - 1)) ++end;
      const std::uint64_t begin_joint = batch.chains[run].joint_offset;
      const std::uint64_t end_joint = end_of(end - 1);
      std::memcpy(output.poses.data() + begin_joint, poses + (begin_joint - joint_base),
                  (end_joint - begin_joint) * sizeof(JointPose));
      run = end;
    }
    timings.readback_ms += Milliseconds(start);
    ++timings.chunks;
    first = last;
  }
  return {};
}

ChainSolver::ChainSolver(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
ChainSolver::~ChainSolver() = default;

std::unique_ptr<ChainSolver> ChainSolver::Create(Context& context, const ChainSolverDesc& desc,
                                                 Error& error) {
  Context::Impl& c = context.impl();
  auto impl = std::make_unique<Impl>(c, desc.poison_outputs);
  error = impl->kernel.Create(c, {kChainSolverSpv, kBindingNames, sizeof(PushConstants),
                                  desc.local_size, {}, desc.max_buffer_bytes});
  if (error) return nullptr;
  return std::unique_ptr<ChainSolver>(new ChainSolver(std::move(impl)));
}

Error ChainSolver::Solve(const ChainBatch& batch, const ChainOutput& output) {
  return impl_->Solve(batch, output);
}

Error ChainSolver::WarmUp() {
  Chain chain{};
  chain.joint_count = 2;
  chain.effector = 1;
  chain.max_iterations = 1;
  chain.target_position_ws = {1.0f, 1.0f, 0.0f};
  chain.target_rotation_ws = glm::quat(1.0f, 0.0f, 0.0f, 0.0f);
  chain.root_parent_rotation_ws = glm::quat(1.0f, 0.0f, 0.0f, 0.0f);
  chain.ik_weight = 1.0f;
  const Joint joints[2] = {{{0.0f, 0.0f, 0.0f}, glm::quat(1.0f, 0.0f, 0.0f, 0.0f), 0.0f, CROWDIK_NO_LIMIT},
                           {{0.0f, 1.0f, 0.0f}, glm::quat(1.0f, 0.0f, 0.0f, 0.0f), 0.0f, CROWDIK_NO_LIMIT}};
  JointPose poses[2];
  ChainStatus status;
  return Solve({{&chain, 1}, joints, {}}, {poses, {&status, 1}});
}

const SolveTimings& ChainSolver::last_timings() const { return impl_->timings; }

}  // namespace crowdik::vk
