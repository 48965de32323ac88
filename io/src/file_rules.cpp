// The file rules of crowdik::io (file_rules.h).
#include "file_rules.h"

#include "json_reader.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <system_error>

namespace crowdik::file_rules {

std::filesystem::path Inside(const std::filesystem::path& folder, std::string_view name,
                             const std::string& what, Within within) {
  using json_reader::ReadError;
  // Built by appending: GCC 12 misreads "'" + std::string(...) as an overlapping copy
  // (-Wrestrict).
  std::string quoted(1, '\'');
  quoted.append(name).push_back('\'');
  if (name.empty()) throw ReadError(what + " is empty: it must name a file");
  if (name.find('\0') != std::string_view::npos)
    throw ReadError(what + " holds a zero byte: it must name a file");
  const std::filesystem::path written(name);
  if (written.is_absolute())
    throw ReadError(what + " " + quoted + " is an absolute path: name it relative to its folder");
  std::error_code ec;
  const std::filesystem::path root =
      std::filesystem::weakly_canonical(folder.empty() ? std::filesystem::path(".") : folder, ec);
  if (ec) throw ReadError(what + " " + quoted + ": its folder cannot be resolved: " + ec.message());
  const std::filesystem::path resolved = std::filesystem::weakly_canonical(root / written, ec);
  if (ec) throw ReadError(what + " " + quoted + " cannot be resolved: " + ec.message());
  // Component by component: "/a/bc" is not inside "/a/b".
  const auto [r, p] = std::mismatch(root.begin(), root.end(), resolved.begin(), resolved.end());
  if (r != root.end())
    throw ReadError(what + " " + quoted + " is outside " +
                    (within == Within::kNamingFile ? "the folder of the file that names it ("
                                                   : "the output folder (") +
                    root.string() + ") once its links are followed: " +
                    (within == Within::kNamingFile
                         ? "a file may name only files in its own folder or below; copy it there"
                         : "outputs are written only inside the output folder"));
  return resolved;
}

Error ReadRegularFile(const std::filesystem::path& path, std::size_t max_bytes,
                      std::string& bytes) {
  const std::string name = path.string();
  const auto system = [&](const char* verb) {
    return Error{ErrorCode::kIo,
                 "cannot " + std::string(verb) + " " + name + ": " + std::strerror(errno)};
  };
  // O_NONBLOCK: opening a FIFO with no writer returns at once instead of waiting for one; the
  // fstat below then refuses it.
  const int fd = ::open(name.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
  if (fd < 0) return system("read");
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0) return system("read");
  if (!S_ISREG(st.st_mode))
    return InvalidInput(name +
                        " is not a regular file (a folder, FIFO, socket or device): crowdik "
                        "reads only regular files");
  if (static_cast<std::uint64_t>(st.st_size) > max_bytes)
    return InvalidInput(name + " has " + std::to_string(st.st_size) +
                        " bytes; it may have at most " + std::to_string(max_bytes));
  std::string text(static_cast<std::size_t>(st.st_size), '\0');
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::read(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return system("read");
    if (n == 0) return {ErrorCode::kIo, "cannot read " + name + ": it became shorter while read"};
    done += static_cast<std::size_t>(n);
  }
  bytes = std::move(text);
  return {};
}

}  // namespace crowdik::file_rules
