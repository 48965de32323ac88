// The humanoid solver on a Vulkan device: pipelines of shaders/humanoid_solver.comp specialised
// for one rig (its words as specialisation constants, layout.h CROWDIK_SPEC_*; one with the arms'
// solve, one without), the terrain's heights and one chunk of humanoids in eight buffers (the
// inputs and the order read as texel buffers), one dispatch per chunk and pipeline. This file:
// creation, the buffers and their sizes, and the API; a Solve's stages are in
// humanoid_solve_vk.cpp.
#include "humanoid_solver_impl.h"

#include <humanoid_solver.spv.h>
#include <humanoid_solver_32.spv.h>

#include <algorithm>
#include <cassert>
#include <cstring>
#include <span>

namespace crowdik::vk {

using namespace humanoid;

namespace {

constexpr const char* kBindingNames[kBindingCount] = {
    "the terrain heights (in pairs)",
    "the humanoids",
    "the local rotations",
    "the chain targets",
    "the input ground states",
    "the output records (poses, chain and humanoid statuses)",
    "the humanoid order",
    "the humanoids' iterations per chain"};

// The address space the build of one pipeline of the kernel may take in the driver, checked
// under an address-space limit (address_space.h): lavapipe's peak for the unrolled kernel of the
// largest shipped rig, with room to spare.
constexpr std::uint64_t kBuildBytes = std::uint64_t{192} << 20;

// The inputs, read by the kernel as texel buffers (kernel.h).
constexpr std::uint32_t kTexelInputs = 1u << kHeights | 1u << kHumanoids | 1u << kLocals |
                                       1u << kTargets | 1u << kStatesIn | 1u << kOrder;

template <class T>
void PutWords(RigWords& words, std::uint32_t spec_base, std::span<const T> records) {
  if (!records.empty())
    std::memcpy(words.data() + (spec_base - CROWDIK_SPEC_RIG_INFO), records.data(),
                records.size_bytes());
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

std::vector<std::uint32_t> ArmChains(const Rig& rig) {
  std::vector<std::uint32_t> arms;
  for (std::uint32_t c = 0; c < rig.chains.size(); ++c)
    if (rig.chains[c].role == CROWDIK_ROLE_ARM) arms.push_back(c);
  return arms;
}

}  // namespace

RigWords humanoid::WordsOf(const Rig& rig) {
  RigWords words{};
  PutWords(words, CROWDIK_SPEC_RIG_INFO, std::span<const RigInfo>(&rig.info, 1));
  PutWords(words, CROWDIK_SPEC_RIG_JOINTS, std::span<const RigJoint>(rig.joints));
  PutWords(words, CROWDIK_SPEC_RIG_CHAINS, std::span<const RigChain>(rig.chains));
  PutWords(words, CROWDIK_SPEC_RIG_LIMITS, std::span<const JointLimit>(rig.limits));
  return words;
}

HumanoidSolver::Impl::Impl(Context::Impl& context, const Rig& rig, const HumanoidSolverDesc& desc)
    : c(context),
      rig_words(WordsOf(rig)),
      limit_count(static_cast<std::uint32_t>(rig.limits.size())),
      poison_outputs(desc.poison_outputs),
      arm_chains(desc.idle_arms_pipeline ? ArmChains(rig) : std::vector<std::uint32_t>{}),
      local_size(desc.local_size),
      sizes{rig.joints.size(), rig.chains.size(),
            CROWDIK_HUMANOID_RECORD_WORDS(rig.joints.size(), rig.chains.size()) *
                sizeof(std::uint32_t)} {}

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

Error HumanoidSolver::Impl::ReserveChunk(std::size_t n) {
  for (std::uint32_t binding = kHumanoids; binding < kBindingCount; ++binding)
    if (Error e = kernel.Reserve(
            binding,
            std::max<std::uint64_t>(n * HumanoidBytes(static_cast<Binding>(binding)), kMinBinding),
            ReadBack(binding)))
      return e;
  return {};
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
  Error error = impl->kernel.Create(
      c, {std::span(pipelines, pipeline_count), kBindingNames, kTexelInputs, sizeof(PushConstants),
          desc.local_size, desc.max_buffer_bytes, "the humanoid kernel", kBuildBytes});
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
