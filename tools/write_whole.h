// Files written whole or not at all, for every file the tools write (pictures, the bench's
// JSON): a run killed mid-write must not leave a truncated file under the name a user opens.
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <system_error>

namespace crowdik {

// `write` writes the whole file to the path it is given (`path` + ".part") and returns empty,
// or why it could not; the part is then renamed onto `path`, which within one directory is
// atomic on POSIX. On failure the part is removed and the reason returned.
inline std::string WriteWhole(const std::string& path,
                              const std::function<std::string(const std::string&)>& write) {
  const std::string part = path + ".part";
  std::string error = write(part);
  std::error_code ec;
  if (error.empty()) {
    std::filesystem::rename(part, path, ec);
    if (ec) error = "cannot write " + path + ": " + ec.message();
  }
  if (!error.empty()) std::filesystem::remove(part, ec);
  return error;
}

}  // namespace crowdik
