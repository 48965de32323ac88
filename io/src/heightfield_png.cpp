// PNG heightfields (crowdik/heightfield.h), decoded by stb_image (Debian's libstb-dev): it reads
// 16-bit PNGs as they are (stbi_load_16), and its header check (stbi_info) gives the size and
// depth before anything is decoded, so that a wrong file is refused by what it claims.
#include <crowdik/heightfield.h>

#include <cstdlib>

namespace {

// stb_image inflates a PNG's pixel data into a buffer it doubles as it goes, up to gigabytes,
// before it checks the size the header gives: a few megabytes of deflated zeros in a 2 x 2
// image would take them. Its allocations go through these, which refuse any block larger than
// the largest image's filtered rows need (4097 rows of 4097 16-bit samples, a filter byte
// each, with slack), so that stb fails with "outofmem" instead.
constexpr std::size_t kMaxStbBlock = std::size_t{80} << 20;

void* StbMalloc(std::size_t size) { return size > kMaxStbBlock ? nullptr : std::malloc(size); }
void* StbRealloc(void* p, std::size_t size) {
  return size > kMaxStbBlock ? nullptr : std::realloc(p, size);
}

}  // namespace

// Compiled here, PNG only, with its functions static to this file: under the sanitizers and
// the fuzzer the decoder is instrumented with crowdik's own code.
#define STBI_MALLOC(size) StbMalloc(size)
#define STBI_REALLOC(p, size) StbRealloc(p, size)
#define STBI_FREE(p) std::free(p)
#define STB_IMAGE_IMPLEMENTATION
#define STB_IMAGE_STATIC
#define STBI_ONLY_PNG
#define STBI_NO_STDIO
#define STBI_NO_LINEAR
#define STBI_NO_HDR
#define STBI_MAX_DIMENSIONS 65536
#include <stb/stb_image.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <string>
#include <string_view>

namespace crowdik {

namespace {

std::string Reason() {
  const char* reason = stbi_failure_reason();
  return reason ? std::string(" (") + reason + ")" : std::string();
}

// The CRC-32 of PNG (ISO 3309, polynomial 0xEDB88320 reflected), over a chunk's type and data.
std::uint32_t Crc32(const std::uint8_t* bytes, std::size_t size) {
  static const auto table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t n = 0; n < 256; ++n) {
      std::uint32_t c = n;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[n] = c;
    }
    return t;
  }();
  std::uint32_t c = 0xFFFFFFFFu;
  for (std::size_t i = 0; i < size; ++i) c = table[(c ^ bytes[i]) & 0xFF] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

std::uint32_t BigEndian32(const std::uint8_t* p) {
  return std::uint32_t{p[0]} << 24 | std::uint32_t{p[1]} << 16 | std::uint32_t{p[2]} << 8 | p[3];
}

// A chunk's type as a message names it: 'IDAT' when it is four ASCII letters (PNG's rule),
// else its bytes in hex, so that a damaged file prints nothing to a terminal.
std::string ChunkName(const std::uint8_t* type) {
  const auto letter = [](std::uint8_t c) {
    return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z');
  };
  if (letter(type[0]) && letter(type[1]) && letter(type[2]) && letter(type[3]))
    return std::string{'\'',
                       static_cast<char>(type[0]),
                       static_cast<char>(type[1]),
                       static_cast<char>(type[2]),
                       static_cast<char>(type[3]),
                       '\''};
  char hex[16];
  std::snprintf(hex, sizeof hex, "0x%02x%02x%02x%02x", type[0], type[1], type[2], type[3]);
  return hex;
}

// stb_image checks neither a chunk's CRC nor that the file ends with IEND, and calls an image
// whose pixels would pass 2^30 bytes "not a PNG". So the file's structure is read here first:
// the signature, then each chunk's length, type and CRC up to IEND, the first chunk IHDR with
// the image's size, checked against kMaxHeightfieldSide. The sentence of the first problem, or
// empty.
std::string PngStructureProblem(std::span<const std::uint8_t> png) {
  static constexpr std::uint8_t kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  if (png.size() < 8 || !std::equal(kSignature, kSignature + 8, png.begin()))
    return "heightfield PNG is not a PNG image: it does not begin with the PNG signature";
  const std::string damaged = "heightfield PNG cannot be decoded: ";
  std::size_t at = 8;
  for (bool first = true;; first = false) {
    if (png.size() - at < 12)
      return damaged + "it ends at byte " + std::to_string(png.size()) +
             " without an IEND chunk (the file is cut short)";
    const std::uint8_t* chunk = png.data() + at;
    const std::uint32_t length = BigEndian32(chunk);
    const std::string name = ChunkName(chunk + 4);
    if (length > 0x7FFFFFFFu || png.size() - at - 12 < length)
      return damaged + "its " + name + " chunk at byte " + std::to_string(at) + " claims " +
             std::to_string(length) + " bytes, past the end of the file (cut short or damaged)";
    const std::uint32_t stored = BigEndian32(chunk + 8 + length);
    const std::uint32_t computed = Crc32(chunk + 4, 4 + std::size_t{length});
    if (stored != computed) {
      char crcs[64];
      std::snprintf(crcs, sizeof crcs, "0x%08x, its data's is 0x%08x", stored, computed);
      return damaged + "its " + name + " chunk at byte " + std::to_string(at) +
             " has a wrong CRC (stored " + crcs + "): the file is damaged";
    }
    const std::string_view type(reinterpret_cast<const char*>(chunk + 4), 4);
    if (first) {
      if (type != "IHDR" || length != 13)
        return damaged + "its first chunk is " + name + ", not an IHDR of 13 bytes";
      const std::uint32_t width = BigEndian32(chunk + 8), rows = BigEndian32(chunk + 12);
      if (width < 2 || width > kMaxHeightfieldSide || rows < 2 || rows > kMaxHeightfieldSide)
        return "heightfield PNG is " + std::to_string(width) + " x " + std::to_string(rows) +
               " pixels; each side must be 2 to " + std::to_string(kMaxHeightfieldSide) +
               (width > kMaxHeightfieldSide || rows > kMaxHeightfieldSide ? " (too large)" : "");
    }
    at += 12 + std::size_t{length};
    if (type == "IEND") return {};
  }
}

}  // namespace

Error LoadPngHeightfield(std::span<const std::uint8_t> png, const HeightfieldPlacement& p,
                         Terrain& terrain) {
  if (!(p.cell >= kMinTerrainCell && p.cell <= 100.0f))
    return InvalidInput("heightfield cell must be in [1e-6, 100] m");
  if (!(p.height >= 0.0f && p.height <= 1e4f))
    return InvalidInput("heightfield height must be in [0, 10000] m");
  if (!(std::abs(p.origin_ws.x) <= 1e6f && std::abs(p.origin_ws.y) <= 1e6f &&
        std::abs(p.origin_ws.z) <= 1e6f))
    return InvalidInput("heightfield origin must be finite, within 1e6 m");
  if (png.size() > static_cast<std::size_t>(std::numeric_limits<int>::max()))
    return InvalidInput("heightfield PNG is larger than 2 GiB");
  if (std::string problem = PngStructureProblem(png); !problem.empty())
    return InvalidInput(std::move(problem));
  const auto* data = reinterpret_cast<const stbi_uc*>(png.data());
  const int size = static_cast<int>(png.size());
  int width = 0, rows = 0, channels = 0;
  if (!stbi_info_from_memory(data, size, &width, &rows, &channels))
    return InvalidInput("heightfield PNG is not a PNG image" + Reason());
  const bool deep = stbi_is_16_bit_from_memory(data, size) != 0;
  if (!deep || channels != 1)
    return InvalidInput("heightfield PNG must be 16-bit grayscale; this one is " +
                        std::string(deep ? "16" : "8") + "-bit with " + std::to_string(channels) +
                        (channels == 1 ? " channel" : " channels"));
  const auto side_ok = [](int s) { return s >= 2 && s <= static_cast<int>(kMaxHeightfieldSide); };
  if (!side_ok(width) || !side_ok(rows))
    return InvalidInput("heightfield PNG is " + std::to_string(width) + " x " +
                        std::to_string(rows) + " pixels; each side must be 2 to " +
                        std::to_string(kMaxHeightfieldSide));
  int w = 0, h = 0, c = 0;
  const std::unique_ptr<stbi_us, void (*)(void*)> pixels(
      stbi_load_16_from_memory(data, size, &w, &h, &c, 1), stbi_image_free);
  if (!pixels || w != width || h != rows)
    return InvalidInput("heightfield PNG cannot be decoded" + Reason());
  Terrain t;
  t.origin_ws = p.origin_ws;
  t.cell = p.cell;
  t.samples_x = static_cast<std::uint32_t>(w);
  t.samples_z = static_cast<std::uint32_t>(h);
  t.heights.resize(std::size_t{t.samples_x} * t.samples_z);
  for (std::size_t i = 0; i < t.heights.size(); ++i)
    t.heights[i] = static_cast<float>(pixels.get()[i]) / 65535.0f * p.height;
  if (Error invalid = t.Validate()) return invalid;
  terrain = std::move(t);
  return {};
}

}  // namespace crowdik
