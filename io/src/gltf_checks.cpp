// The checks a glTF file passes before tinygltf parses it (gltf_checks.h).
#include "gltf_checks.h"

#include "file_rules.h"
#include "json_reader.h"

#include <sys/stat.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>

namespace crowdik::gltf {

using json_reader::json;
using json_reader::ReadError;

namespace {

std::uint32_t Le32(std::span<const std::uint8_t> b, std::size_t at) {
  return static_cast<std::uint32_t>(b[at]) | (static_cast<std::uint32_t>(b[at + 1]) << 8) |
         (static_cast<std::uint32_t>(b[at + 2]) << 16) |
         (static_cast<std::uint32_t>(b[at + 3]) << 24);
}

[[noreturn]] void RefuseVersion1() {
  throw ReadError("glTF 1.0 is not supported: re-export the file as glTF 2.0");
}

int HexDigit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

// A URI's percent escapes decoded, and '+' read as a space, as tinygltf reads a file URI (so that
// the file checked here is the one it asks for); an escape that is not two hex digits is refused.
std::string DecodeUri(const std::string& uri, const std::string& what) {
  std::string out;
  for (std::size_t i = 0; i < uri.size(); ++i) {
    if (uri[i] == '+') {
      out += ' ';
    } else if (uri[i] == '%') {
      const int hi = i + 2 < uri.size() ? HexDigit(uri[i + 1]) : -1;
      const int lo = i + 2 < uri.size() ? HexDigit(uri[i + 2]) : -1;
      if (hi < 0 || lo < 0)
        throw ReadError(what + " has a '%' that is not followed by two hex digits");
      out += static_cast<char>(hi * 16 + lo);
      i += 2;
    } else {
      out += uri[i];
    }
  }
  return out;
}

// Whether a URI starts with a scheme ("http:", "file:"): RFC 3986's letter, then letters,
// digits, '+', '-' or '.', then ':'.
bool HasScheme(const std::string& uri) {
  std::size_t i = 0;
  while (i < uri.size() && (std::isalnum(static_cast<unsigned char>(uri[i])) || uri[i] == '+' ||
                            uri[i] == '-' || uri[i] == '.'))
    ++i;
  return i > 0 && i < uri.size() && uri[i] == ':' &&
         std::isalpha(static_cast<unsigned char>(uri[0]));
}

bool StartsWith(const std::string& s, std::string_view prefix) {
  return s.compare(0, prefix.size(), prefix) == 0;
}

void CheckDataUri(const std::string& uri, bool buffer, const std::string& what) {
  constexpr std::string_view kBufferTypes[] = {"data:application/octet-stream;base64,",
                                               "data:application/gltf-buffer;base64,"};
  if (buffer ? StartsWith(uri, kBufferTypes[0]) || StartsWith(uri, kBufferTypes[1])
             : StartsWith(uri, "data:image/"))
    return;
  const std::size_t end = uri.find_first_of(";,");
  std::string type =
      uri.substr(5, end == std::string::npos ? 40 : std::min<std::size_t>(end - 5, 40));
  throw ReadError(what + " is a data: URI of type '" + type + "': " +
                  (buffer ? "a buffer's must be application/octet-stream or "
                            "application/gltf-buffer, base64-encoded"
                          : "an image's must be an image/ type"));
}

// The buffer file a URI names, checked (gltf_checks.h).
std::string BufferFile(const std::string& uri, const std::filesystem::path& base,
                       const std::string& what) {
  if (HasScheme(uri))
    throw ReadError(what + " '" + uri +
                    "' is not a file name: crowdik reads only files beside the glTF file");
  const std::filesystem::path path = file_rules::Inside(base, DecodeUri(uri, what), what);
  // stat, not open: opening a FIFO would wait for a writer.
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0)
    throw ReadError(what + " '" + uri +
                    "' names no file that can be read: " + std::strerror(errno));
  if (!S_ISREG(st.st_mode))
    throw ReadError(what + " '" + uri +
                    "' is not a regular file (a folder, FIFO, socket or device)");
  return path.string();
}

}  // namespace

std::filesystem::path ImageFile(const std::string& uri, const std::filesystem::path& base,
                                const std::string& what) {
  if (HasScheme(uri))
    throw ReadError(what + " '" + uri +
                    "' is not a file name: crowdik reads only files beside the glTF file");
  return file_rules::Inside(base, DecodeUri(uri, what), what);
}

std::string_view GltfJson(std::span<const std::uint8_t> file) {
  const bool binary =
      file.size() >= 4 && file[0] == 'g' && file[1] == 'l' && file[2] == 'T' && file[3] == 'F';
  if (!binary) return {reinterpret_cast<const char*>(file.data()), file.size()};
  if (file.size() < 20) throw ReadError("GLB file: shorter than its 12-byte header and a chunk");
  const std::uint32_t version = Le32(file, 4);
  if (version == 1) RefuseVersion1();
  if (version != 2)
    throw ReadError("GLB file: version " + std::to_string(version) +
                    "; crowdik reads binary glTF 2");
  const std::uint64_t length = Le32(file, 12);
  if (Le32(file, 16) != 0x4E4F534Au || length > file.size() - 20)
    throw ReadError("GLB file: its first chunk is not a JSON chunk within the file");
  return {reinterpret_cast<const char*>(file.data()) + 20, static_cast<std::size_t>(length)};
}

void CheckNesting(std::string_view text) {
  int depth = 0;
  bool in_string = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (c == '\\')
        ++i;
      else if (c == '"')
        in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > kMaxGltfDepth)
        throw ReadError("glTF JSON nests deeper than " + std::to_string(kMaxGltfDepth) +
                        " levels (at byte " + std::to_string(i) + ")");
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
}

ExternalFiles CheckUris(std::string_view text, const std::filesystem::path& base) {
  // Nesting is bounded (CheckNesting) before this parse; malformed JSON is left to tinygltf,
  // whose message names the fault.
  const json doc = json::parse(text, nullptr, false);
  ExternalFiles files;
  if (!doc.is_object()) return files;
  if (const auto asset = doc.find("asset"); asset != doc.end() && asset->is_object()) {
    const auto version = asset->find("version");
    if (version != asset->end() && version->is_string() &&
        StartsWith(version->get<std::string>(), "1"))
      RefuseVersion1();
  }
  for (const bool buffer : {true, false}) {
    const auto list = doc.find(buffer ? "buffers" : "images");
    if (list == doc.end() || !list->is_array()) continue;
    for (std::size_t i = 0; i < list->size(); ++i) {
      const json& item = (*list)[i];
      if (!item.is_object() || !item.contains("uri") || !item["uri"].is_string()) continue;
      const std::string uri = item["uri"].get<std::string>();
      const std::string what =
          std::string("glTF ") + (buffer ? "buffer " : "image ") + std::to_string(i) + "'s URI";
      if (StartsWith(uri, "data:"))
        CheckDataUri(uri, buffer, what);
      else if (buffer)
        files.buffers.insert(BufferFile(uri, base, what));
    }
  }
  return files;
}

}  // namespace crowdik::gltf
