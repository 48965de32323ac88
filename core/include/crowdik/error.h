// crowdik/error.h: what every crowdik call that can fail returns.
#pragma once

#include <cstdint>
#include <string>
#include <utility>

namespace crowdik {

// What went wrong, to branch on; the message says it in a sentence.
enum class ErrorCode : std::uint32_t {
  kNone = 0,
  // An input breaks the call's contract: a batch's structure, a rig (loaded or edited), a
  // terrain, a rig file, a solver given another rig or terrain than its own. Fix the input;
  // nothing was solved.
  kInvalidInput,
  // The device cannot do what was asked: a workgroup size, a batch item larger than one
  // buffer may hold. Ask for less or use another device.
  kUnsupported,
  // No Vulkan loader, no device, or none of the asked index or name.
  kNoDevice,
  // Host or device memory ran out; the object that returned it can be used again with less.
  kOutOfMemory,
  // Any other failure of a Vulkan call (its VkResult is named). A solver that returns it while
  // waiting for its kernel refuses further work: create another.
  kVulkan,
  // A file could not be written or read (the message names it and the system's reason).
  kIo,
};

// Empty (code kNone, no message) when the call succeeded; else the code and a sentence that
// names the bad input or the Vulkan call and its VkResult. [[nodiscard]]: a call whose Error is
// dropped is a compile warning (an error in crowdik's own build).
struct [[nodiscard]] Error {
  ErrorCode code = ErrorCode::kNone;
  std::string message;
  // kVulkan and kOutOfMemory from a Vulkan call: its VkResult (a negative VK_ERROR_* value);
  // 0 otherwise. An int, so that this header needs no Vulkan header.
  std::int32_t vk_result = 0;

  Error() = default;
  Error(ErrorCode error_code, std::string text, std::int32_t result = 0)
      : code(error_code), message(std::move(text)), vk_result(result) {}
  // True when the call failed.
  explicit operator bool() const { return code != ErrorCode::kNone; }
};

// An Error of kInvalidInput with this message, or no error when the message is empty: for the
// checks that build their sentence as a string.
[[nodiscard]] inline Error InvalidInput(std::string message) {
  if (message.empty()) return {};
  return {ErrorCode::kInvalidInput, std::move(message)};
}

}  // namespace crowdik
