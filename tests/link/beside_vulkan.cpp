// Links crowdik::vk and the system Vulkan loader (-lvulkan) into one program, as an engine does,
// and calls the loader itself before and beside crowdik's own use of Vulkan. crowdik loads
// Vulkan through a volk of its own whose names carry a crowdik_ prefix; were they the loader's
// names, this program's vkEnumerateInstanceVersion would bind to crowdik's function-pointer
// variable of that name (a static library's definition wins over a shared library's) and the
// first call would jump into data. Exits 0 when the loader's functions are the loader's, the
// program's own instance sees a device while crowdik's context is alive, and every chain of a
// small batch reached its target on the kernel.
#include "chains.h"

#include <crowdik/vk.h>
#include <dlfcn.h>
#include <vulkan/vulkan.h>

#include <algorithm>
#include <cstdio>

namespace {

// Whether `address`, the function this program calls under `name`, is the loader's.
bool IsLoaders(const char* name, void* address) {
  void* loader = dlopen("libvulkan.so.1", RTLD_NOW | RTLD_NOLOAD);
  if (loader == nullptr) {
    std::fprintf(stderr,
                 "beside_vulkan: libvulkan.so.1 is not loaded: not linked with -lvulkan?\n");
    return false;
  }
  void* loaders = dlsym(loader, name);
  dlclose(loader);
  if (loaders != address) {
    std::fprintf(stderr, "beside_vulkan: %s is at %p, the loader's at %p\n", name, address,
                 loaders);
    return false;
  }
  return true;
}

// The program's own instance, created and destroyed through the loader.
struct OwnInstance {
  VkInstance instance = VK_NULL_HANDLE;
  OwnInstance() {
    VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
    app.pApplicationName = "beside_vulkan";
    app.apiVersion = VK_API_VERSION_1_1;
    VkInstanceCreateInfo info{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
    info.pApplicationInfo = &app;
    if (vkCreateInstance(&info, nullptr, &instance) != VK_SUCCESS) instance = VK_NULL_HANDLE;
  }
  ~OwnInstance() {
    if (instance != VK_NULL_HANDLE) vkDestroyInstance(instance, nullptr);
  }
  uint32_t DeviceCount() const {
    uint32_t count = 0;
    if (vkEnumeratePhysicalDevices(instance, &count, nullptr) != VK_SUCCESS) return 0;
    return count;
  }
};

// Prints which call of crowdik failed and why; returns false.
bool Failed(const char* what, const crowdik::Error& error) {
  std::fprintf(stderr, "beside_vulkan: crowdik's %s: %s\n", what, error.message.c_str());
  return false;
}

// Solves a small chain batch on crowdik's kernel: whether every chain reached its target.
bool ChainsReached(crowdik::vk::Context& context) {
  const HandMadeChains set = MakeChains(20);
  std::vector<crowdik::JointPose> poses(set.joints.size());
  std::vector<crowdik::ChainStatus> statuses(set.chains.size());
  std::unique_ptr<crowdik::vk::ChainSolver> solver;
  if (const crowdik::Error e = crowdik::vk::ChainSolver::Create(context, {}, solver))
    return Failed("ChainSolver::Create", e);
  if (const crowdik::Error e = solver->Solve(set.Batch(), {poses, statuses}))
    return Failed("Solve", e);
  return std::ranges::all_of(statuses, [](const crowdik::ChainStatus& s) {
    return (s.flags & CROWDIK_STATUS_REACHED) != 0;
  });
}

}  // namespace

int main() {
  if (!IsLoaders("vkEnumerateInstanceVersion",
                 reinterpret_cast<void*>(&vkEnumerateInstanceVersion)) ||
      !IsLoaders("vkCreateInstance", reinterpret_cast<void*>(&vkCreateInstance)))
    return 1;
  uint32_t version = 0;
  if (vkEnumerateInstanceVersion(&version) != VK_SUCCESS) {
    std::fprintf(stderr, "beside_vulkan: vkEnumerateInstanceVersion failed\n");
    return 1;
  }
  std::printf("beside_vulkan: the loader's Vulkan %u.%u.%u\n", VK_API_VERSION_MAJOR(version),
              VK_API_VERSION_MINOR(version), VK_API_VERSION_PATCH(version));
  const OwnInstance own;
  if (own.instance == VK_NULL_HANDLE) {
    std::fprintf(stderr, "beside_vulkan: vkCreateInstance of the program's own failed\n");
    return 1;
  }

  std::unique_ptr<crowdik::vk::Context> context;
  if (const crowdik::Error e = crowdik::vk::Context::Create({}, context)) {
    Failed("Context::Create", e);
    return 1;
  }
  const bool reached = ChainsReached(*context);
  // The program's instance still works while crowdik's context is alive.
  const uint32_t devices = own.DeviceCount();
  std::printf(
      "beside_vulkan: every chain reached its target on crowdik's kernel: %s; the "
      "program's own instance sees %u device(s)\n",
      reached ? "yes" : "no", devices);
  return reached && devices > 0 ? 0 : 1;
}
