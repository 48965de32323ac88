#include <crowdik/write_file.h>

#include "file_rules.h"
#include "json_reader.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <system_error>

namespace crowdik {

namespace {

// The part file's identity as created, so that the rename moves that file and no other.
struct Part {
  int fd = -1;
  dev_t dev = 0;
  ino_t ino = 0;
};

// Creates `part` afresh: O_EXCL never opens an existing file and O_NOFOLLOW never follows a
// link, so a link planted under the part's name cannot aim the write elsewhere. A part left by a
// killed run (or planted) is removed first: unlink removes a link itself, never its target.
Error CreatePart(const std::string& part, Part& out) {
  for (int attempt = 0; attempt < 2; ++attempt) {
    const int fd = ::open(part.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
    if (fd >= 0) {
      struct stat st {};
      if (::fstat(fd, &st) != 0) {
        const Error error = IoError("write", part);
        ::close(fd);
        return error;
      }
      out = {fd, st.st_dev, st.st_ino};
      return {};
    }
    if (errno != EEXIST || attempt > 0) return IoError("write", part);
    struct stat st {};
    if (::lstat(part.c_str(), &st) == 0 && S_ISDIR(st.st_mode))
      return {ErrorCode::kIo, "cannot write " + part + ": a folder has that name"};
    if (::unlink(part.c_str()) != 0) return IoError("remove the leftover", part);
  }
  return IoError("write", part);
}

// Whether `part` is still the file CreatePart made (not replaced by a link or another file).
bool SamePart(const std::string& part, const Part& made) {
  struct stat st {};
  return ::lstat(part.c_str(), &st) == 0 && S_ISREG(st.st_mode) && st.st_dev == made.dev &&
         st.st_ino == made.ino;
}

// Writes the part, checks it, renames it onto `path`; removes it on any failure.
Error Finish(const std::string& path, const std::string& part, const Part& made, Error error) {
  if (!error && !SamePart(part, made))
    error = {ErrorCode::kIo, "cannot write " + path + ": its part file " + part +
                                 " was replaced while it was written"};
  if (!error && std::rename(part.c_str(), path.c_str()) != 0) error = IoError("write", path);
  if (error && SamePart(part, made)) ::unlink(part.c_str());
  return error;
}

}  // namespace

Error IoError(std::string_view verb, const std::string& path) {
  const int reason = errno;
  return {ErrorCode::kIo,
          "cannot " + std::string(verb) + " " + path + ": " + std::strerror(reason)};
}

Error WriteWhole(const std::string& path,
                 const std::function<Error(const std::string& part)>& write) {
  const std::string part = path + ".part";
  Part made;
  if (Error error = CreatePart(part, made)) return error;
  ::close(made.fd);
  return Finish(path, part, made, write(part));
}

Error WriteBytes(const std::string& path, std::string_view bytes) {
  const std::string part = path + ".part";
  Part made;
  if (Error error = CreatePart(part, made)) return error;
  // Written through the descriptor CreatePart opened: nothing is opened by name again.
  Error error;
  std::size_t done = 0;
  while (!error && done < bytes.size()) {
    const ssize_t n = ::write(made.fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0)
      error = IoError("write", part);
    else
      done += static_cast<std::size_t>(n);
  }
  if (::close(made.fd) != 0 && !error) error = IoError("write", part);
  return Finish(path, part, made, error);
}

Error CheckRoomFor(const std::string& path, std::uint64_t bytes) {
  const std::string probe = path + ".probe";
  Part made;
  if (Error error = CreatePart(probe, made)) return error;
  Error error;
  if (bytes > 0) {
    const int reason = ::posix_fallocate(made.fd, 0, static_cast<off_t>(bytes));
    if (reason != 0)
      error = {ErrorCode::kIo, "cannot write " + path + " (about " +
                                   std::to_string((bytes + (1u << 20) - 1) >> 20) +
                                   " MiB): " + std::strerror(reason)};
  }
  ::close(made.fd);
  if (SamePart(probe, made)) ::unlink(probe.c_str());
  return error;
}

Error ResolveOutput(const std::filesystem::path& folder, const std::string& name,
                    std::filesystem::path& resolved) {
  // The folder that will hold the output is resolved, not the output's own name: a link there
  // is replaced by the rename (WriteWhole), never followed.
  try {
    const std::filesystem::path written(name);
    const std::filesystem::path parent = written.parent_path();
    resolved =
        file_rules::Inside(folder, parent.empty() ? "." : parent.string(),
                           "output '" + name + "': its folder", file_rules::Within::kOutputFolder) /
        written.filename();
    return {};
  } catch (const json_reader::ReadError& e) {
    return e.error;
  }
}

}  // namespace crowdik
