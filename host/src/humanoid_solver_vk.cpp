// The humanoid solver on a Vulkan device: the rig, the terrain and one chunk of humanoids in
// twelve storage buffers (layout.h), one dispatch of shaders/humanoid_solver.comp per chunk.
#include "kernel.h"

#include <humanoid_solver.spv.h>

#include <algorithm>
#include <cstring>

namespace crowdik::vk {

namespace {

// Buffer bindings of shaders/humanoid_solver.comp, in binding order.
enum Binding : std::uint32_t {
  kRigJoints, kRigChains, kLimits, kRigInfo, kHeights,
  kHumanoids, kLocals, kTargets, kStatesIn,
  kPoses, kChainStatuses, kStatuses, kBindingCount
};
constexpr const char* kBindingNames[kBindingCount] = {
    "the rig's joints", "the rig's chains", "the rig's joint limits", "the rig info", "the terrain heights",
    "the humanoids", "the local rotations", "the chain targets", "the input ground states",
    "the output poses", "the chain statuses", "the humanoid statuses"};

// Every binding gets a buffer, even for a rig without chains: a binding of size 0 is not allowed.
constexpr std::uint64_t kMinBinding = 16;

struct PushConstants {  // `Dispatch` in the kernel
  std::uint32_t humanoid_count;
  std::uint32_t limit_count;
};

template <class T>
void Copy(void* to, std::span<const T> from) {
  if (!from.empty()) std::memcpy(to, from.data(), from.size_bytes());
}

}  // namespace

struct HumanoidSolver::Impl {
  Context::Impl& c;
  Kernel kernel;
  SolveTimings timings;
  bool poison_outputs = false;

  explicit Impl(Context::Impl& context, bool poison) : c(context), poison_outputs(poison) {}
  Error Solve(const HumanoidBatch& batch, const HumanoidOutput& output);
};

Error HumanoidSolver::Impl::Solve(const HumanoidBatch& batch, const HumanoidOutput& output) {
  timings = {};
  if (std::string message = ValidateHumanoidBatch(batch, output); !message.empty()) return {message};
  const Rig& rig = *batch.rig;
  const std::size_t joints = rig.joints.size(), chains = rig.chains.size();
  const std::size_t total = batch.humanoids.size();
  if (total == 0) return {};
  // The rig and terrain, whole (at least one record each: no binding may be empty).
  const std::span<const RigInfo> info{&rig.info, 1};
  const std::span<const float> heights = batch.terrain->heights;
  for (const auto& [binding, bytes] :
       {std::pair{kRigJoints, std::span<const RigJoint>(rig.joints).size_bytes()},
        std::pair{kRigChains, std::span<const RigChain>(rig.chains).size_bytes()},
        std::pair{kLimits, std::span<const JointLimit>(rig.limits).size_bytes()},
        std::pair{kRigInfo, info.size_bytes()}, std::pair{kHeights, heights.size_bytes()}})
    if (Error e = kernel.Reserve(binding, std::max<std::uint64_t>(bytes, kMinBinding), false)) return e;
  auto start = std::chrono::steady_clock::now();
  Copy(kernel.Mapped(kRigJoints), std::span<const RigJoint>(rig.joints));
  Copy(kernel.Mapped(kRigChains), std::span<const RigChain>(rig.chains));
  Copy(kernel.Mapped(kLimits), std::span<const JointLimit>(rig.limits));
  Copy(kernel.Mapped(kRigInfo), info);
  Copy(kernel.Mapped(kHeights), heights);
  timings.upload_ms += Milliseconds(start);

  // Chunks: as many humanoids as the largest per-humanoid buffer (poses) and a dispatch allow.
  const std::uint64_t per_humanoid =
      std::max({joints * sizeof(JointPose), joints * sizeof(glm::quat), chains * sizeof(HumanoidTarget),
                chains * sizeof(ChainStatus), sizeof(Humanoid), sizeof(HumanoidStatus)});
  const std::size_t chunk = static_cast<std::size_t>(
      std::min<std::uint64_t>(kernel.max_buffer_bytes / per_humanoid, kernel.max_invocations));
  if (chunk == 0)
    return {"one humanoid needs " + std::to_string(per_humanoid) + " bytes in a buffer, more than the " +
            std::to_string(kernel.max_buffer_bytes) + " bytes one storage buffer may hold on " + c.info.name};
  for (std::size_t first = 0; first < total; first += chunk) {
    const std::size_t n = std::min(chunk, total - first);
    for (const auto& [binding, bytes, readback] :
         {std::tuple{kHumanoids, n * sizeof(Humanoid), false},
          std::tuple{kLocals, n * joints * sizeof(glm::quat), false},
          std::tuple{kTargets, n * chains * sizeof(HumanoidTarget), false},
          std::tuple{kStatesIn, n * sizeof(GroundState), false},
          std::tuple{kPoses, n * joints * sizeof(JointPose), true},
          std::tuple{kChainStatuses, n * chains * sizeof(ChainStatus), true},
          std::tuple{kStatuses, n * sizeof(HumanoidStatus), true}})
      if (Error e = kernel.Reserve(binding, std::max<std::uint64_t>(bytes, kMinBinding), readback))
        return e;
    start = std::chrono::steady_clock::now();
    Copy(kernel.Mapped(kHumanoids), batch.humanoids.subspan(first, n));
    Copy(kernel.Mapped(kLocals), batch.locals.subspan(first * joints, n * joints));
    Copy(kernel.Mapped(kTargets), batch.targets.subspan(first * chains, n * chains));
    Copy(kernel.Mapped(kStatesIn), batch.states.subspan(first, n));
    if (poison_outputs) {  // a result the kernel did not write shows as NaN, never as stale data
      std::memset(kernel.Mapped(kPoses), 0xff, n * joints * sizeof(JointPose));
      std::memset(kernel.Mapped(kChainStatuses), 0xff, n * chains * sizeof(ChainStatus));
      std::memset(kernel.Mapped(kStatuses), 0xff, n * sizeof(HumanoidStatus));
    }
    timings.upload_ms += Milliseconds(start);

    start = std::chrono::steady_clock::now();
    const PushConstants push{static_cast<std::uint32_t>(n), static_cast<std::uint32_t>(rig.limits.size())};
    if (Error e = kernel.Run(push.humanoid_count, &push)) return e;
    ++timings.dispatches;
    timings.dispatch_ms += Milliseconds(start);

    start = std::chrono::steady_clock::now();
    std::memcpy(output.poses.data() + first * joints, kernel.Mapped(kPoses), n * joints * sizeof(JointPose));
    if (chains > 0)
      std::memcpy(output.chain_statuses.data() + first * chains, kernel.Mapped(kChainStatuses),
                  n * chains * sizeof(ChainStatus));
    std::memcpy(output.statuses.data() + first, kernel.Mapped(kStatuses), n * sizeof(HumanoidStatus));
    timings.readback_ms += Milliseconds(start);
    ++timings.chunks;
  }
  return {};
}

HumanoidSolver::HumanoidSolver(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
HumanoidSolver::~HumanoidSolver() = default;

std::unique_ptr<HumanoidSolver> HumanoidSolver::Create(Context& context,
                                                       const ChainSolverDesc& desc, Error& error) {
  Context::Impl& c = context.impl();
  auto impl = std::make_unique<Impl>(c, desc.poison_outputs);
  error = impl->kernel.Create(c, {kHumanoidSolverSpv, kBindingNames, sizeof(PushConstants),
                                  desc.local_size, desc.max_buffer_bytes});
  if (error) return nullptr;
  return std::unique_ptr<HumanoidSolver>(new HumanoidSolver(std::move(impl)));
}

Error HumanoidSolver::Solve(const HumanoidBatch& batch, const HumanoidOutput& output) {
  return impl_->Solve(batch, output);
}

const SolveTimings& HumanoidSolver::last_timings() const { return impl_->timings; }

}  // namespace crowdik::vk
