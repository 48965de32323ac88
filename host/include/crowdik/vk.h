// crowdik/vk.h: the Vulkan host: a device context and the chain solver kernel on it.
//
// Vulkan is loaded at run time through volk; this header exposes no Vulkan type. Every call that
// can fail returns a crowdik::Error (crowdik/error.h): kInvalidInput for a bad batch, rig or
// terrain, kNoDevice, kUnsupported, kOutOfMemory or kVulkan for what the environment did, with
// a sentence that names the VkResult; programmer errors are asserted. Objects are created the
// same way: `Error X::Create(..., std::unique_ptr<X>& x)` sets x only on success.
#pragma once

#include <crowdik/chain.h>
#include <crowdik/humanoid.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace crowdik::vk {

struct PhysicalDeviceInfo {
  std::uint32_t index = 0;
  std::string name;
  std::string type;  // "discrete", "integrated", "virtual", "cpu", "other"
};

struct ContextDesc {
  bool validation = false;  // enable VK_LAYER_KHRONOS_validation (+ synchronization checks)
  // Device choice: the device with this index when >= 0; else, among the devices whose name
  // contains device_name (all of them when it is empty), the first discrete GPU, else the first
  // integrated, virtual, CPU device, in that order.
  int device_index = -1;
  std::string device_name;
};

class Context {
 public:
  // Creates the instance, picks the device, creates a device with one compute queue.
  static Error Create(const ContextDesc& desc, std::unique_ptr<Context>& context);
  // Lists the physical devices the loader sees.
  static Error ListDevices(std::vector<PhysicalDeviceInfo>& devices);
  ~Context();
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;

  const PhysicalDeviceInfo& device() const;
  std::string driver() const;  // driver name and info, e.g. "llvmpipe / Mesa 22.3.6"
  bool is_lavapipe() const;    // Mesa's CPU driver, where results are bit-identical to crowdik::cpu
  // Messages of severity warning or error the validation layer reported so far.
  std::uint32_t validation_messages() const;

  struct Impl;
  Impl& impl() { return *impl_; }

 private:
  explicit Context(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// A chain shape: its joint count and its effector (Chain::joint_count, Chain::effector).
struct ChainShape {
  std::uint32_t joint_count = 0;  // 2 .. CROWDIK_MAX_SHAPE_JOINTS
  std::uint32_t effector = 0;     // 1 .. joint_count - 1
};

struct ChainSolverDesc {
  std::uint32_t local_size = 64;  // workgroup size (a specialization constant)
  // Shapes to build a kernel of their own for, at creation. Chains of such a shape are solved
  // by it, with every loop over their joints unrolled and their inputs read as texels, much
  // faster than the generic kernel, which solves the others. Both give the same bits. Each shape
  // costs a pipeline compile at creation, longer the more joints it has (creation_ms() reports
  // the total; docs/PERFORMANCE.md has the figures).
  std::vector<ChainShape> shapes;
  // Largest buffer the solver allocates (0 = the device's maxStorageBufferRange, at most
  // 256 MiB). Batches that need more are solved in chunks of whole chains, each chunk with its
  // chains' joints and, when the limit array does not fit one buffer, the span of the limit
  // array that its joints index; kUnsupported only for a chain whose own joints (or the limits
  // they index, from the lowest index to the highest) need more than one buffer.
  std::uint64_t max_buffer_bytes = 0;
  // The shaped kernels store their outputs as 64-bit words where the device has shaderInt64
  // (faster on llvmpipe); false: as 32-bit words everywhere. Both give the same results.
  bool int64_words = true;
  // Fill the output buffers with 0xff bytes (NaN) before each chunk, so that an output the
  // kernel failed to write can never pass for a result. On by default in debug builds.
#ifdef NDEBUG
  bool poison_outputs = false;
#else
  bool poison_outputs = true;
#endif
};

// Wall-clock milliseconds of the last Solve, summed over its chunks.
struct SolveTimings {
  double upload_ms = 0.0;    // batch copied into the mapped device buffers
  double dispatch_ms = 0.0;  // submit + wait: the kernel alone
  double readback_ms = 0.0;  // results copied out
  std::uint32_t chunks = 0;
  std::uint32_t dispatches = 0;  // more than chunks when long solves are split (layout.h)
};

// The FABRIK kernel (shaders/chain_solver.comp). Creates and compiles its pipelines once, at
// creation (no Solve pays for a compile); buffers grow to the largest chunk seen and are reused
// across calls. Each Solve remembers every chain's iteration count and solves the next batch of
// the same size (the next frame of the same chains) in that order, so that the chains of a SIMD
// group finish together: only the speed depends on it, never a result. Not thread-safe; one
// Solve at a time.
class ChainSolver {
 public:
  static Error Create(Context& context, const ChainSolverDesc& desc,
                      std::unique_ptr<ChainSolver>& solver);
  ~ChainSolver();
  ChainSolver(const ChainSolver&) = delete;
  ChainSolver& operator=(const ChainSolver&) = delete;

  // Solves the batch on the device, writing the same outputs as crowdik::cpu::Solve. Returns
  // ValidateBatch's error (nothing solved) or a Vulkan error.
  Error Solve(const ChainBatch& batch, const ChainOutput& output);
  const SolveTimings& last_timings() const;
  // Wall-clock milliseconds Create took: pipelines built and compiled by a first dispatch.
  double creation_ms() const;

  struct Impl;

 private:
  explicit ChainSolver(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

struct HumanoidSolverDesc {
  // Workgroup size. Every SIMD group of a workgroup runs the whole solve on llvmpipe, even when
  // it has no humanoid left, so a small workgroup keeps a small crowd cheap; large crowds solve
  // at the same speed with any size from 8 to 256 (docs/PERFORMANCE.md).
  std::uint32_t local_size = 8;
  std::uint64_t max_buffer_bytes = 0;  // as in ChainSolverDesc
  // Store the outputs as 64-bit words where the device has shaderInt64 (faster on llvmpipe);
  // false: as 32-bit words everywhere. Both give the same results.
  bool int64_words = true;
  // For a rig with arms, also build the pipeline for humanoids whose arm targets all have IK
  // weight 0 (the arms' solve compiled out, the same results): llvmpipe runs the code of an `if`
  // under a mask even when no lane takes it, so idle arms would cost a whole solve each. false
  // halves the creation time, for crowds whose arms always reach.
  bool idle_arms_pipeline = true;
#ifdef NDEBUG
  bool poison_outputs = false;  // as in ChainSolverDesc
#else
  bool poison_outputs = true;
#endif
};

// A humanoid solver's own input buffers for a number of humanoids, mapped
// (HumanoidSolver::MapHumanoids): a frame animated straight into them is solved with nothing
// copied in. Write them front to back: on a discrete GPU they may be write-combined memory,
// slow to read back.
struct MappedHumanoids {
  std::span<Humanoid> humanoids;
  std::span<glm::quat> locals;        // humanoids.size() * joints
  std::span<HumanoidTarget> targets;  // humanoids.size() * chains
  std::span<GroundState> states;      // humanoids.size()
};

// The results of HumanoidSolver::Solve(batch, records), read where the kernel wrote them: one
// record per humanoid of the batch, in its order, nothing copied out. Valid until the solver's
// next MapHumanoids or Solve, or its end.
class HumanoidRecords {
 public:
  std::size_t size() const { return count_; }
  // Humanoid h's joint poses (the rig's joints, world space) and chain statuses, and its status.
  std::span<const JointPose> poses(std::size_t h) const;
  std::span<const ChainStatus> chain_statuses(std::size_t h) const;
  const HumanoidStatus& status(std::size_t h) const;

 private:
  friend class HumanoidSolver;
  const unsigned char* records_ = nullptr;
  std::size_t count_ = 0, record_bytes_ = 0, joints_ = 0, chains_ = 0;
};

// How evenly the last Solve's humanoids iterated within their workgroups: a SIMD group runs
// each chain until its slowest lane is done (llvmpipe; a GPU's warps alike). Iterations summed
// over a humanoid's chains, each chain's counted up to 255.
struct IterationBalance {
  double humanoid = 0.0;   // the mean over humanoids of their iterations
  double workgroup = 0.0;  // the mean over workgroups of, per chain, the most a member ran
  // humanoid / workgroup: how busy the lanes were in the FABRIK loops.
};

// The humanoid kernel (shaders/humanoid_solver.comp): a dispatch or two per chunk of humanoids
// solves a frame of the whole crowd, with the same outputs as crowdik::cpu::SolveHumanoids.
// A solver is built for one rig: its pipelines have the rig's counts, topology and numbers as
// constants (every loop unrolled), compiled at creation, which takes seconds on lavapipe (less
// once Mesa's disk cache holds their LLVM part; docs/PERFORMANCE.md), so that no Solve pays for
// it: create solvers at start-up. The terrain goes to the device once, at creation or with
// SetTerrain; any terrain works with the same pipeline. Buffers grow to the largest chunk seen.
// Each Solve remembers every humanoid's iteration counts per chain and solves the next batch of
// the same size in that order (so that the humanoids of a SIMD group finish together): only the
// speed depends on it, never a result. Not thread-safe.
class HumanoidSolver {
 public:
  // A solver for the rig on the terrain (SetTerrain). Fails with kInvalidInput "rig: ..." for a
  // rig ValidateRig refuses, with Terrain::Validate's error, or with a Vulkan error.
  static Error Create(Context& context, const Rig& rig, const Terrain& terrain,
                      const HumanoidSolverDesc& desc, std::unique_ptr<HumanoidSolver>& solver);
  // Checks the terrain (Terrain::Validate) and copies its heights to the device. Solve then
  // takes batches on this terrain (the same object, which must outlive its use); call it again
  // after changing its heights, or to move the solver to another terrain. A terrain Validate
  // refuses changes nothing; after a Vulkan error the solver has no terrain until the next
  // SetTerrain.
  Error SetTerrain(const Terrain& terrain);
  ~HumanoidSolver();
  HumanoidSolver(const HumanoidSolver&) = delete;
  HumanoidSolver& operator=(const HumanoidSolver&) = delete;

  // Returns ValidateHumanoidBatch's error (nothing solved), a kInvalidInput refusal when
  // batch.rig is not the solver's rig or batch.terrain not its terrain, or a Vulkan error.
  Error Solve(const HumanoidBatch& batch, const HumanoidOutput& output);
  // The session's next frame: Solve(session.Batch(frame), output), then
  // session.Advance(output.statuses). On an error the session is as it was.
  Error Solve(HumanoidSession& session, const HumanoidFrame& frame, const HumanoidOutput& output);

  // In place: a frame written into the solver's memory and its results read there, with no copy
  // in or out (what the copies cost: docs/PERFORMANCE.md).
  // MapHumanoids gives the input buffers for `count` humanoids of the solver's rig, at most
  // max_mapped_humanoids() (one chunk), else kInvalidInput; the spans are valid until a
  // MapHumanoids or Solve of more humanoids (which may move the buffers), or the solver's end.
  // A Solve of a batch that is not in them copies it into them, over what they held.
  Error MapHumanoids(std::size_t count, MappedHumanoids& mapped);
  // The most humanoids one chunk holds: MapHumanoids and Solve(batch, records) take up to this.
  std::size_t max_mapped_humanoids() const;
  // Solve with the results left in the solver's memory (records). A span of the batch that is
  // the MapHumanoids one is not copied, any other is copied in; the batch is at most
  // max_mapped_humanoids() humanoids. Records (poses(h), ...) are indexed below size(),
  // asserted. Errors as Solve's; either Solve refuses a span that points into the mapped
  // inputs other than at their start, or holds more than MapHumanoids gave.
  Error Solve(const HumanoidBatch& batch, HumanoidRecords& records);
  const IterationBalance& last_iteration_balance() const;
  const SolveTimings& last_timings() const;
  // Wall-clock milliseconds Create took: pipeline built and compiled by a first dispatch.
  double creation_ms() const;

  struct Impl;

 private:
  explicit HumanoidSolver(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace crowdik::vk
