// The chain solver on a Vulkan device: five storage buffers (layout.h), one compute pipeline,
// one dispatch per chunk of chains.
//
// Memory: host-visible, coherent and persistently mapped, device-local too where the device
// offers it (lavapipe, integrated GPUs, resizable BAR). The batch is written straight into the
// mapped buffers: on lavapipe a staging copy measured 2-3.6x slower than that.
#include "context_impl.h"

#include <chain_solver.spv.h>

#include <algorithm>
#include <chrono>
#include <cstring>

namespace crowdik::vk {

namespace {

// Buffer bindings of shaders/chain_solver.comp, in binding order.
enum Binding : std::uint32_t { kChains, kJoints, kLimits, kPoses, kStatuses, kBindingCount };
constexpr std::uint64_t kRecordSize[kBindingCount] = {sizeof(Chain), sizeof(Joint),
                                                       sizeof(JointLimit), sizeof(JointPose),
                                                       sizeof(ChainStatus)};

struct PushConstants {  // `Dispatch` in the kernel
  std::uint32_t chain_count;
  std::uint32_t joint_base;
  std::uint32_t limit_count;
};

struct Buffer {
  VkBuffer buffer = VK_NULL_HANDLE;
  VkDeviceMemory memory = VK_NULL_HANDLE;
  std::uint64_t size = 0;
  void* mapped = nullptr;
};

double Milliseconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - since)
      .count();
}

}  // namespace

struct ChainSolver::Impl {
  Context::Impl& c;
  ChainSolverDesc desc;
  std::uint64_t max_buffer_bytes = 0;
  std::uint64_t max_chains_per_dispatch = 0;
  VkDescriptorSetLayout set_layout = VK_NULL_HANDLE;
  VkPipelineLayout pipeline_layout = VK_NULL_HANDLE;
  VkPipeline pipeline = VK_NULL_HANDLE;
  VkDescriptorPool pool = VK_NULL_HANDLE;
  VkDescriptorSet set = VK_NULL_HANDLE;
  VkCommandPool command_pool = VK_NULL_HANDLE;
  VkCommandBuffer command_buffer = VK_NULL_HANDLE;
  VkFence fence = VK_NULL_HANDLE;
  Buffer buffers[kBindingCount];
  SolveTimings timings;
  // Set when a submitted dispatch could not be waited for: the command buffer and the buffers
  // may still be in use, so the solver refuses further work.
  std::string broken;

  explicit Impl(Context::Impl& context) : c(context) {}
  ~Impl();
  Error CreatePipeline();
  Error Reserve(Binding binding, std::uint64_t records);
  Error Dispatch(const PushConstants& push);
  Error Solve(const ChainBatch& batch, const ChainOutput& output);
};

ChainSolver::Impl::~Impl() {
  if (c.device == VK_NULL_HANDLE) return;
  vkDeviceWaitIdle(c.device);
  for (Buffer& b : buffers) {
    if (b.buffer != VK_NULL_HANDLE) vkDestroyBuffer(c.device, b.buffer, nullptr);
    if (b.memory != VK_NULL_HANDLE) vkFreeMemory(c.device, b.memory, nullptr);
  }
  vkDestroyFence(c.device, fence, nullptr);
  vkDestroyCommandPool(c.device, command_pool, nullptr);
  vkDestroyDescriptorPool(c.device, pool, nullptr);
  vkDestroyPipeline(c.device, pipeline, nullptr);
  vkDestroyPipelineLayout(c.device, pipeline_layout, nullptr);
  vkDestroyDescriptorSetLayout(c.device, set_layout, nullptr);
}

Error ChainSolver::Impl::CreatePipeline() {
  VkDescriptorSetLayoutBinding bindings[kBindingCount];
  for (std::uint32_t i = 0; i < kBindingCount; ++i)
    bindings[i] = {i, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, VK_SHADER_STAGE_COMPUTE_BIT, nullptr};
  VkDescriptorSetLayoutCreateInfo set_info{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
  set_info.bindingCount = kBindingCount;
  set_info.pBindings = bindings;
  VkResult r = vkCreateDescriptorSetLayout(c.device, &set_info, nullptr, &set_layout);
  if (r != VK_SUCCESS) return VkError("vkCreateDescriptorSetLayout failed", r);

  const VkPushConstantRange push{VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(PushConstants)};
  VkPipelineLayoutCreateInfo layout_info{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
  layout_info.setLayoutCount = 1;
  layout_info.pSetLayouts = &set_layout;
  layout_info.pushConstantRangeCount = 1;
  layout_info.pPushConstantRanges = &push;
  r = vkCreatePipelineLayout(c.device, &layout_info, nullptr, &pipeline_layout);
  if (r != VK_SUCCESS) return VkError("vkCreatePipelineLayout failed", r);

  VkShaderModuleCreateInfo module_info{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
  module_info.codeSize = sizeof(kChainSolverSpv);
  module_info.pCode = kChainSolverSpv;
  VkShaderModule module = VK_NULL_HANDLE;
  r = vkCreateShaderModule(c.device, &module_info, nullptr, &module);
  if (r != VK_SUCCESS) return VkError("vkCreateShaderModule failed", r);

  const VkSpecializationMapEntry entry{0, 0, sizeof(std::uint32_t)};
  VkSpecializationInfo spec{1, &entry, sizeof(std::uint32_t), &desc.local_size};
  VkComputePipelineCreateInfo info{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
  info.stage = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO};
  info.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
  info.stage.module = module;
  info.stage.pName = "main";
  info.stage.pSpecializationInfo = &spec;
  info.layout = pipeline_layout;
  r = vkCreateComputePipelines(c.device, VK_NULL_HANDLE, 1, &info, nullptr, &pipeline);
  vkDestroyShaderModule(c.device, module, nullptr);
  if (r != VK_SUCCESS) return VkError("vkCreateComputePipelines failed", r);

  const VkDescriptorPoolSize size{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, kBindingCount};
  VkDescriptorPoolCreateInfo pool_info{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
  pool_info.maxSets = 1;
  pool_info.poolSizeCount = 1;
  pool_info.pPoolSizes = &size;
  r = vkCreateDescriptorPool(c.device, &pool_info, nullptr, &pool);
  if (r != VK_SUCCESS) return VkError("vkCreateDescriptorPool failed", r);
  VkDescriptorSetAllocateInfo alloc{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
  alloc.descriptorPool = pool;
  alloc.descriptorSetCount = 1;
  alloc.pSetLayouts = &set_layout;
  r = vkAllocateDescriptorSets(c.device, &alloc, &set);
  if (r != VK_SUCCESS) return VkError("vkAllocateDescriptorSets failed", r);

  VkCommandPoolCreateInfo command_info{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
  command_info.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
  command_info.queueFamilyIndex = c.queue_family;
  r = vkCreateCommandPool(c.device, &command_info, nullptr, &command_pool);
  if (r != VK_SUCCESS) return VkError("vkCreateCommandPool failed", r);
  VkCommandBufferAllocateInfo buffer_info{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
  buffer_info.commandPool = command_pool;
  buffer_info.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
  buffer_info.commandBufferCount = 1;
  r = vkAllocateCommandBuffers(c.device, &buffer_info, &command_buffer);
  if (r != VK_SUCCESS) return VkError("vkAllocateCommandBuffers failed", r);
  VkFenceCreateInfo fence_info{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
  r = vkCreateFence(c.device, &fence_info, nullptr, &fence);
  if (r != VK_SUCCESS) return VkError("vkCreateFence failed", r);
  return {};
}

// Makes buffer `binding` hold at least `records` records (and at least one, as a binding of
// size 0 is not allowed), keeping a larger one from an earlier call.
Error ChainSolver::Impl::Reserve(Binding binding, std::uint64_t records) {
  const std::uint64_t size = std::max<std::uint64_t>(records, 1) * kRecordSize[binding];
  Buffer& b = buffers[binding];
  if (b.size >= size) return {};
  if (size > max_buffer_bytes)
    return {"the batch needs a " + std::to_string(size) + "-byte buffer (binding " +
            std::to_string(binding) + "), more than the " + std::to_string(max_buffer_bytes) +
            " bytes one storage buffer may hold on " + c.info.name};
  if (b.buffer != VK_NULL_HANDLE) {
    vkDestroyBuffer(c.device, b.buffer, nullptr);
    vkFreeMemory(c.device, b.memory, nullptr);
    b = {};
  }
  VkBufferCreateInfo info{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
  info.size = size;
  info.usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
  VkResult r = vkCreateBuffer(c.device, &info, nullptr, &b.buffer);
  if (r != VK_SUCCESS) return VkError("vkCreateBuffer of " + std::to_string(size) + " bytes failed", r);
  VkMemoryRequirements needs;
  vkGetBufferMemoryRequirements(c.device, b.buffer, &needs);
  // Memory types in order of preference; a type whose heap is too small is skipped, and an
  // allocation that fails moves on to the next (a discrete GPU without resizable BAR has a
  // device-local host-visible heap of only 256 MiB). Results are read back from host-cached
  // memory where there is some: reading write-combined memory is slow.
  const VkMemoryPropertyFlags host = VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT |
                                     VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
  const bool readback = binding == kPoses || binding == kStatuses;
  const VkMemoryPropertyFlags preferences[] = {
      readback ? host | VK_MEMORY_PROPERTY_HOST_CACHED_BIT : host | VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT,
      host};
  r = VK_ERROR_OUT_OF_DEVICE_MEMORY;
  for (const VkMemoryPropertyFlags wanted : preferences) {
    for (std::uint32_t i = 0; i < c.memory.memoryTypeCount && r != VK_SUCCESS; ++i) {
      const VkMemoryType& type = c.memory.memoryTypes[i];
      if ((needs.memoryTypeBits & (1u << i)) == 0 || (type.propertyFlags & wanted) != wanted ||
          c.memory.memoryHeaps[type.heapIndex].size < needs.size)
        continue;
      VkMemoryAllocateInfo alloc{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
      alloc.allocationSize = needs.size;
      alloc.memoryTypeIndex = i;
      r = vkAllocateMemory(c.device, &alloc, nullptr, &b.memory);
    }
    if (r == VK_SUCCESS) break;
  }
  if (r != VK_SUCCESS) {
    vkDestroyBuffer(c.device, b.buffer, nullptr);
    b = {};
    return VkError("out of memory: no host-visible coherent memory of " +
                   std::to_string(needs.size) + " bytes on " + c.info.name, r);
  }
  r = vkBindBufferMemory(c.device, b.buffer, b.memory, 0);
  if (r == VK_SUCCESS) r = vkMapMemory(c.device, b.memory, 0, VK_WHOLE_SIZE, 0, &b.mapped);
  if (r != VK_SUCCESS) return VkError("binding or mapping a buffer failed", r);
  b.size = size;
  const VkDescriptorBufferInfo buffer_info{b.buffer, 0, VK_WHOLE_SIZE};
  VkWriteDescriptorSet write{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
  write.dstSet = set;
  write.dstBinding = binding;
  write.descriptorCount = 1;
  write.descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
  write.pBufferInfo = &buffer_info;
  vkUpdateDescriptorSets(c.device, 1, &write, 0, nullptr);
  return {};
}

Error ChainSolver::Impl::Dispatch(const PushConstants& push) {
  VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
  begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  VkResult r = vkBeginCommandBuffer(command_buffer, &begin);
  if (r != VK_SUCCESS) return VkError("vkBeginCommandBuffer failed", r);
  vkCmdBindPipeline(command_buffer, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline);
  vkCmdBindDescriptorSets(command_buffer, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline_layout, 0, 1,
                          &set, 0, nullptr);
  vkCmdPushConstants(command_buffer, pipeline_layout, VK_SHADER_STAGE_COMPUTE_BIT, 0,
                     sizeof(push), &push);
  vkCmdDispatch(command_buffer, (push.chain_count + desc.local_size - 1) / desc.local_size, 1, 1);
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
  r = vkQueueSubmit(c.queue, 1, &submit, fence);
  if (r != VK_SUCCESS) return VkError("vkQueueSubmit failed", r);
  r = vkWaitForFences(c.device, 1, &fence, VK_TRUE, UINT64_MAX);
  if (r == VK_SUCCESS) r = vkResetFences(c.device, 1, &fence);
  if (r != VK_SUCCESS) {
    broken = VkError("waiting for the kernel failed; the solver cannot be used again", r).message;
    return {broken};
  }
  return {};
}

Error ChainSolver::Impl::Solve(const ChainBatch& batch, const ChainOutput& output) {
  timings = {};
  if (!broken.empty()) return {broken};
  if (std::string message = ValidateBatch(batch, output); !message.empty()) return {message};
  if (batch.chains.empty()) return {};
  if (Error e = Reserve(kLimits, batch.limits.size())) return e;
  if (!batch.limits.empty())
    std::memcpy(buffers[kLimits].mapped, batch.limits.data(), batch.limits.size_bytes());

  // Chunks: as many chains as fit the buffer limit and one dispatch's workgroup count.
  const std::uint64_t max_chains = std::min(max_buffer_bytes / std::max(sizeof(Chain),
                                                                         sizeof(ChainStatus)),
                                            max_chains_per_dispatch);
  const std::uint64_t max_joints = max_buffer_bytes / std::max(sizeof(Joint), sizeof(JointPose));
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
    if (last == first) {
      const Chain& chain = batch.chains[first];
      if (chain.joint_count <= CROWDIK_MAX_JOINTS)
        return {"chain " + std::to_string(first) + " has " + std::to_string(chain.joint_count) +
                " joints, more than one storage buffer of " + std::to_string(max_buffer_bytes) +
                " bytes holds on " + c.info.name};
      // Longer than any chain may be, so invalid: its input is copied through here, as the
      // kernel does for an invalid chain that fits (and crowdik::cpu for any).
      for (std::uint64_t j = chain.joint_offset; j < end_of(first); ++j)
        output.poses[j] = {batch.joints[j].position_ws, batch.joints[j].rotation_ws};
      output.statuses[first] = {0u, CROWDIK_STATUS_INVALID, 0.0f};
      ++first;
      continue;
    }
    const std::uint64_t joint_count = end_of(last - 1) - joint_base;
    for (const auto& [binding, records] :
         {std::pair{kChains, last - first}, std::pair{kStatuses, last - first},
          std::pair{kJoints, joint_count}, std::pair{kPoses, joint_count}})
      if (Error e = Reserve(binding, records)) return e;

    auto start = std::chrono::steady_clock::now();
    std::memcpy(buffers[kChains].mapped, batch.chains.data() + first, (last - first) * sizeof(Chain));
    std::memcpy(buffers[kJoints].mapped, batch.joints.data() + joint_base, joint_count * sizeof(Joint));
    timings.upload_ms += Milliseconds(start);

    start = std::chrono::steady_clock::now();
    const PushConstants push{static_cast<std::uint32_t>(last - first),
                             static_cast<std::uint32_t>(joint_base),
                             static_cast<std::uint32_t>(batch.limits.size())};
    if (Error e = Dispatch(push)) return e;
    timings.dispatch_ms += Milliseconds(start);

    // Poses come back only for joints a chain references: runs of adjacent chains are copied
    // in one go, and joints between chains keep what the caller had there.
    start = std::chrono::steady_clock::now();
    std::memcpy(output.statuses.data() + first, buffers[kStatuses].mapped,
                (last - first) * sizeof(ChainStatus));
    const auto* poses = static_cast<const JointPose*>(buffers[kPoses].mapped);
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
  if (desc.local_size == 0 || desc.local_size > c.properties.limits.maxComputeWorkGroupSize[0] ||
      desc.local_size > c.properties.limits.maxComputeWorkGroupInvocations) {
    error = {"local_size " + std::to_string(desc.local_size) + " is not supported by " +
             c.info.name + " (max " +
             std::to_string(c.properties.limits.maxComputeWorkGroupSize[0]) + ")"};
    return nullptr;
  }
  auto impl = std::make_unique<Impl>(c);
  impl->desc = desc;
  const std::uint64_t device_max = std::min<std::uint64_t>(
      c.properties.limits.maxStorageBufferRange, std::uint64_t{256} << 20);
  impl->max_buffer_bytes =
      desc.max_buffer_bytes == 0 ? device_max : std::min(desc.max_buffer_bytes, device_max);
  impl->max_chains_per_dispatch =
      std::uint64_t{c.properties.limits.maxComputeWorkGroupCount[0]} * desc.local_size;
  error = impl->CreatePipeline();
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
