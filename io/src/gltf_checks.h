// What crowdik::io checks in a glTF file before tinygltf parses it (docs/SECURITY.md): the
// container (a GLB's header and JSON chunk, version 2 only), the JSON's nesting depth, the glTF
// version, and every URI of its buffers and images. tinygltf's JSON conversion recurses once per
// nesting level and opens whatever file a URI names; these checks bound the first and decide the
// second. Each throws json_reader::ReadError with a sentence naming the part of the file at fault.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <set>
#include <span>
#include <string>
#include <string_view>

namespace crowdik::gltf {

// The deepest nesting of arrays and objects a glTF file's JSON may have. glTF's own structure
// needs about 6 levels; the rest is room for extras and extensions.
inline constexpr int kMaxGltfDepth = 64;

// The external buffer files a glTF file may read: each resolved inside the folder of the file
// (file_rules::Inside) and a regular file when checked. tinygltf is given only these; images are
// never read (crowdik decodes no texture).
struct ExternalFiles {
  std::set<std::string> buffers;  // resolved paths
};

// The JSON text of a .gltf file or of a .glb's JSON chunk; refuses a GLB whose header or chunk
// is malformed or whose version is not 2.
std::string_view GltfJson(std::span<const std::uint8_t> file);

// Refuses JSON whose arrays and objects nest deeper than kMaxGltfDepth (brackets inside strings
// do not count), without building anything.
void CheckNesting(std::string_view json);

// Checks the parsed document's version (2.x) and its buffers' and images' URIs: a data: URI must
// be of a glTF media type (buffers application/octet-stream or application/gltf-buffer, images
// image/*); any other URI is a relative file name, percent escapes decoded as tinygltf decodes
// them, that must resolve inside `base` to a regular file (buffers; images are not opened).
ExternalFiles CheckUris(std::string_view json, const std::filesystem::path& base);

// The file an image's URI names (not a data: URI), resolved as a buffer's: percent escapes
// decoded, inside `base` (file_rules::Inside); refuses a URI with a scheme or outside `base`,
// naming `what`. Opens nothing.
std::filesystem::path ImageFile(const std::string& uri, const std::filesystem::path& base,
                                const std::string& what);

}  // namespace crowdik::gltf
