// Splitting a batch over threads, for the CPU reference's Solve functions.
#pragma once

#include <algorithm>
#include <cstddef>
#include <system_error>
#include <thread>
#include <vector>

namespace crowdik::detail {

// Calls work(first, count) for consecutive ranges covering [0, total), one range per thread,
// on `thread_count` threads (0 = all hardware threads), and returns when all are done.
template <class Work>
void ParallelFor(std::size_t total, unsigned thread_count, const Work& work) {
  if (thread_count == 0) thread_count = std::max(1u, std::thread::hardware_concurrency());
  thread_count = static_cast<unsigned>(std::min<std::size_t>(thread_count, total / 2 + 1));
  if (thread_count == 1) {
    work(std::size_t{0}, total);
    return;
  }
  const std::size_t per_thread = (total + thread_count - 1) / thread_count;
  std::vector<std::jthread> workers;
  workers.reserve(thread_count);
  for (std::size_t first = 0; first < total; first += per_thread) {
    const std::size_t count = std::min(per_thread, total - first);
    try {
      workers.emplace_back([&work, first, count] { work(first, count); });
    } catch (const std::system_error&) {
      work(first, count);  // no thread to be had (a process at its thread limit): this one works
    }
  }
}

}  // namespace crowdik::detail
