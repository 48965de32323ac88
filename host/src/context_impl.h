// What crowdik::vk::Context holds, shared by the host's sources (not installed).
#pragma once

#include <crowdik/vk.h>

#include <volk.h>

#include <atomic>
#include <string>

namespace crowdik::vk {

struct Context::Impl {
  VkInstance instance = VK_NULL_HANDLE;
  VkDebugUtilsMessengerEXT messenger = VK_NULL_HANDLE;
  PFN_vkDestroyDebugUtilsMessengerEXT destroy_messenger = nullptr;
  VkPhysicalDevice physical_device = VK_NULL_HANDLE;
  VkDevice device = VK_NULL_HANDLE;
  VkQueue queue = VK_NULL_HANDLE;
  std::uint32_t queue_family = 0;
  VkPhysicalDeviceProperties properties{};
  VkPhysicalDeviceMemoryProperties memory{};
  PhysicalDeviceInfo info;
  std::string driver;
  bool lavapipe = false;
  bool int64 = false;  // shaderInt64 enabled
  std::atomic<std::uint32_t> validation_messages{0};

  ~Impl();
};

// "VK_ERROR_OUT_OF_DEVICE_MEMORY" for the codes a compute host can meet, else the number.
std::string ResultName(VkResult result);
// An Error "what (VK_...)" (the sentence first, then the VkResult): kOutOfMemory for the
// out-of-memory results, else kVulkan; or of the code given.
Error VkError(const std::string& what, VkResult result);
Error VkError(ErrorCode code, const std::string& what, VkResult result);

}  // namespace crowdik::vk
