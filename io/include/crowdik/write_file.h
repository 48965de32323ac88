// crowdik/write_file.h: files written whole or not at all, for every file crowdik writes (the
// crowd's .glb and BVH, the viewer page, pictures, stats, the bench's JSON): a run killed
// mid-write leaves no truncated file under the name a user opens.
#pragma once

#include <crowdik/error.h>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <string_view>

namespace crowdik {

// `write` writes the whole file to the path it is given (`path` + ".part") and returns no error,
// or why it could not; the part is then renamed onto `path`, which within one directory is
// atomic on POSIX. On failure the part is removed and the error returned (kIo, naming the file
// and the system's reason).
// The part is created before `write` runs, new (O_CREAT | O_EXCL) and not through a link
// (O_NOFOLLOW): a link or file already under the part's name (a planted one, or one a killed run
// left) is removed first, never written through. It is renamed only while it is still the file
// created (same device and inode, a regular file). A link under `path` itself is replaced, not
// followed.
Error WriteWhole(const std::string& path,
                 const std::function<Error(const std::string& part)>& write);

// `bytes` written to `path` whole (WriteWhole), through the part's descriptor.
Error WriteBytes(const std::string& path, std::string_view bytes);

// Whether `bytes` fit beside `path` before it is written: a probe file (`path` + ".probe",
// created as WriteWhole creates its part) gets that many bytes allocated (posix_fallocate) and
// is removed. kIo with the system's reason ("No space left on device") and the size asked for
// when they do not fit or the folder cannot be written.
Error CheckRoomFor(const std::string& path, std::uint64_t bytes);

// `name`, an output's path relative to the output folder `folder`, its folders resolved with
// every link followed (they need not exist yet) and its file name kept as written (a link there
// is replaced when the file is written, not followed): kInvalidInput naming it when it is
// absolute or its folder resolves outside `folder` (a linked sub-folder pointing elsewhere).
Error ResolveOutput(const std::filesystem::path& folder, const std::string& name,
                    std::filesystem::path& resolved);

// kIo: "cannot VERB PATH: REASON", the reason being the system's for the last call that failed
// (errno).
Error IoError(std::string_view verb, const std::string& path);

}  // namespace crowdik
