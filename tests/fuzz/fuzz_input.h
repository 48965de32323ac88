// Reading a fuzzer's bytes as the choices that build and then damage a batch: a few bytes pick
// a plausible batch (seeded generators), the rest overwrite words of its records with raw
// bits, so that every field of every record meets NaN, infinities, denormals, huge values and
// indices past the end, next to valid items in the same SIMD group.
#pragma once

#include <crowdik/error.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <span>

namespace crowdik::fuzz {

class Input {
 public:
  Input(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  std::size_t left() const { return size_ - at_; }
  // The next sizeof(T) bytes (zeros past the end).
  template <class T>
  T Take() {
    T value{};
    const std::size_t n = std::min(sizeof(T), left());
    std::memcpy(&value, data_ + at_, n);
    at_ += n;
    return value;
  }

  // Overwrites words of `records` (each a whole number of 32-bit words) while the input lasts:
  // per edit a record index, a word index and the 32 bits to write.
  template <class Record>
  void Damage(std::span<Record> records, std::size_t edits) {
    static_assert(sizeof(Record) % 4 == 0);
    for (std::size_t k = 0; k < edits && left() >= 7 && !records.empty(); ++k) {
      const std::size_t record = Take<std::uint16_t>() % records.size();
      const std::size_t word = Take<std::uint8_t>() % (sizeof(Record) / 4);
      const std::uint32_t bits = Take<std::uint32_t>();
      std::memcpy(reinterpret_cast<char*>(&records[record]) + 4 * word, &bits, 4);
    }
  }

 private:
  const std::uint8_t* data_;
  std::size_t size_, at_ = 0;
};

// A target's set-up failed: no fuzzing without both solvers.
inline void RequireSolver(bool made, const char* target, const Error& error) {
  if (made && !error) return;
  std::fprintf(stderr, "%s: no Vulkan solver: %s\n", target, error.message.c_str());
  std::abort();
}

// True when both solvers refused the batch, with the same code and sentence; false when both
// solved it. Aborts (a finding) when only one refused or the refusals differ.
inline bool BothRefused(const Error& cpu, const Error& kernel) {
  if (!cpu && !kernel) return false;
  if (!cpu || !kernel || cpu.code != kernel.code || cpu.message != kernel.message) {
    std::fprintf(stderr, "refusals differ: CPU \"%s\", kernel \"%s\"\n", cpu.message.c_str(),
                 kernel.message.c_str());
    std::abort();
  }
  return true;
}

}  // namespace crowdik::fuzz
