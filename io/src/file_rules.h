// The rules crowdik::io follows for every file that another file names (a scene's character,
// clip and ground files, a glTF file's buffers), docs/SECURITY.md: such a file is only read when
// it resolves inside the folder of the file that names it, and only when it is a regular file.
// Files named by the caller (a path given to a loader or on the command line) are the caller's
// choice and are only held to the second rule.
#pragma once

#include <crowdik/error.h>

#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>

namespace crowdik::file_rules {

// `name`, as written in a file whose folder is `folder` (empty: the working directory), or an
// output's name in the output folder `folder`, resolved with every symbolic link followed
// (std::filesystem::weakly_canonical: the parts that do not exist yet are taken as written).
// Throws json_reader::ReadError naming `what` and `name` when the name is empty or absolute or
// when the resolved path is not `folder` itself or below it; `within` words the rule.
enum class Within { kNamingFile, kOutputFolder };
std::filesystem::path Inside(const std::filesystem::path& folder, std::string_view name,
                             const std::string& what, Within within = Within::kNamingFile);

// Reads the whole regular file at `path`, at most `max_bytes`, into `bytes`. The file is checked
// with fstat on the descriptor opened non-blocking, before any byte is read: a FIFO, device or
// folder is refused (kInvalidInput) without waiting on it, as is a larger file; a file that cannot
// be opened or read is kIo with the system's reason.
Error ReadRegularFile(const std::filesystem::path& path, std::size_t max_bytes, std::string& bytes);

}  // namespace crowdik::file_rules
