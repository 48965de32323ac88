// The corpus's registry: each row a Catch2 test case of its own, and the summary of all rows.
#include "corpus.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdio>
#include <map>
#include <memory>

namespace crowdik::corpus {

namespace {

std::vector<RowInfo>& MutableRows() {
  static std::vector<RowInfo> rows;
  return rows;
}

// Catch2 v2 runs a test case through an ITestInvoker; TEST_CASE makes one of a function, a row
// needs one that holds its check.
class RowInvoker : public Catch::ITestInvoker {
 public:
  explicit RowInvoker(std::function<std::string()> check) : check_(std::move(check)) {}
  void invoke() const override {
    const std::string report = check_();
    INFO(report);
    REQUIRE(report.empty());
  }

 private:
  std::function<std::string()> check_;
};

}  // namespace

bool RegisterRow(const RowInfo& info, std::function<std::string()> check) {
  MutableRows().push_back(info);
  const std::string tags =
      std::string("[corpus][") + info.category + "]" + (info.fixme ? "[.fixme]" : "");
  // AutoReg hands the invoker to Catch2's registry, which owns it from then on.
  const Catch::AutoReg registration(new RowInvoker(std::move(check)), CATCH_INTERNAL_LINEINFO,
                                    Catch::StringRef(), Catch::NameAndTags{info.name, tags});
  return true;
}

const std::vector<RowInfo>& Rows() { return MutableRows(); }

}  // namespace crowdik::corpus

using namespace crowdik::corpus;

// The closing note's table: rows per category and outcome (a kRefused row ends in a clear
// error, a kInvalid row in INVALID items beside solved ones, a kSolved row in a solve).
TEST_CASE("corpus.summary", "[summary]") {
  struct Counts {
    std::size_t cases = 0, refused = 0, invalid = 0, solved = 0, fixme = 0;
    void Add(const RowInfo& row) {
      ++cases;
      refused += row.outcome == Outcome::kRefused;
      invalid += row.outcome == Outcome::kInvalid;
      solved += row.outcome == Outcome::kSolved;
      fixme += row.fixme != nullptr;
    }
  };
  std::map<std::string, Counts> by_category;
  Counts all;
  for (const RowInfo& row : Rows()) {
    INFO(row.name);
    CHECK(std::find(std::begin(kCategories), std::end(kCategories), std::string(row.category)) !=
          std::end(kCategories));
    by_category[row.category].Add(row);
    all.Add(row);
  }
  std::printf(
      "| category | cases | clear errors | INVALID | solved | fixme (hidden) "
      "|\n|---|---:|---:|---:|---:|---:|\n");
  for (const char* category : kCategories) {
    const Counts& c = by_category[category];
    std::printf("| %s | %zu | %zu | %zu | %zu | %zu |\n", category, c.cases, c.refused, c.invalid,
                c.solved, c.fixme);
  }
  std::printf("| all | %zu | %zu | %zu | %zu | %zu |\n", all.cases, all.refused, all.invalid,
              all.solved, all.fixme);
  for (const RowInfo& row : Rows())
    if (row.fixme != nullptr) std::printf("fixme: %s: %s\n", row.name.c_str(), row.fixme);
  CHECK(all.cases - all.fixme >= 150);
}
