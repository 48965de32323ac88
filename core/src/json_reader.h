// The readers of crowdik's JSON documents (rig files, crowdik/humanoid.h; scene files and role
// maps, crowdik::io): one parser with bounds, one way to refuse an unknown key, and the
// typed fields, each throwing ReadError with a sentence that names the field. A reader runs its
// body in ReadBoundary, which returns what was thrown as an Error.
#pragma once

#include <crowdik/error.h>

#include <glm/glm.hpp>
#include <nlohmann/json.hpp>

#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <span>
#include <string>
#include <string_view>
#include <utility>

namespace crowdik::json_reader {

using nlohmann::json;

// The one exception inside crowdik's readers: an Error on its way out to the reader's boundary
// (ReadBoundary), which returns it. Thrown with a sentence for a bad input (kInvalidInput), or
// with an Error of another code as it came (a file that cannot be read: kIo).
struct ReadError {
  Error error;
  explicit ReadError(std::string message) : error(ErrorCode::kInvalidInput, std::move(message)) {}
  explicit ReadError(Error e) : error(std::move(e)) {}
};

// Runs `read` (returning an Error) and returns what it returned or threw: a ReadError's Error
// as it is, nlohmann's exceptions (JSON it could not parse or convert) as kInvalidInput naming
// the document `what`.
template <class Read>
Error ReadBoundary(std::string_view what, Read&& read) {
  try {
    return read();
  } catch (const ReadError& e) {
    return e.error;
  } catch (const json::exception& e) {
    return InvalidInput(std::string(what) + " JSON: " + e.what());
  }
}

// A document is read whole and parsed: both are bounded before they are built (a hostile or
// broken file must not exhaust memory or the stack). `what` names the document in messages
// ("rig", "scene"). Refuses a key given twice in one object (nlohmann keeps the last one
// silently).
inline constexpr std::size_t kMaxDocumentBytes = std::size_t{16} << 20;
inline constexpr int kMaxDocumentDepth = 32;
json Parse(std::string_view text, const std::string& what);

// The edit distance of a and b (insertions, deletions, substitutions and swaps of neighbours),
// for the "did you mean" of an unknown key.
std::size_t EditDistance(std::string_view a, std::string_view b);

// Refuses a key the reader does not know (a misspelt "pole_wieght" would otherwise silently
// leave the default in place), with the known key it is closest to when that is at most two
// edits (a third of the key's length for short ones) away. Also refuses a non-object.
void Keys(const json& j, const std::string& what, std::span<const std::string_view> known);
inline void Keys(const json& j, const std::string& what,
                 std::initializer_list<std::string_view> known) {
  Keys(j, what, std::span(known.begin(), known.size()));
}

// j's member `key`, which the reader needs: refused, naming `what`, when missing.
const json& Field(const json& j, const char* key, const std::string& what);

// A finite number within float's range (read as a double and range-checked before narrowing).
float Number(const json& j, const std::string& what);
// A whole number in [0, max].
std::uint32_t Count(const json& j, const std::string& what, std::uint32_t max);
// An array of 3 numbers.
glm::vec3 Vec3(const json& j, const std::string& what);
// An array of 3 numbers, not zero, normalised.
glm::vec3 UnitVec3(const json& j, const std::string& what);
std::string Text(const json& j, const std::string& what);
bool Flag(const json& j, const std::string& what);

}  // namespace crowdik::json_reader
