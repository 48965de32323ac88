// The shared JSON field readers (json_reader.h).
#include "json_reader.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <vector>

namespace crowdik::json_reader {

json Parse(std::string_view text, const std::string& what) {
  if (text.size() > kMaxDocumentBytes)
    throw ReadError("a " + what + " file may have at most 16 MiB, this one has " +
                    std::to_string(text.size()) + " bytes");
  std::vector<std::set<std::string>> keys;  // of each object being parsed, innermost last
  const json::parser_callback_t check = [&keys, &what](int depth, json::parse_event_t event,
                                                       json& parsed) {
    // nlohmann gives a container's start the depth of the level it opens, less one (the top
    // level's is 0), and a value inside the depth of its container's level: a 33rd level is
    // refused as it opens, a value in the 32nd taken.
    const bool opens =
        event == json::parse_event_t::object_start || event == json::parse_event_t::array_start;
    if (depth > kMaxDocumentDepth || (opens && depth >= kMaxDocumentDepth))
      throw ReadError(what + " JSON nests deeper than " + std::to_string(kMaxDocumentDepth) +
                      " levels");
    if (event == json::parse_event_t::object_start) keys.emplace_back();
    if (event == json::parse_event_t::object_end) keys.pop_back();
    if (event == json::parse_event_t::key && !keys.back().insert(parsed.get<std::string>()).second)
      throw ReadError("key '" + parsed.get<std::string>() + "' appears twice in one object");
    return true;
  };
  return json::parse(text, check);
}

std::size_t EditDistance(std::string_view a, std::string_view b) {
  std::vector<std::vector<std::size_t>> d(a.size() + 1, std::vector<std::size_t>(b.size() + 1));
  for (std::size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
  for (std::size_t k = 0; k <= b.size(); ++k) d[0][k] = k;
  for (std::size_t i = 1; i <= a.size(); ++i)
    for (std::size_t k = 1; k <= b.size(); ++k) {
      d[i][k] =
          std::min({d[i - 1][k] + 1, d[i][k - 1] + 1, d[i - 1][k - 1] + (a[i - 1] != b[k - 1])});
      if (i > 1 && k > 1 && a[i - 1] == b[k - 2] && a[i - 2] == b[k - 1])
        d[i][k] = std::min(d[i][k], d[i - 2][k - 2] + 1);
    }
  return d[a.size()][b.size()];
}

void Keys(const json& j, const std::string& what, std::span<const std::string_view> known) {
  if (!j.is_object()) throw ReadError(what + " must be an object");
  for (const auto& item : j.items()) {
    if (std::find(known.begin(), known.end(), item.key()) != known.end()) continue;
    std::string list, closest;
    std::size_t best = std::min<std::size_t>(2, (item.key().size() + 2) / 3) + 1;
    for (const std::string_view k : known) {
      list += (list.empty() ? "" : ", ") + std::string(k);
      // The lengths' difference bounds the distance from below: a 16 MiB key costs nothing.
      const std::size_t apart = item.key().size() > k.size() ? item.key().size() - k.size()
                                                             : k.size() - item.key().size();
      if (apart >= best) continue;
      if (const std::size_t e = EditDistance(item.key(), k); e < best) {
        best = e;
        closest = k;
      }
    }
    const std::string key = item.key().size() > 64 ? item.key().substr(0, 64) + "..." : item.key();
    throw ReadError(what + " has an unknown key '" + key + "'" +
                    (closest.empty() ? "" : " (did you mean '" + closest + "'?)") +
                    " (known: " + list + ")");
  }
}

const json& Field(const json& j, const char* key, const std::string& what) {
  const auto found = j.find(key);
  if (found == j.end()) throw ReadError(what + " has no '" + key + "'");
  return *found;
}

float Number(const json& j, const std::string& what) {
  if (!j.is_number()) throw ReadError(what + " must be a number");
  // A double beyond float's range does not convert.
  const double v = j.get<double>();
  if (!std::isfinite(v) || std::abs(v) > std::numeric_limits<float>::max())
    throw ReadError(what + " must be finite, within float's range");
  return static_cast<float>(v);
}

std::uint32_t Count(const json& j, const std::string& what, std::uint32_t max) {
  if (j.is_number_unsigned() && j.get<std::uint64_t>() <= max)
    return static_cast<std::uint32_t>(j.get<std::uint64_t>());
  throw ReadError(what + " must be a whole number from 0 to " + std::to_string(max));
}

glm::vec3 Vec3(const json& j, const std::string& what) {
  if (!j.is_array() || j.size() != 3) throw ReadError(what + " must be an array of 3 numbers");
  return {Number(j[0], what), Number(j[1], what), Number(j[2], what)};
}

glm::vec3 UnitVec3(const json& j, const std::string& what) {
  const glm::vec3 v = Vec3(j, what);
  const float l = std::sqrt(glm::dot(v, v));
  if (l < 1e-6f) throw ReadError(what + " must not be zero");
  return v / l;
}

std::string Text(const json& j, const std::string& what) {
  if (!j.is_string()) throw ReadError(what + " must be a string");
  return j.get<std::string>();
}

bool Flag(const json& j, const std::string& what) {
  if (!j.is_boolean()) throw ReadError(what + " must be true or false");
  return j.get<bool>();
}

}  // namespace crowdik::json_reader
