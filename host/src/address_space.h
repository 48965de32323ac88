// The process's address-space limit (RLIMIT_AS, `ulimit -v`), checked before the host asks the
// driver for memory. lavapipe does not check every allocation it makes: one that fails inside
// vkCreateDevice or vkCreateComputePipelines (its NIR passes) is a store through a null pointer,
// a SIGSEGV, not a VkResult. Under a limit the host therefore refuses, with a sentence naming
// what it was starting, building or allocating, what would not fit.
#pragma once

#include <crowdik/error.h>

#include <cstdint>
#include <string>

namespace crowdik::vk {

// What the process may still map: its limit less what it maps now (/proc/self/statm);
// kNoAddressSpaceLimit when it has no limit (or the platform has no /proc).
constexpr std::uint64_t kNoAddressSpaceLimit = ~std::uint64_t{0};
std::uint64_t AddressSpaceLeft();
// Kept free beside each buffer the host allocates under a limit: the driver's own allocations
// around it and the dispatches that use it.
constexpr std::uint64_t kDriverBytes = std::uint64_t{8} << 20;
// Whether the process runs under an address-space limit.
bool AddressSpaceLimited();

// The address space the driver's start (vkCreateDevice) may take: lavapipe maps its own
// allocations and starts a thread per core and a few more, each with a stack of RLIMIT_STACK's
// size and a malloc arena.
std::uint64_t DeviceStartBytes();
// " (the process's address-space limit, ulimit -v N KiB, may be too small for the driver)"
// under a limit, else empty: for the messages of Vulkan calls that failed.
std::string LimitHint();

// Empty when the process may map `bytes` more; else kOutOfMemory naming `what` ("building
// pipeline 1 of 2 of the humanoid kernel"), the bytes it needs, those left and the limit, and
// what to do.
Error CheckAddressSpace(std::uint64_t bytes, const std::string& what);

}  // namespace crowdik::vk
