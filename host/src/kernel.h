// One compute kernel and its storage buffers: the Vulkan objects every solver of the host needs
// (descriptor set, pipeline, command buffer, fence, persistently mapped buffers), written once.
#pragma once

#include "context_impl.h"

#include <chrono>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace crowdik::vk {

// A specialisation constant of the kernel: its constant_id and its 32 bits.
struct SpecConstant {
  std::uint32_t id = 0;
  std::uint32_t value = 0;
};

// A binding b flagged in KernelDesc::texel_bindings is bound twice: as a storage buffer at b and
// as a uniform texel buffer of 4-word texels (VK_FORMAT_R32G32B32A32_UINT) at
// CROWDIK_TEXEL_BINDING + b (layout.h). llvmpipe reads a texel buffer without branching, a whole
// texel per lane in one load; a storage buffer it reads word by word, with a branch per lane
// and per word.
constexpr std::uint32_t kTexelBinding = CROWDIK_TEXEL_BINDING;
// A record may start anywhere in a texel, and the kernels read the texels that cover it, one
// past the last record's texel at most (shaders/texel_words.glsl): Reserve gives every texel
// binding this much more than asked for. Chunks must leave room for it.
constexpr std::uint64_t kTexelPadding = 16;

// One pipeline of a kernel: a build of its shader and the specialisation constants (besides
// the workgroup size) that pick one variant of it.
struct PipelineDesc {
  std::span<const std::uint32_t> spirv;
  std::span<const SpecConstant> constants;
};

struct KernelDesc {
  // Pipeline i of Dispatch: all on the same buffers and push constants.
  std::span<const PipelineDesc> pipelines;
  // What the storage buffer at each binding 0 .. holds, for messages ("the joint limits").
  std::span<const char* const> bindings;
  std::uint32_t texel_bindings = 0;  // bit b: binding b is also a texel buffer (kTexelBinding)
  std::uint32_t push_constant_bytes = 0;
  std::uint32_t local_size = 64;       // specialization constant 0
  std::uint64_t max_buffer_bytes = 0;  // 0: the device's maxStorageBufferRange, <= 256 MiB
  // For messages: what the pipelines are ("the humanoid kernel").
  const char* name = "the kernel";
  // The address space the first pipeline's build may take in the driver, checked before it
  // under an address-space limit (address_space.h), a quarter of it before each further one;
  // 0: not checked.
  std::uint64_t build_bytes = 0;
};

// Wall-clock milliseconds since `since`, for the solvers' timings.
double Milliseconds(std::chrono::steady_clock::time_point since);

// One copy between a caller's array and a mapped buffer.
struct CopyJob {
  void* to;
  const void* from;
  std::size_t bytes;
};
// Makes the copies, split over every core when they are large: the device is idle while the
// host copies a batch in or its results out, and one thread does not use all of the memory's
// bandwidth (docs/PERFORMANCE.md). Below a few MiB, on the calling thread alone.
void CopyOnAllCores(std::span<const CopyJob> jobs);
// The size above which copies are split over the cores (below it, starting the threads costs
// more than they save).
constexpr std::size_t kCopySplitAbove = std::size_t{4} << 20;
// One part of every record of a mapped buffer: bytes [offset, offset + bytes) of record r go to
// to + r * bytes.
struct RecordPart {
  void* to;
  std::size_t offset, bytes;
};
// Copies `count` records of `record_bytes` each, from `from`, into their parts, record after
// record, split over every core when they are large: each record is read once, front to back,
// as fast as one flat copy of the same bytes, where a pass over the records for each part would
// read them all again (docs/PERFORMANCE.md).
void ScatterRecords(const void* from, std::size_t record_bytes, std::size_t count,
                    std::span<const RecordPart> parts);

class Kernel {
 public:
  Kernel() = default;
  Kernel(const Kernel&) = delete;
  Kernel& operator=(const Kernel&) = delete;
  ~Kernel();

  // Builds the pipelines of desc, several at once (BuildPipelines in kernel.cpp).
  Error Create(Context::Impl& context, const KernelDesc& desc);
  // Makes `binding` hold at least `size` bytes (keeping a larger buffer from an earlier call),
  // plus kTexelPadding for a texel binding, rounded up to a whole texel; `readback` buffers
  // prefer host-cached memory. Fails past max_buffer_bytes.
  Error Reserve(std::uint32_t binding, std::uint64_t size, bool readback);
  void* Mapped(std::uint32_t binding) const { return buffers[binding].mapped; }
  // The bytes Mapped(binding) holds (0 before the first Reserve).
  std::uint64_t MappedBytes(std::uint32_t binding) const { return buffers[binding].size; }
  // One dispatch: `invocations` invocations of a pipeline with these push constants.
  struct Dispatch {
    std::uint32_t pipeline = 0;
    std::uint32_t invocations = 0;
    const void* push = nullptr;
  };
  // Runs the dispatches in order, in one submission, each seeing the writes of those before
  // it, and waits for them; the buffers are visible to the host afterwards.
  Error Run(std::span<const Dispatch> dispatches);
  Error Run(std::uint32_t invocations, const void* push) {
    const Dispatch dispatch{0, invocations, push};
    return Run({&dispatch, 1});
  }

  std::uint64_t max_buffer_bytes = 0;
  std::uint64_t max_invocations = 0;   // per Run: maxComputeWorkGroupCount[0] * local_size
  std::uint64_t device_max_bytes = 0;  // the device's limit (max_buffer_bytes: the caller's)

 private:
  struct Buffer {
    VkBuffer buffer = VK_NULL_HANDLE;
    VkDeviceMemory memory = VK_NULL_HANDLE;
    std::uint64_t size = 0;
    void* mapped = nullptr;
    VkBufferView texels = VK_NULL_HANDLE;  // for a binding of texel_bindings
  };

  Context::Impl* c = nullptr;
  std::uint32_t binding_count = 0, push_constant_bytes = 0, local_size = 0, texel_bindings = 0;
  std::vector<const char*> binding_names;
  std::string name;
  std::uint64_t build_bytes = 0;
  std::vector<bool> dispatched;  // per pipeline: Run has dispatched it (the driver compiled it)
  // The stages of Create, in order. Sets max_buffer_bytes (0: the device's), device_max_bytes
  // and max_invocations from the device's limits.
  void SetLimits(std::uint64_t wanted_max_buffer_bytes);
  // The descriptor set layout (a texel binding twice) and the pipeline layout.
  Error CreateLayouts();
  Error BuildPipelines(std::span<const PipelineDesc> descs);
  Error BuildPipeline(const PipelineDesc& desc, VkPipeline& pipeline) const;
  // The descriptor pool and its one set.
  Error CreateDescriptorSet();
  // The command pool, its one command buffer and the fence.
  Error CreateCommandBuffer();
  VkDescriptorSetLayout set_layout = VK_NULL_HANDLE;
  VkPipelineLayout pipeline_layout = VK_NULL_HANDLE;
  std::vector<VkPipeline> pipelines;
  VkDescriptorPool pool = VK_NULL_HANDLE;
  VkDescriptorSet set = VK_NULL_HANDLE;
  VkCommandPool command_pool = VK_NULL_HANDLE;
  VkCommandBuffer command_buffer = VK_NULL_HANDLE;
  VkFence fence = VK_NULL_HANDLE;
  std::vector<Buffer> buffers;
  // The stages of Reserve. Destroys what b holds (each handle that is not null).
  void DestroyBuffer(const Buffer& b) const;
  // Creates b's buffer of `size` bytes for `binding` and its memory; on failure b holds nothing.
  Error CreateBuffer(std::uint32_t binding, std::uint64_t size, bool readback, Buffer& b) const;
  // Allocates memory of the first type that suits `needs` (host-cached first for `readback`).
  VkResult AllocateMemory(const VkMemoryRequirements& needs, bool readback,
                          VkDeviceMemory& memory) const;
  // Binds b's memory to its buffer and maps it whole.
  Error MapBuffer(Buffer& b) const;
  // Points the descriptor set's `binding` at b, and its texel binding at a new view of b.
  Error WriteDescriptors(std::uint32_t binding, Buffer& b) const;
  // Under an address-space limit, fails when the first dispatches among `dispatches` may not
  // fit (address_space.h).
  Error CheckFirstDispatches(std::span<const Dispatch> dispatches) const;
  // Set when a submitted dispatch could not be waited for: the command buffer and the buffers
  // may still be in use, so the kernel refuses further work.
  Error broken;
};

}  // namespace crowdik::vk
