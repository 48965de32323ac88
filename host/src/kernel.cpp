// The shared compute-kernel plumbing of the host (kernel.h).
//
// Memory: host-visible, coherent and persistently mapped, device-local too where the device
// offers it (lavapipe, integrated GPUs, resizable BAR). Batches are written straight into the
// mapped buffers: a staging copy would move every byte twice (docs/PERFORMANCE.md).
#include "kernel.h"

#include "address_space.h"

#include <parallel.h>

#include <algorithm>
#include <atomic>
#include <bit>
#include <cstring>
#include <system_error>
#include <thread>

namespace crowdik::vk {

namespace {

// The byte size to give a texel buffer asked to hold `size` bytes (a multiple of 16).
// llvmpipe compiles a variant of the kernel for each "static state" of its texel buffers, and
// that state depends on the buffer's byte size: whether it is a power of two (pot_width) and
// whether its bits 8-15 are zero (lavapipe's buffer view size read as a texture's last_level).
// A new variant is a compile of seconds inside Solve. A texel buffer is therefore a multiple of 64
// KiB that is not a power of two, so that every size has the state of the warm-up dispatch at
// creation (up to the device's maximum).
std::uint64_t TexelBufferSize(std::uint64_t size, std::uint64_t device_max) {
  constexpr std::uint64_t kStep = 64 << 10;
  std::uint64_t steps = std::max<std::uint64_t>((size + kStep - 1) / kStep, 3);
  if (std::has_single_bit(steps)) ++steps;
  return steps * kStep <= device_max ? steps * kStep : size;
}

}  // namespace

double Milliseconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - since)
      .count();
}

void CopyOnAllCores(std::span<const CopyJob> jobs) {
  std::size_t total = 0;
  for (const CopyJob& job : jobs) total += job.bytes;
  // Copies bytes [begin, end) of the jobs laid end to end.
  const auto copy = [jobs](std::size_t begin, std::size_t end) {
    std::size_t at = 0;
    for (const CopyJob& job : jobs) {
      const std::size_t from = std::max(begin, at), to = std::min(end, at + job.bytes);
      if (from < to)
        std::memcpy(static_cast<char*>(job.to) + (from - at),
                    static_cast<const char*>(job.from) + (from - at), to - from);
      at += job.bytes;
    }
  };
  detail::ParallelFor(
      total, total > kCopySplitAbove ? 0u : 1u,
      [&copy](std::size_t first, std::size_t count) { copy(first, first + count); });
}

void ScatterRecords(const void* from, std::size_t record_bytes, std::size_t count,
                    std::span<const RecordPart> parts) {
  const auto copy = [&](std::size_t first, std::size_t n) {
    for (std::size_t r = first; r < first + n; ++r) {
      const char* record = static_cast<const char*>(from) + r * record_bytes;
      for (const RecordPart& part : parts)  // a part of 0 bytes may have no array (null)
        if (part.bytes != 0)
          std::memcpy(static_cast<char*>(part.to) + r * part.bytes, record + part.offset,
                      part.bytes);
    }
  };
  detail::ParallelFor(count, count * record_bytes > kCopySplitAbove ? 0u : 1u, copy);
}

Kernel::~Kernel() {
  if (c == nullptr || c->device == VK_NULL_HANDLE) return;
  vkDeviceWaitIdle(c->device);
  for (Buffer& b : buffers) DestroyBuffer(b);
  vkDestroyFence(c->device, fence, nullptr);
  vkDestroyCommandPool(c->device, command_pool, nullptr);
  vkDestroyDescriptorPool(c->device, pool, nullptr);
  for (VkPipeline pipeline : pipelines) vkDestroyPipeline(c->device, pipeline, nullptr);
  vkDestroyPipelineLayout(c->device, pipeline_layout, nullptr);
  vkDestroyDescriptorSetLayout(c->device, set_layout, nullptr);
}

Error Kernel::Create(Context::Impl& context, const KernelDesc& desc) {
  const VkPhysicalDeviceLimits& limits = context.properties.limits;
  if (desc.local_size == 0 || desc.local_size > limits.maxComputeWorkGroupSize[0] ||
      desc.local_size > limits.maxComputeWorkGroupInvocations)
    return {ErrorCode::kUnsupported, "local_size " + std::to_string(desc.local_size) +
                                         " is not supported by " + context.info.name + " (max " +
                                         std::to_string(limits.maxComputeWorkGroupSize[0]) + ")"};
  c = &context;
  binding_count = static_cast<std::uint32_t>(desc.bindings.size());
  binding_names.assign(desc.bindings.begin(), desc.bindings.end());
  buffers.resize(binding_count);
  push_constant_bytes = desc.push_constant_bytes;
  local_size = desc.local_size;
  texel_bindings = desc.texel_bindings;
  name = desc.name;
  build_bytes = desc.build_bytes;
  SetLimits(desc.max_buffer_bytes);
  if (Error e = CreateLayouts()) return e;
  if (Error e = BuildPipelines(desc.pipelines)) return e;
  if (Error e = CreateDescriptorSet()) return e;
  return CreateCommandBuffer();
}

void Kernel::SetLimits(std::uint64_t wanted_max_buffer_bytes) {
  const VkPhysicalDeviceLimits& limits = c->properties.limits;
  std::uint64_t device_max =
      std::min<std::uint64_t>(limits.maxStorageBufferRange, std::uint64_t{256} << 20);
  if (texel_bindings != 0)
    device_max =
        std::min<std::uint64_t>(device_max, std::uint64_t{16} * limits.maxTexelBufferElements);
  max_buffer_bytes =
      wanted_max_buffer_bytes == 0 ? device_max : std::min(wanted_max_buffer_bytes, device_max);
  device_max_bytes = device_max;
  max_invocations = std::uint64_t{limits.maxComputeWorkGroupCount[0]} * local_size;
}

Error Kernel::CreateLayouts() {
  std::vector<VkDescriptorSetLayoutBinding> bindings;
  for (std::uint32_t i = 0; i < binding_count; ++i) {
    bindings.push_back(
        {i, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, VK_SHADER_STAGE_COMPUTE_BIT, nullptr});
    if ((texel_bindings >> i & 1u) != 0)
      bindings.push_back({kTexelBinding + i, VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, 1,
                          VK_SHADER_STAGE_COMPUTE_BIT, nullptr});
  }
  VkDescriptorSetLayoutCreateInfo set_info{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
  set_info.bindingCount = static_cast<std::uint32_t>(bindings.size());
  set_info.pBindings = bindings.data();
  VkResult r = vkCreateDescriptorSetLayout(c->device, &set_info, nullptr, &set_layout);
  if (r != VK_SUCCESS) return VkError("vkCreateDescriptorSetLayout failed", r);

  const VkPushConstantRange push{VK_SHADER_STAGE_COMPUTE_BIT, 0, push_constant_bytes};
  VkPipelineLayoutCreateInfo layout_info{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
  layout_info.setLayoutCount = 1;
  layout_info.pSetLayouts = &set_layout;
  layout_info.pushConstantRangeCount = 1;
  layout_info.pPushConstantRanges = &push;
  r = vkCreatePipelineLayout(c->device, &layout_info, nullptr, &pipeline_layout);
  if (r != VK_SUCCESS) return VkError("vkCreatePipelineLayout failed", r);
  return {};
}

Error Kernel::CreateDescriptorSet() {
  const std::uint32_t texel_count = static_cast<std::uint32_t>(std::popcount(texel_bindings));
  const VkDescriptorPoolSize sizes[] = {{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, binding_count},
                                        {VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, texel_count}};
  VkDescriptorPoolCreateInfo pool_info{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
  pool_info.maxSets = 1;
  pool_info.poolSizeCount = texel_count > 0 ? 2 : 1;
  pool_info.pPoolSizes = sizes;
  VkResult r = vkCreateDescriptorPool(c->device, &pool_info, nullptr, &pool);
  if (r != VK_SUCCESS) return VkError("vkCreateDescriptorPool failed", r);
  VkDescriptorSetAllocateInfo alloc{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
  alloc.descriptorPool = pool;
  alloc.descriptorSetCount = 1;
  alloc.pSetLayouts = &set_layout;
  r = vkAllocateDescriptorSets(c->device, &alloc, &set);
  if (r != VK_SUCCESS) return VkError("vkAllocateDescriptorSets failed", r);
  return {};
}

Error Kernel::CreateCommandBuffer() {
  VkCommandPoolCreateInfo command_info{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
  command_info.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
  command_info.queueFamilyIndex = c->queue_family;
  VkResult r = vkCreateCommandPool(c->device, &command_info, nullptr, &command_pool);
  if (r != VK_SUCCESS) return VkError("vkCreateCommandPool failed", r);
  VkCommandBufferAllocateInfo buffer_info{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
  buffer_info.commandPool = command_pool;
  buffer_info.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
  buffer_info.commandBufferCount = 1;
  r = vkAllocateCommandBuffers(c->device, &buffer_info, &command_buffer);
  if (r != VK_SUCCESS) return VkError("vkAllocateCommandBuffers failed", r);
  VkFenceCreateInfo fence_info{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
  r = vkCreateFence(c->device, &fence_info, nullptr, &fence);
  if (r != VK_SUCCESS) return VkError("vkCreateFence failed", r);
  return {};
}

// lavapipe runs its NIR passes (the unrolling of a kernel specialised for a rig or a shape)
// inside vkCreateComputePipelines, on the calling thread, the longest part of a pipeline's
// creation (the LLVM part is cached on disk, the NIR passes are not). Vulkan lets several threads
// create pipelines at once, so each core takes the next pipeline to build (not ParallelFor's fixed
// ranges: a 16-joint shape costs ten times a 2-joint one).
// Under an address-space limit the builds run one after another on the calling thread, each
// only where build_bytes still fit (address_space.h): builds at once take their peaks at once,
// and a build that runs out inside lavapipe ends the process.
Error Kernel::BuildPipelines(std::span<const PipelineDesc> descs) {
  pipelines.assign(descs.size(), VK_NULL_HANDLE);
  dispatched.assign(descs.size(), false);
  std::vector<Error> errors(descs.size());
  std::atomic<std::size_t> next{0};
  const bool limited = AddressSpaceLimited();
  const auto build = [&] {
    for (std::size_t i; (i = next++) < descs.size();) {
      // A further build reuses most of the memory the first one freed.
      if (limited)
        errors[i] = CheckAddressSpace(i == 0 ? build_bytes : build_bytes / 4,
                                      "building pipeline " + std::to_string(i + 1) + " of " +
                                          std::to_string(descs.size()) + " of " + name);
      if (!errors[i]) errors[i] = BuildPipeline(descs[i], pipelines[i]);
      if (errors[i]) next = descs.size();  // no further build
    }
  };
  const std::size_t threads =
      limited
          ? 1
          : std::min<std::size_t>(descs.size(), std::max(1u, std::thread::hardware_concurrency()));
  {
    std::vector<std::jthread> helpers;
    for (std::size_t t = 1; t < threads; ++t) {
      try {
        helpers.emplace_back(build);
      } catch (const std::system_error&) {
        break;  // no thread to be had (a process at its thread limit): fewer build
      }
    }
    build();
  }
  for (const Error& e : errors)
    if (e) return e;
  return {};
}

Error Kernel::BuildPipeline(const PipelineDesc& desc, VkPipeline& pipeline) const {
  VkShaderModuleCreateInfo module_info{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
  module_info.codeSize = desc.spirv.size_bytes();
  module_info.pCode = desc.spirv.data();
  VkShaderModule module = VK_NULL_HANDLE;
  VkResult r = vkCreateShaderModule(c->device, &module_info, nullptr, &module);
  if (r != VK_SUCCESS) return VkError("vkCreateShaderModule failed", r);

  std::vector<VkSpecializationMapEntry> entries{{0, 0, sizeof(std::uint32_t)}};
  std::vector<std::uint32_t> values{local_size};
  for (const SpecConstant& constant : desc.constants) {
    entries.push_back({constant.id,
                       static_cast<std::uint32_t>(values.size() * sizeof(std::uint32_t)),
                       sizeof(std::uint32_t)});
    values.push_back(constant.value);
  }
  const VkSpecializationInfo spec{static_cast<std::uint32_t>(entries.size()), entries.data(),
                                  values.size() * sizeof(std::uint32_t), values.data()};
  VkComputePipelineCreateInfo info{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
  info.stage = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO};
  info.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
  info.stage.module = module;
  info.stage.pName = "main";
  info.stage.pSpecializationInfo = &spec;
  info.layout = pipeline_layout;
  r = vkCreateComputePipelines(c->device, VK_NULL_HANDLE, 1, &info, nullptr, &pipeline);
  vkDestroyShaderModule(c->device, module, nullptr);
  if (r != VK_SUCCESS) return VkError("vkCreateComputePipelines failed", r);
  return {};
}

Error Kernel::Reserve(std::uint32_t binding, std::uint64_t size, bool readback) {
  Buffer& b = buffers[binding];
  const bool texels = (texel_bindings >> binding & 1u) != 0;
  if (texels) size += kTexelPadding;
  size = (size + 15) / 16 * 16;  // whole texels, for a texel view of the whole buffer
  if (size > max_buffer_bytes)
    return {ErrorCode::kUnsupported, "the batch needs a " + std::to_string(size) +
                                         "-byte buffer for " + binding_names[binding] +
                                         " (binding " + std::to_string(binding) +
                                         "), more than the " + std::to_string(max_buffer_bytes) +
                                         " bytes one storage buffer may hold on " + c->info.name};
  if (b.size >= size) return {};
  if (texels) size = TexelBufferSize(size, device_max_bytes);
  if (b.buffer != VK_NULL_HANDLE) {
    DestroyBuffer(b);
    b = {};
  }
  if (Error e = CreateBuffer(binding, size, readback, b)) return e;
  if (Error e = MapBuffer(b)) return e;
  b.size = size;
  return WriteDescriptors(binding, b);
}

void Kernel::DestroyBuffer(const Buffer& b) const {
  if (b.texels != VK_NULL_HANDLE) vkDestroyBufferView(c->device, b.texels, nullptr);
  if (b.buffer != VK_NULL_HANDLE) vkDestroyBuffer(c->device, b.buffer, nullptr);
  if (b.memory != VK_NULL_HANDLE) vkFreeMemory(c->device, b.memory, nullptr);
}

Error Kernel::CreateBuffer(std::uint32_t binding, std::uint64_t size, bool readback,
                           Buffer& b) const {
  const bool texels = (texel_bindings >> binding & 1u) != 0;
  VkBufferCreateInfo info{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
  info.size = size;
  info.usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT |
               (texels ? VkBufferUsageFlags{VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT}
                       : VkBufferUsageFlags{0});
  // The buffer's memory, mapped whole, and the driver's own allocations around it.
  if (Error e =
          CheckAddressSpace(size + kDriverBytes, "a " + std::to_string(size) + "-byte buffer for " +
                                                     binding_names[binding]))
    return e;
  VkResult r = vkCreateBuffer(c->device, &info, nullptr, &b.buffer);
  if (r != VK_SUCCESS)
    return VkError("vkCreateBuffer of " + std::to_string(size) + " bytes for " +
                       binding_names[binding] + " failed",
                   r);
  VkMemoryRequirements needs;
  vkGetBufferMemoryRequirements(c->device, b.buffer, &needs);
  r = AllocateMemory(needs, readback, b.memory);
  if (r != VK_SUCCESS) {
    vkDestroyBuffer(c->device, b.buffer, nullptr);
    b = {};
    return VkError("out of memory: no host-visible coherent memory of " +
                       std::to_string(needs.size) + " bytes for " + binding_names[binding] +
                       " on " + c->info.name,
                   r);
  }
  return {};
}

// Memory types in order of preference; a type whose heap is too small is skipped, and an
// allocation that fails moves on to the next (a discrete GPU without resizable BAR has a
// device-local host-visible heap of only 256 MiB). Results are read back from host-cached
// memory where there is some: reading write-combined memory is slow.
VkResult Kernel::AllocateMemory(const VkMemoryRequirements& needs, bool readback,
                                VkDeviceMemory& memory) const {
  const VkMemoryPropertyFlags host =
      VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
  const VkMemoryPropertyFlags preferences[] = {readback
                                                   ? host | VK_MEMORY_PROPERTY_HOST_CACHED_BIT
                                                   : host | VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT,
                                               host};
  VkResult r = VK_ERROR_OUT_OF_DEVICE_MEMORY;
  for (const VkMemoryPropertyFlags wanted : preferences) {
    for (std::uint32_t i = 0; i < c->memory.memoryTypeCount && r != VK_SUCCESS; ++i) {
      const VkMemoryType& type = c->memory.memoryTypes[i];
      if ((needs.memoryTypeBits & (1u << i)) == 0 || (type.propertyFlags & wanted) != wanted ||
          c->memory.memoryHeaps[type.heapIndex].size < needs.size)
        continue;
      VkMemoryAllocateInfo alloc{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
      alloc.allocationSize = needs.size;
      alloc.memoryTypeIndex = i;
      r = vkAllocateMemory(c->device, &alloc, nullptr, &memory);
    }
    if (r == VK_SUCCESS) break;
  }
  return r;
}

Error Kernel::MapBuffer(Buffer& b) const {
  VkResult r = vkBindBufferMemory(c->device, b.buffer, b.memory, 0);
  if (r == VK_SUCCESS) r = vkMapMemory(c->device, b.memory, 0, VK_WHOLE_SIZE, 0, &b.mapped);
  if (r != VK_SUCCESS) return VkError("binding or mapping a buffer failed", r);
  return {};
}

Error Kernel::WriteDescriptors(std::uint32_t binding, Buffer& b) const {
  const VkDescriptorBufferInfo buffer_info{b.buffer, 0, VK_WHOLE_SIZE};
  VkWriteDescriptorSet write{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
  write.dstSet = set;
  write.dstBinding = binding;
  write.descriptorCount = 1;
  write.descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
  write.pBufferInfo = &buffer_info;
  vkUpdateDescriptorSets(c->device, 1, &write, 0, nullptr);
  if ((texel_bindings >> binding & 1u) == 0) return {};
  VkBufferViewCreateInfo view{VK_STRUCTURE_TYPE_BUFFER_VIEW_CREATE_INFO};
  view.buffer = b.buffer;
  view.format = VK_FORMAT_R32G32B32A32_UINT;
  view.range = VK_WHOLE_SIZE;
  const VkResult r = vkCreateBufferView(c->device, &view, nullptr, &b.texels);
  if (r != VK_SUCCESS)
    return VkError("vkCreateBufferView failed for " + std::string(binding_names[binding]), r);
  VkWriteDescriptorSet texel_write{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
  texel_write.dstSet = set;
  texel_write.dstBinding = kTexelBinding + binding;
  texel_write.descriptorCount = 1;
  texel_write.descriptorType = VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER;
  texel_write.pTexelBufferView = &b.texels;
  vkUpdateDescriptorSets(c->device, 1, &texel_write, 0, nullptr);
  return {};
}

// The driver compiles a pipeline at its first dispatch (lavapipe: LLVM) with memory of its own:
// under an address-space limit, kDriverBytes for each pipeline not dispatched before.
Error Kernel::CheckFirstDispatches(std::span<const Dispatch> dispatches) const {
  if (!AddressSpaceLimited()) return {};
  std::vector<bool> first(pipelines.size(), false);
  std::uint64_t count = 0;
  for (const Dispatch& d : dispatches)
    if (!dispatched[d.pipeline] && !first[d.pipeline]) {
      first[d.pipeline] = true;
      ++count;
    }
  if (count == 0) return {};
  return CheckAddressSpace(count * kDriverBytes,
                           "the first dispatch of " + std::to_string(count) +
                               (count > 1 ? " pipelines of " : " pipeline of ") + name);
}

Error Kernel::Run(std::span<const Dispatch> dispatches) {
  if (broken) return broken;
  if (Error e = CheckFirstDispatches(dispatches)) return e;
  VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
  begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  VkResult r = vkBeginCommandBuffer(command_buffer, &begin);
  if (r != VK_SUCCESS) return VkError("vkBeginCommandBuffer failed", r);
  vkCmdBindDescriptorSets(command_buffer, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline_layout, 0, 1,
                          &set, 0, nullptr);
  for (std::size_t k = 0; k < dispatches.size(); ++k) {
    const Dispatch& d = dispatches[k];
    if (k > 0) {  // a dispatch may read what the one before wrote (a long solve resumed)
      VkMemoryBarrier between{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
      between.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT;
      between.dstAccessMask = VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT;
      vkCmdPipelineBarrier(command_buffer, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT,
                           VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, 0, 1, &between, 0, nullptr, 0,
                           nullptr);
    }
    vkCmdBindPipeline(command_buffer, VK_PIPELINE_BIND_POINT_COMPUTE, pipelines[d.pipeline]);
    vkCmdPushConstants(command_buffer, pipeline_layout, VK_SHADER_STAGE_COMPUTE_BIT, 0,
                       push_constant_bytes, d.push);
    vkCmdDispatch(command_buffer, (d.invocations + local_size - 1) / local_size, 1, 1);
  }
  // The kernel's writes must be visible to the host's reads after the fence.
  VkMemoryBarrier barrier{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
  barrier.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT;
  barrier.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
  vkCmdPipelineBarrier(command_buffer, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT,
                       VK_PIPELINE_STAGE_HOST_BIT, 0, 1, &barrier, 0, nullptr, 0, nullptr);
  r = vkEndCommandBuffer(command_buffer);
  if (r != VK_SUCCESS) return VkError("vkEndCommandBuffer failed", r);
  VkSubmitInfo submit{VK_STRUCTURE_TYPE_SUBMIT_INFO};
  submit.commandBufferCount = 1;
  submit.pCommandBuffers = &command_buffer;
  r = vkQueueSubmit(c->queue, 1, &submit, fence);
  if (r != VK_SUCCESS) return VkError("vkQueueSubmit failed", r);
  r = vkWaitForFences(c->device, 1, &fence, VK_TRUE, UINT64_MAX);
  if (r == VK_SUCCESS) r = vkResetFences(c->device, 1, &fence);
  if (r != VK_SUCCESS) {
    broken = VkError(ErrorCode::kVulkan,
                     "waiting for the kernel failed; the solver cannot be used again", r);
    return broken;
  }
  for (const Dispatch& d : dispatches) dispatched[d.pipeline] = true;
  return {};
}

}  // namespace crowdik::vk
