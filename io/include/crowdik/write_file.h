// crowdik/write_file.h: files written whole or not at all, for every file crowdik writes (the
// crowd's .glb and BVH, the viewer page, pictures, stats, the bench's JSON): a run killed
// mid-write leaves no truncated file under the name a user opens.
#pragma once

#include <crowdik/error.h>

#include <functional>
#include <string>
#include <string_view>

namespace crowdik {

// `write` writes the whole file to the path it is given (`path` + ".part") and returns no error,
// or why it could not; the part is then renamed onto `path`, which within one directory is
// atomic on POSIX. On failure the part is removed and the error returned (kIo, naming the file
// and the system's reason).
Error WriteWhole(const std::string& path,
                 const std::function<Error(const std::string& part)>& write);

// `bytes` written to `path` whole (WriteWhole).
Error WriteBytes(const std::string& path, std::string_view bytes);

// kIo: "cannot VERB PATH: REASON", the reason being the system's for the last call that failed
// (errno).
Error IoError(std::string_view verb, const std::string& path);

}  // namespace crowdik
