// The address-space checks of the host (address_space.h).
#include "address_space.h"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <thread>

namespace crowdik::vk {

namespace {

std::uint64_t Limit() {
  rlimit limit{};
  if (getrlimit(RLIMIT_AS, &limit) != 0 || limit.rlim_cur == RLIM_INFINITY)
    return kNoAddressSpaceLimit;
  return limit.rlim_cur;
}

// The bytes the process maps now (the first field of /proc/self/statm, in pages); 0 when it
// cannot be read.
std::uint64_t Mapped() {
  std::FILE* statm = std::fopen("/proc/self/statm", "r");
  if (statm == nullptr) return 0;
  unsigned long long pages = 0;
  const int read = std::fscanf(statm, "%llu", &pages);
  std::fclose(statm);
  const long page = sysconf(_SC_PAGESIZE);
  return read == 1 && page > 0 ? pages * static_cast<std::uint64_t>(page) : 0;
}

std::string MiB(std::uint64_t bytes) { return std::to_string((bytes + (1u << 20) - 1) >> 20); }

}  // namespace

std::uint64_t AddressSpaceLeft() {
  const std::uint64_t limit = Limit();
  if (limit == kNoAddressSpaceLimit) return kNoAddressSpaceLimit;
  const std::uint64_t mapped = Mapped();
  return mapped < limit ? limit - mapped : 0;
}

bool AddressSpaceLimited() { return Limit() != kNoAddressSpaceLimit; }

std::uint64_t DeviceStartBytes() {
  rlimit stack{};
  const std::uint64_t stack_bytes =
      getrlimit(RLIMIT_STACK, &stack) == 0 && stack.rlim_cur != RLIM_INFINITY
          ? std::max<std::uint64_t>(stack.rlim_cur, std::uint64_t{2} << 20)
          : std::uint64_t{8} << 20;
  // llvmpipe's threads: one per core (at most 16), its queue, its shader cache and its two
  // compile queues. glibc gives each thread that allocates an arena of its own, 64 MiB of
  // address space reserved at once (and twice that while it is aligned): threads that reserve
  // theirs while the driver starts leave the calling thread's allocations without room.
  constexpr std::uint64_t kArena = std::uint64_t{64} << 20;
  const std::uint64_t threads =
      std::min(std::max(1u, std::thread::hardware_concurrency()), 16u) + 4;
  return (std::uint64_t{24} << 20) + kArena + threads * (stack_bytes + kArena);
}

std::string LimitHint() {
  if (!AddressSpaceLimited()) return {};
  return " (the process's address-space limit, ulimit -v " + std::to_string(Limit() >> 10) +
         " KiB, may be too small for the driver)";
}

Error CheckAddressSpace(std::uint64_t bytes, const std::string& what) {
  const std::uint64_t left = AddressSpaceLeft();
  if (left >= bytes) return {};
  return {ErrorCode::kOutOfMemory,
          "out of memory: " + what + " needs about " + MiB(bytes) + " MiB of address space and " +
              "the process may map only " + MiB(left) + " MiB more under its limit (ulimit -v " +
              std::to_string(Limit() >> 10) + " KiB): raise the limit, solve fewer at once, or " +
              "use the CPU backend"};
}

}  // namespace crowdik::vk
