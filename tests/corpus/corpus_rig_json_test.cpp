// Corpus rows of rig files, the document as a whole: files that are no JSON or no rig, keys
// misspelt or given twice, a value of the wrong kind where an object or array belongs, and the
// extremes of size and nesting (LoadRig reads files up to 16 MiB, nested up to 32 levels) and
// truncation. Files of tests/corpus/data/, or rigs/humanoid.json edited.
#include "corpus_rig_files.h"

namespace crowdik::corpus {

namespace {

using nlohmann::json;

std::function<std::string()> File(const char* name) {
  return [name] { return DataFile(name); };
}
std::function<std::string()> Text(std::string text) {
  return [text] { return text; };
}
std::function<std::string()> Edited(JsonEdit edit) {
  return [edit] { return EditedRig(edit); };
}

// The default rig with `value` as its comment (a key LoadRig does not read).
std::function<std::string()> WithComment(std::function<std::string()> value) {
  return [value] {
    std::string text = EditedRig([](json& doc) { doc["comment"] = 0; });
    const std::string key = "\"comment\":0";
    return text.replace(text.find(key), key.size(), "\"comment\":" + value());
  };
}

// The default rig's text padded with spaces to `bytes`.
std::function<std::string()> PaddedTo(std::size_t bytes) {
  return [bytes] {
    std::string text = ShippedRig("humanoid.json");
    text.resize(bytes, ' ');
    return text;
  };
}

// The table of this category's rows, one entry each: as long as the category has cases.
std::vector<RigFileRow> Rows() {
  const Expected not_json = Refused("rig JSON: [json.exception.parse_error.101]");
  const Expected not_object = Refused("a rig must be an object");
  const Expected too_deep = Refused("rig JSON nests deeper than 32 levels");
  constexpr std::size_t kMiB = std::size_t{1} << 20;
  return {
      LoadRow(
          "rig.json.shipped.humanoid", [] { return ShippedRig("humanoid.json"); }, Solved()),
      LoadRow(
          "rig.json.shipped.clavicle_arms",
          [] { return ShippedRig("humanoid_clavicle_arms.json"); }, Solved()),
      LoadRow(
          "rig.json.shipped.no_arm_ik", [] { return ShippedRig("humanoid_no_arm_ik.json"); },
          Solved()),
      LoadRow("rig.json.small_rig", File("small_rig.json"), Solved()),
      // nlohmann's parser skips a UTF-8 byte order mark.
      LoadRow("rig.json.file.byte_order_mark", File("bom.json"), Solved()),
      LoadRow(
          "rig.json.file.empty", File("empty.json"),
          Refused("rig JSON: [json.exception.parse_error.101] parse error at line 1, column 1")),
      LoadRow("rig.json.file.whitespace_only", File("whitespace_only.json"), not_json),
      LoadRow("rig.json.file.not_json", File("not_json.txt"),
              Refused("parse error at line 1, column 1: syntax error while parsing value")),
      LoadRow("rig.json.file.trailing_garbage", File("trailing_garbage.json"),
              Refused("parse error at line 17, column 3")),
      LoadRow("rig.json.file.two_documents", File("two_documents.json"),
              Refused("parse error at line 18, column 1")),
      LoadRow("rig.json.file.c_comment", File("c_comment.json"),
              Refused("parse error at line 3, column 3")),
      LoadRow("rig.json.file.nan_literal", File("nan_literal.json"),
              Refused("parse error at line 13, column 75")),
      LoadRow("rig.json.file.nul_byte", Text(std::string("{\"name\": \"a\0b\"}", 15)),
              Refused("parse error at line 1, column 12")),
      LoadRow("rig.json.file.invalid_utf8", Text("{\"name\": \"\xff\"}"),
              Refused("ill-formed UTF-8 byte")),
      LoadRow("rig.json.top.array", File("top_level_array.json"), not_object),
      LoadRow("rig.json.top.null", File("top_level_null.json"), not_object),
      LoadRow("rig.json.top.number", File("top_level_number.json"), not_object),
      LoadRow("rig.json.top.empty_object", File("empty_object.json"),
              Refused("a rig has no 'joints'")),
      LoadRow("rig.json.chains.missing", File("no_chains.json"), Refused("a rig has no 'chains'")),
      // A rig of joints alone (the animation carries them all) is a rig.
      LoadRow("rig.json.chains.empty", Edited([](json& doc) {
                doc["chains"] = json::array();
                doc.erase("sub_base");
              }),
              Solved()),
      LoadRow("rig.json.chains.number", Edited([](json& doc) { doc["chains"] = 5; }),
              Refused("chains must be an array of at most 8 chains")),
      LoadRow("rig.json.chains.9", Edited([](json& doc) {
                while (doc["chains"].size() < 9) doc["chains"].push_back(doc["chains"][0]);
              }),
              Refused("chains must be an array of at most 8 chains")),
      LoadRow("rig.json.chain.number", File("number_for_chain.json"),
              Refused("a chain must be an object")),
      LoadRow("rig.json.joints.object", Edited([](json& doc) { doc["joints"] = json::object(); }),
              Refused("joints must be an array of 1 to 64 joints")),
      LoadRow("rig.json.joints.empty", Edited([](json& doc) { doc["joints"] = json::array(); }),
              Refused("joints must be an array of 1 to 64 joints")),
      LoadRow("rig.json.joints.65", Edited([](json& doc) {
                for (int k = 0; doc["joints"].size() < 65; ++k)
                  doc["joints"].push_back({{"name", "extra_" + std::to_string(k)},
                                           {"parent", "head"},
                                           {"position", {0, 2, 0}}});
              }),
              Refused("joints must be an array of 1 to 64 joints")),
      LoadRow("rig.json.joint.number", Edited([](json& doc) { doc["joints"].push_back(5); }),
              Refused("a joint must be an object")),
      LoadRow("rig.json.grounding.number", Edited([](json& doc) { doc["grounding"] = 5; }),
              Refused("grounding must be an object")),
      LoadRow("rig.json.key.top.misspelt", File("misspelt_top_key.json"),
              Refused("a rig has an unknown key 'chians' (did you mean 'chains'?)")),
      // A key close to none: no suggestion, the known keys listed.
      LoadRow("rig.json.key.top.unrelated", Edited([](json& doc) { doc["colour"] = "red"; }),
              Refused("a rig has an unknown key 'colour' (known: ")),
      LoadRow("rig.json.key.grounding.misspelt",
              Edited([](json& doc) { doc["grounding"]["max_stpe"] = 0.3; }),
              Refused("grounding has an unknown key 'max_stpe'")),
      LoadRow("rig.json.key.joint.misspelt", Edited([](json& doc) {
                json& joint = JointNamed(doc, "thigh_l");
                joint["parnet"] = joint["parent"];
                joint.erase("parent");
              }),
              Refused("joint 'thigh_l' has an unknown key 'parnet' (did you mean 'parent'?)")),
      LoadRow(
          "rig.json.key.chain.misspelt", Edited([](json& doc) {
            json& leg = ChainNamed(doc, "leg_l");
            leg["pole_wieght"] = leg["pole_weight"];
            leg.erase("pole_weight");
          }),
          Refused("chain 'leg_l' has an unknown key 'pole_wieght' (did you mean 'pole_weight'?)")),
      LoadRow("rig.json.key.hinge.misspelt", Edited([](json& doc) {
                json& hinge = ChainNamed(doc, "leg_l")["limits"]["calf_l"]["hinge"];
                hinge["axsi"] = hinge["axis"];
                hinge.erase("axis");
              }),
              Refused("chain 'leg_l' joint 'calf_l' hinge has an unknown key 'axsi'")),
      LoadRow("rig.json.key.cone.misspelt", Edited([](json& doc) {
                json& cone = ChainNamed(doc, "arm_l")["limits"]["upperarm_l"]["cone"];
                cone["angel"] = cone["angle"];
                cone.erase("angle");
              }),
              Refused("chain 'arm_l' joint 'upperarm_l' cone has an unknown key 'angel'")),
      LoadRow("rig.json.limit.kind.hnige", File("limit_kind_hnige.json"),
              Refused("chain 'leg' joint 'calf' limit has an unknown key 'hnige'")),
      LoadRow("rig.json.duplicate.key", File("duplicate_key.json"),
              Refused("key 'iterations' appears twice in one object")),
      LoadRow("rig.json.duplicate.top_key",
              Text(R"({"name": "a", "name": "b", "joints": [], "chains": []})"),
              Refused("key 'name' appears twice in one object")),
      LoadRow("rig.json.duplicate.joint",
              Edited([](json& doc) { JointNamed(doc, "toe_r")["name"] = "toe_l"; }),
              Refused("joint 'toe_l' is defined twice")),
      LoadRow("rig.json.duplicate.chain",
              Edited([](json& doc) { ChainNamed(doc, "arm_r")["name"] = "arm_l"; }),
              Refused("chain 'arm_l' is defined twice")),
      // The extremes. A file of 100 MB, refused before it is parsed.
      LoadRow("rig.json.size.100_mb", PaddedTo(100 * kMiB),
              Refused("a rig file may have at most 16 MiB, this one has 104857600 bytes")),
      LoadRow("rig.json.size.16_mib", PaddedTo(16 * kMiB), Solved()),
      LoadRow("rig.json.size.16_mib_plus_1", PaddedTo(16 * kMiB + 1),
              Refused("a rig file may have at most 16 MiB")),
      // Nesting 10^6 deep, refused at level 33 (the parser's stack never holds more).
      LoadRow("rig.json.depth.1e6_arrays",
              WithComment([] { return std::string(1000000, '[') + std::string(1000000, ']'); }),
              too_deep),
      LoadRow("rig.json.depth.1e6_objects", WithComment([] {
                std::string text;
                for (int k = 0; k < 1000000; ++k) text += "{\"a\":";
                return text + "0" + std::string(1000000, '}');
              }),
              too_deep),
      LoadRow("rig.json.depth.1e6_unclosed", Text(std::string(1000000, '[')), too_deep),
      // The document is level 1 (the default rig "nests 7 deep", rig.cpp): 31 arrays in its
      // comment are 32 levels, the most README allows.
      LoadRow("rig.json.depth.32",
              WithComment([] { return std::string(31, '[') + std::string(31, ']'); }), Solved()),
      // A value in the 32nd level is taken (it once was refused: the check counted it a level).
      LoadRow("rig.json.depth.32_with_a_value",
              WithComment([] { return std::string(31, '[') + "0" + std::string(31, ']'); }),
              Solved()),
      LoadRow("rig.json.depth.33",
              WithComment([] { return std::string(32, '[') + std::string(32, ']'); }), too_deep),
      EveryPrefixRow("rig.json.truncated.small_rig", File("small_rig.json")),
      EveryPrefixRow("rig.json.truncated.humanoid", [] { return ShippedRig("humanoid.json"); }),
  };
}

[[maybe_unused]] const bool kRegistered = AddRigFileRows(Rows());

}  // namespace

}  // namespace crowdik::corpus
