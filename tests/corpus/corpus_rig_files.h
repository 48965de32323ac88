// Rig files for the corpus: rows that hand LoadRig a file's bytes (a file of tests/corpus/data/,
// or a shipped rig edited as a JSON document or as text) and the outcome it must have: refused
// with a sentence naming the key, joint or chain at fault and the rig left empty, or loaded.
#pragma once

#include "corpus.h"

#include <crowdik/humanoid.h>

#include <nlohmann/json.hpp>

#include <functional>
#include <string>
#include <vector>

namespace crowdik::corpus {

struct RigFileRow {
  std::string name;
  std::function<std::string()> check;  // returns the report's text (empty: as expected)
  Outcome outcome;                     // for the summary
  const char* fixme = nullptr;         // RowInfo::fixme
};

// The bytes of a file of tests/corpus/data/ or of a shipped rig (rigs/).
std::string DataFile(const std::string& name);
std::string ShippedRig(const std::string& name);

// The default rig's file, rigs/humanoid.json, parsed and edited by `edit`, as text.
using JsonEdit = std::function<void(nlohmann::json&)>;
std::string EditedRig(const JsonEdit& edit);
nlohmann::json& JointNamed(nlohmann::json& doc, const std::string& name);
nlohmann::json& ChainNamed(nlohmann::json& doc, const std::string& name);

// A row that loads `text()` and expects `expected` (kRefused with kInvalidInput and a message
// naming the input, or kSolved: loaded, and ValidateRig accepts the rig).
RigFileRow LoadRow(std::string name, std::function<std::string()> text, Expected expected,
                   const char* fixme = nullptr);
// A row that loads every proper prefix of `text()` (a valid rig, trailing whitespace cut):
// each must be refused as JSON ("rig JSON: ..."), without a crash; the whole text loads.
RigFileRow EveryPrefixRow(std::string name, std::function<std::string()> text);

// Registers a table's rows (category "rig_json"), each a test case of its own.
bool AddRigFileRows(const std::vector<RigFileRow>& rows);

}  // namespace crowdik::corpus
