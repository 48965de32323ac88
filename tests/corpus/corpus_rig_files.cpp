// Loading rig files for the corpus rows (corpus_rig_files.h).
#include "corpus_rig_files.h"

#include <fstream>
#include <sstream>
#include <stdexcept>

namespace crowdik::corpus {

namespace {

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// The rig must be left empty by a refusal (LoadRig's contract).
bool Empty(const Rig& rig) {
  return rig.joints.empty() && rig.chains.empty() && rig.limits.empty() &&
         rig.joint_names.empty() && rig.chain_names.empty();
}

}  // namespace

std::string DataFile(const std::string& name) {
  return ReadFile(std::string(CROWDIK_CORPUS_DATA) + "/" + name);
}
std::string ShippedRig(const std::string& name) {
  return ReadFile(std::string(CROWDIK_RIG_DIR) + "/" + name);
}

std::string EditedRig(const JsonEdit& edit) {
  nlohmann::json doc = nlohmann::json::parse(ShippedRig("humanoid.json"));
  edit(doc);
  return doc.dump();
}

nlohmann::json& JointNamed(nlohmann::json& doc, const std::string& name) {
  for (nlohmann::json& j : doc["joints"])
    if (j["name"] == name) return j;
  throw std::runtime_error("the rig has no joint " + name);
}

nlohmann::json& ChainNamed(nlohmann::json& doc, const std::string& name) {
  for (nlohmann::json& c : doc["chains"])
    if (c["name"] == name) return c;
  throw std::runtime_error("the rig has no chain " + name);
}

RigFileRow LoadRow(std::string name, std::function<std::string()> text, Expected expected,
                   const char* fixme) {
  const Outcome outcome = expected.outcome;
  return {std::move(name),
          [text, expected] {
            Report report;
            Rig rig;
            const Error error = LoadRig(text(), rig);
            if (expected.outcome == Outcome::kRefused) {
              CheckRefusal(expected, error, "LoadRig", report);
              if (!Empty(rig)) report.Add("LoadRig refused the rig, yet left it filled");
            } else if (error) {
              report.Add("LoadRig refused: ", error.message);
            } else if (const Error invalid = ValidateRig(rig)) {
              report.Add("LoadRig loaded a rig that ValidateRig refuses: ", invalid.message);
            }
            return report.text();
          },
          outcome, fixme};
}

RigFileRow EveryPrefixRow(std::string name, std::function<std::string()> text) {
  return {std::move(name),
          [text] {
            std::string whole = text();
            whole.erase(whole.find_last_not_of(" \t\r\n") + 1);
            Report report;
            Rig rig;
            for (std::size_t size = 0; size < whole.size(); ++size) {
              const Error error = LoadRig(std::string_view(whole).substr(0, size), rig);
              if (error.code != ErrorCode::kInvalidInput ||
                  !error.message.starts_with("rig JSON: ") || !Empty(rig))
                report.Add("the first ", size, " bytes: \"", error.message, "\"");
            }
            if (const Error error = LoadRig(whole, rig))
              report.Add("the whole file: ", error.message);
            return report.text();
          },
          Outcome::kRefused};
}

bool AddRigFileRows(const std::vector<RigFileRow>& rows) {
  for (const RigFileRow& row : rows)
    RegisterRow({row.name, "rig_json", row.outcome, row.fixme}, row.check);
  return true;
}

}  // namespace crowdik::corpus
