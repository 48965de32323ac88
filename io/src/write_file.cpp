#include <crowdik/write_file.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <system_error>

namespace crowdik {

Error IoError(std::string_view verb, const std::string& path) {
  const int reason = errno;
  return {ErrorCode::kIo,
          "cannot " + std::string(verb) + " " + path + ": " + std::strerror(reason)};
}

Error WriteWhole(const std::string& path,
                 const std::function<Error(const std::string& part)>& write) {
  const std::string part = path + ".part";
  Error error = write(part);
  std::error_code ec;
  if (!error) {
    std::filesystem::rename(part, path, ec);
    if (ec) error = {ErrorCode::kIo, "cannot write " + path + ": " + ec.message()};
  }
  if (error) std::filesystem::remove(part, ec);
  return error;
}

Error WriteBytes(const std::string& path, std::string_view bytes) {
  return WriteWhole(path, [&](const std::string& part) -> Error {
    std::FILE* f = std::fopen(part.c_str(), "wb");
    if (f == nullptr) return IoError("write", part);
    const bool written = std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
    if (!written) {
      const Error error = IoError("write", part);
      std::fclose(f);
      return error;
    }
    if (std::fclose(f) != 0) return IoError("write", part);
    return {};
  });
}

}  // namespace crowdik
