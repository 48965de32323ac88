// The named bad-input corpus (issue 10, item 1): rows of tables, each a name, an input (a small
// edit of a clean input, or a file of tests/corpus/data/) and the outcome it must have, checked
// on both solvers. This header holds what every table shares: the outcomes, the bad float values,
// the report a check fills, and the registration that makes each row a Catch2 test case of its
// own (so that `corpus_tests --list-tests` and ctest list every row by name).
#pragma once

#include <crowdik/error.h>

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <functional>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

namespace crowdik::corpus {

inline constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
inline constexpr float kInf = std::numeric_limits<float>::infinity();
inline constexpr float kMax = std::numeric_limits<float>::max();
inline constexpr float kDenormal = std::numeric_limits<float>::denorm_min();

// The values every float field of a record meets, by the name a row gets.
struct BadFloat {
  const char* name;
  float value;
};
inline constexpr BadFloat kBadFloats[] = {
    {"nan", kNaN}, {"inf", kInf}, {"-inf", -kInf}, {"flt_max", kMax}, {"denormal", kDenormal}};

// What a row must do. kRefused: every solver returns an Error of `code` whose sentence contains
// `names` (the input at fault), the same sentence on both, and writes no output. kInvalid:
// exactly the batch items `items` are flagged INVALID with their documented outputs, and every
// other item's outputs are bit-identical to a clean run of the batch without them. kSolved:
// nothing refused or flagged INVALID, every output finite.
enum class Outcome { kRefused, kInvalid, kSolved };

struct Expected {
  Outcome outcome = Outcome::kSolved;
  ErrorCode code = ErrorCode::kNone;
  std::string names;
  std::vector<std::size_t> items;
};

inline Expected Refused(std::string names, ErrorCode code = ErrorCode::kInvalidInput) {
  return {Outcome::kRefused, code, std::move(names), {}};
}
inline Expected Invalid(std::vector<std::size_t> items) {
  return {Outcome::kInvalid, ErrorCode::kNone, {}, std::move(items)};
}
inline Expected Solved() { return {}; }

template <class T>
bool SameBits(const T& a, const T& b) {
  return std::memcmp(&a, &b, sizeof(T)) == 0;
}
template <class T>
bool SameBits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

// Bytes no solver writes (every word 0x5a5a5a5a: a finite float, no count or flag a solver
// returns): an output that still holds them was left untouched.
template <class T>
T Untouched() {
  T value;
  std::memset(&value, 0x5a, sizeof(T));
  return value;
}
template <class T>
bool AllUntouched(const std::vector<T>& values) {
  for (const T& v : values)
    if (!SameBits(v, Untouched<T>())) return false;
  return true;
}

// True when none of the record's 32-bit words is a NaN or infinity read as a float (records of
// crowdik are made of 4-byte scalars only, layout.h; the integer words of a status are small).
template <class T>
bool AllFinite(const T& record) {
  static_assert(sizeof(T) % 4 == 0);
  for (std::size_t w = 0; w < sizeof(T) / 4; ++w) {
    std::uint32_t bits;
    std::memcpy(&bits, reinterpret_cast<const char*>(&record) + 4 * w, 4);
    if ((bits & 0x7f800000u) == 0x7f800000u) return false;
  }
  return true;
}

// The problems a check found, one line each (the first few kept): empty when the row behaved as
// expected. A check reports rather than stops, so that a group of rows run on one solver names
// every row that failed.
class Report {
 public:
  template <class... Args>
  void Add(const Args&... what) {
    if (++count_ > 8) return;
    std::ostringstream s;
    (s << ... << what);
    text_ += s.str() + "\n";
  }
  const std::string& text() const { return text_; }

 private:
  std::size_t count_ = 0;
  std::string text_;
};

// Checks an Error against a kRefused expectation (`who` names the solver in the report).
inline void CheckRefusal(const Expected& expected, const Error& error, const char* who,
                         Report& report) {
  if (error.code != expected.code)
    report.Add(who, ": expected error code ", static_cast<int>(expected.code), ", got ",
               static_cast<int>(error.code), " (\"", error.message, "\")");
  else if (error.message.find(expected.names) == std::string::npos)
    report.Add(who, ": the message does not name '", expected.names, "': \"", error.message, "\"");
}

// The categories of the summary table, in its order.
inline constexpr const char* kCategories[] = {"chains",       "limits",     "rig_json", "rig_api",
                                              "terrains",     "humanoids",  "walkers",  "scenes",
                                              "heightfields", "characters", "clips",    "cli"};

// One row as the summary counts it.
struct RowInfo {
  std::string name;
  const char* category;
  Outcome outcome;
  // Not run until the library is fixed: the bug this row shows, with its reproduction in the
  // report of issue 10 (the row is registered hidden, tag [.fixme]).
  const char* fixme;
};

// Registers `check` as the Catch2 test case `info.name` (tags [corpus][<category>], hidden with
// [.fixme] when info.fixme is set), at static initialisation as TEST_CASE does. The check
// returns its report; the test case fails with its text. Names must be unique (Catch2 refuses a
// duplicate at start-up) and free of the characters a Catch2 test spec parses: , [ ] * ~ \.
bool RegisterRow(const RowInfo& info, std::function<std::string()> check);

// Every registered row, in registration order.
const std::vector<RowInfo>& Rows();

// Runs the rows of one table on a kernel in one process (the kernel built once): each row's
// report prefixed with its name, fixme rows left out. Returns the reports of the rows that
// failed, one after the other (empty when all passed), and how many ran.
template <class Row, class Check>
std::string RunGroup(const std::vector<Row>& rows, const Check& check, std::size_t& ran) {
  std::string failures;
  for (const Row& row : rows) {
    if (row.fixme != nullptr) continue;
    ++ran;
    const std::string text = check(row);
    if (!text.empty()) failures += "row " + row.name + ":\n" + text;
  }
  return failures;
}

}  // namespace crowdik::corpus
