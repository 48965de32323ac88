// Reading a fuzzer's bytes as the choices that build and then damage a batch: a few bytes pick
// a plausible batch (seeded generators), the rest overwrite words of its records with raw
// bits, so that every field of every record meets NaN, infinities, denormals, huge values and
// indices past the end, next to valid items in the same SIMD group.
#pragma once

#include <cstddef>
#include <cstdint>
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

}  // namespace crowdik::fuzz
