// The Vulkan context: loader (volk), instance, optional validation, device choice, one compute
// queue. The smallest host that gives clear errors; see niagara and vk-bootstrap for the idea.
#include "context_impl.h"

#include "address_space.h"

#include <cstdio>
#include <cstring>
#include <vector>

namespace crowdik::vk {

std::string ResultName(VkResult result) {
  switch (result) {
#define CROWDIK_RESULT(name) \
  case name:                 \
    return #name;
    CROWDIK_RESULT(VK_SUCCESS)
    CROWDIK_RESULT(VK_TIMEOUT)
    CROWDIK_RESULT(VK_ERROR_OUT_OF_HOST_MEMORY)
    CROWDIK_RESULT(VK_ERROR_OUT_OF_DEVICE_MEMORY)
    CROWDIK_RESULT(VK_ERROR_INITIALIZATION_FAILED)
    CROWDIK_RESULT(VK_ERROR_DEVICE_LOST)
    CROWDIK_RESULT(VK_ERROR_MEMORY_MAP_FAILED)
    CROWDIK_RESULT(VK_ERROR_LAYER_NOT_PRESENT)
    CROWDIK_RESULT(VK_ERROR_EXTENSION_NOT_PRESENT)
    CROWDIK_RESULT(VK_ERROR_FEATURE_NOT_PRESENT)
    CROWDIK_RESULT(VK_ERROR_INCOMPATIBLE_DRIVER)
    CROWDIK_RESULT(VK_ERROR_TOO_MANY_OBJECTS)
    CROWDIK_RESULT(VK_ERROR_UNKNOWN)
#undef CROWDIK_RESULT
    default:
      return "VkResult " + std::to_string(static_cast<int>(result));
  }
}

Error VkError(const std::string& what, VkResult result) {
  const bool memory =
      result == VK_ERROR_OUT_OF_HOST_MEMORY || result == VK_ERROR_OUT_OF_DEVICE_MEMORY;
  return VkError(memory ? ErrorCode::kOutOfMemory : ErrorCode::kVulkan, what, result);
}

Error VkError(ErrorCode code, const std::string& what, VkResult result) {
  return {code, what + " (" + ResultName(result) + ")", static_cast<std::int32_t>(result)};
}

Context::Impl::~Impl() {
  if (device != VK_NULL_HANDLE) vkDestroyDevice(device, nullptr);
  if (messenger != VK_NULL_HANDLE) destroy_messenger(instance, messenger, nullptr);
  if (instance != VK_NULL_HANDLE) vkDestroyInstance(instance, nullptr);
}

namespace {

VKAPI_ATTR VkBool32 VKAPI_CALL OnValidationMessage(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                                   VkDebugUtilsMessageTypeFlagsEXT,
                                                   const VkDebugUtilsMessengerCallbackDataEXT* data,
                                                   void* user) {
  if (severity >= VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT) {
    static_cast<Context::Impl*>(user)->validation_messages.fetch_add(1);
    std::fprintf(stderr, "crowdik: validation: %s\n", data->pMessage);
  }
  return VK_FALSE;
}

const char* TypeName(VkPhysicalDeviceType type) {
  switch (type) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU:
      return "discrete";
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU:
      return "integrated";
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU:
      return "virtual";
    case VK_PHYSICAL_DEVICE_TYPE_CPU:
      return "cpu";
    default:
      return "other";
  }
}

// Lower is preferred: discrete, integrated, virtual, CPU, other.
int TypeRank(VkPhysicalDeviceType type) {
  switch (type) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU:
      return 0;
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU:
      return 1;
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU:
      return 2;
    case VK_PHYSICAL_DEVICE_TYPE_CPU:
      return 3;
    default:
      return 4;
  }
}

Error LoadLoader() {
  static const VkResult loaded = volkInitialize();
  if (loaded != VK_SUCCESS)
    return VkError(ErrorCode::kNoDevice,
                   "no Vulkan loader found (libvulkan.so.1): install libvulkan1 and a driver, "
                   "e.g. Debian's mesa-vulkan-drivers",
                   loaded);
  return {};
}

bool HasLayer(const char* name) {
  std::uint32_t count = 0;
  vkEnumerateInstanceLayerProperties(&count, nullptr);
  std::vector<VkLayerProperties> layers(count);
  vkEnumerateInstanceLayerProperties(&count, layers.data());
  for (const VkLayerProperties& l : layers)
    if (std::strcmp(l.layerName, name) == 0) return true;
  return false;
}

Error CreateInstance(Context::Impl& c, bool validation) {
  VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
  app.pApplicationName = "crowdik";
  app.pEngineName = "crowdik";
  app.apiVersion =
      VK_API_VERSION_1_2;  // the highest we use (driver properties); 1.1 devices still work
  const char* layer = "VK_LAYER_KHRONOS_validation";
  const char* extension = VK_EXT_DEBUG_UTILS_EXTENSION_NAME;
  if (validation && !HasLayer(layer))
    return {ErrorCode::kUnsupported,
            "validation requested but VK_LAYER_KHRONOS_validation is not installed "
            "(Debian: vulkan-validationlayers)"};
  // Synchronization validation on top of the default checks: the host's one barrier matters.
  const VkValidationFeatureEnableEXT enables[] = {
      VK_VALIDATION_FEATURE_ENABLE_SYNCHRONIZATION_VALIDATION_EXT};
  VkValidationFeaturesEXT features{VK_STRUCTURE_TYPE_VALIDATION_FEATURES_EXT};
  features.enabledValidationFeatureCount = 1;
  features.pEnabledValidationFeatures = enables;
  VkInstanceCreateInfo info{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
  info.pApplicationInfo = &app;
  if (validation) {
    info.pNext = &features;
    info.enabledLayerCount = 1;
    info.ppEnabledLayerNames = &layer;
    info.enabledExtensionCount = 1;
    info.ppEnabledExtensionNames = &extension;
  }
  const VkResult r = vkCreateInstance(&info, nullptr, &c.instance);
  if (r == VK_ERROR_INCOMPATIBLE_DRIVER)
    return VkError(ErrorCode::kNoDevice,
                   "no Vulkan driver found: install one (Debian: mesa-vulkan-drivers for "
                   "lavapipe)",
                   r);
  if (r != VK_SUCCESS) return VkError("vkCreateInstance failed" + LimitHint(), r);
  // volk's function pointers are process-wide, and the next instance reloads them: device
  // functions are therefore taken as the loader's trampolines (volkLoadInstance, never
  // volkLoadDevice), which dispatch on the handle and so serve every context, and the one
  // extension function a context needs later is kept in the context.
  volkLoadInstance(c.instance);
  if (validation) {
    VkDebugUtilsMessengerCreateInfoEXT m{VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
    m.messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT |
                        VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
    m.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT |
                    VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                    VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
    m.pfnUserCallback = OnValidationMessage;
    m.pUserData = &c;
    const VkResult mr = vkCreateDebugUtilsMessengerEXT(c.instance, &m, nullptr, &c.messenger);
    if (mr != VK_SUCCESS) return VkError("vkCreateDebugUtilsMessengerEXT failed", mr);
    c.destroy_messenger = vkDestroyDebugUtilsMessengerEXT;
  }
  return {};
}

std::vector<VkPhysicalDevice> PhysicalDevices(VkInstance instance, Error& error) {
  std::uint32_t count = 0;
  VkResult r = vkEnumeratePhysicalDevices(instance, &count, nullptr);
  std::vector<VkPhysicalDevice> devices(count);
  if (r == VK_SUCCESS) r = vkEnumeratePhysicalDevices(instance, &count, devices.data());
  if (r != VK_SUCCESS && r != VK_INCOMPLETE)
    error = VkError("vkEnumeratePhysicalDevices failed" + LimitHint(), r);
  else if (devices.empty())
    error = {ErrorCode::kNoDevice,
             "no Vulkan device found: install a driver (Debian: mesa-vulkan-drivers for lavapipe)"};
  return devices;
}

bool ComputeQueueFamily(VkPhysicalDevice device, std::uint32_t& family) {
  std::uint32_t count = 0;
  vkGetPhysicalDeviceQueueFamilyProperties(device, &count, nullptr);
  std::vector<VkQueueFamilyProperties> families(count);
  vkGetPhysicalDeviceQueueFamilyProperties(device, &count, families.data());
  for (std::uint32_t i = 0; i < count; ++i)
    if ((families[i].queueFlags & VK_QUEUE_COMPUTE_BIT) != 0) {
      family = i;
      return true;
    }
  return false;
}

Error PickDevice(Context::Impl& c, const ContextDesc& desc) {
  Error error;
  const std::vector<VkPhysicalDevice> devices = PhysicalDevices(c.instance, error);
  if (error) return error;
  int chosen = -1;
  std::string names;
  for (std::size_t i = 0; i < devices.size(); ++i) {
    VkPhysicalDeviceProperties p;
    vkGetPhysicalDeviceProperties(devices[i], &p);
    names += (names.empty() ? "" : ", ") + std::to_string(i) + ": " + p.deviceName;
    std::uint32_t family = 0;
    if (!ComputeQueueFamily(devices[i], family)) continue;
    const bool match = desc.device_index >= 0 ? static_cast<int>(i) == desc.device_index
                       : !desc.device_name.empty()
                           ? std::strstr(p.deviceName, desc.device_name.c_str()) != nullptr
                           : true;
    if (!match) continue;
    if (chosen < 0 || TypeRank(p.deviceType) < TypeRank(c.properties.deviceType)) {
      chosen = static_cast<int>(i);
      c.properties = p;
      c.queue_family = family;
    }
  }
  if (chosen < 0)
    return {ErrorCode::kNoDevice,
            "no Vulkan device with a compute queue matches " +
                (desc.device_index >= 0 ? "index " + std::to_string(desc.device_index)
                                        : "name '" + desc.device_name + "'") +
                "; devices: " + names};
  c.physical_device = devices[static_cast<std::size_t>(chosen)];
  c.info = {static_cast<std::uint32_t>(chosen), c.properties.deviceName,
            TypeName(c.properties.deviceType)};
  vkGetPhysicalDeviceMemoryProperties(c.physical_device, &c.memory);

  VkPhysicalDeviceDriverProperties driver{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_DRIVER_PROPERTIES};
  if (c.properties.apiVersion >= VK_API_VERSION_1_2) {
    VkPhysicalDeviceProperties2 p2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2};
    p2.pNext = &driver;
    vkGetPhysicalDeviceProperties2(c.physical_device, &p2);
    c.driver = std::string(driver.driverName) + " / " + driver.driverInfo;
    c.lavapipe = driver.driverID == VK_DRIVER_ID_MESA_LLVMPIPE;
  } else {
    c.driver = "unknown (Vulkan 1.1 device)";
    c.lavapipe = std::strstr(c.properties.deviceName, "llvmpipe") != nullptr;
  }
  return {};
}

Error CreateDevice(Context::Impl& c) {
  const float priority = 1.0f;
  VkDeviceQueueCreateInfo queue{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
  queue.queueFamilyIndex = c.queue_family;
  queue.queueCount = 1;
  queue.pQueuePriorities = &priority;
  VkDeviceCreateInfo info{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
  info.queueCreateInfoCount = 1;
  info.pQueueCreateInfos = &queue;
  // 64-bit integers where the device has them: the humanoid kernel moves pairs of words as one.
  VkPhysicalDeviceFeatures supported{}, features{};
  vkGetPhysicalDeviceFeatures(c.physical_device, &supported);
  features.shaderInt64 = supported.shaderInt64;
  c.int64 = supported.shaderInt64 == VK_TRUE;
  info.pEnabledFeatures = &features;
  // lavapipe's start does not check every allocation it makes (address_space.h).
  if (Error e = CheckAddressSpace(DeviceStartBytes(), "starting " + c.info.name)) return e;
  const VkResult r = vkCreateDevice(c.physical_device, &info, nullptr, &c.device);
  if (r != VK_SUCCESS) return VkError("vkCreateDevice failed for " + c.info.name + LimitHint(), r);
  vkGetDeviceQueue(c.device, c.queue_family, 0, &c.queue);
  return {};
}

}  // namespace

Context::Context(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Context::~Context() = default;

Error Context::Create(const ContextDesc& desc, std::unique_ptr<Context>& context) {
  if (Error error = LoadLoader()) return error;
  auto impl = std::make_unique<Impl>();
  Error error = CreateInstance(*impl, desc.validation);
  if (!error) error = PickDevice(*impl, desc);
  if (!error) error = CreateDevice(*impl);
  if (!error) context.reset(new Context(std::move(impl)));
  return error;
}

Error Context::ListDevices(std::vector<PhysicalDeviceInfo>& list) {
  list.clear();
  if (Error error = LoadLoader()) return error;
  Impl c;
  if (Error error = CreateInstance(c, false)) return error;
  Error error;
  const std::vector<VkPhysicalDevice> devices = PhysicalDevices(c.instance, error);
  for (std::size_t i = 0; i < devices.size(); ++i) {
    VkPhysicalDeviceProperties p;
    vkGetPhysicalDeviceProperties(devices[i], &p);
    list.push_back({static_cast<std::uint32_t>(i), p.deviceName, TypeName(p.deviceType)});
  }
  return error;
}

const PhysicalDeviceInfo& Context::device() const { return impl_->info; }
std::string Context::driver() const { return impl_->driver; }
bool Context::is_lavapipe() const { return impl_->lavapipe; }
std::uint32_t Context::validation_messages() const { return impl_->validation_messages.load(); }

}  // namespace crowdik::vk
