// Helpers of the corpus rows of the user's own files (corpus_scenes_test.cpp,
// corpus_characters_test.cpp): files read whole, JSON files edited, a reader's error checked
// against the row's expectation, and a table of rows registered.
#pragma once

#include "corpus.h"

#include <crowdik/character.h>
#include <crowdik/scene.h>

#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace crowdik::corpus {

using JsonEdit = std::function<void(nlohmann::json&)>;

// A file's bytes (the reader's message when it cannot be read: the row then fails on it).
inline std::string Bytes(const std::filesystem::path& path) {
  std::string bytes;
  if (Error error = ReadFile(path, kMaxGltfBytes, bytes)) return error.message;
  return bytes;
}

// A JSON file (a .gltf, a role map) parsed, edited by `edit` and written again.
inline std::function<std::string()> Edited(std::filesystem::path path, JsonEdit edit = {}) {
  return [path, edit] {
    nlohmann::json doc = nlohmann::json::parse(Bytes(path));
    if (edit) edit(doc);
    return doc.dump();
  };
}

// The row's check against what it expects, `who` naming the reader.
inline std::string CheckError(const Expected& expected, const Error& error, const char* who) {
  Report report;
  if (expected.outcome == Outcome::kRefused)
    CheckRefusal(expected, error, who, report);
  else if (error)
    report.Add(who, ": refused a good input: ", error.message);
  return report.text();
}

// Registers each row of a table as a corpus row of `category`, checked by `check`.
template <class Row>
bool Register(const std::vector<Row>& rows, const char* category,
              std::string (*check)(const Row&)) {
  for (const Row& row : rows)
    RegisterRow({row.name, category, row.expected.outcome, nullptr},
                [row, check] { return check(row); });
  return true;
}

}  // namespace crowdik::corpus
