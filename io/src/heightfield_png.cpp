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

#include <cmath>
#include <limits>
#include <memory>
#include <string>

namespace crowdik {

namespace {

std::string Reason() {
  const char* reason = stbi_failure_reason();
  return reason ? std::string(" (") + reason + ")" : std::string();
}

}  // namespace

Error LoadPngHeightfield(std::span<const std::uint8_t> png, const HeightfieldPlacement& p,
                         Terrain& terrain) {
  if (!(p.cell > 0.0f && p.cell <= 100.0f))
    return InvalidInput("heightfield cell must be in (0, 100] m");
  if (!(p.height >= 0.0f && p.height <= 1e4f))
    return InvalidInput("heightfield height must be in [0, 10000] m");
  if (!(std::abs(p.origin_ws.x) <= 1e6f && std::abs(p.origin_ws.y) <= 1e6f &&
        std::abs(p.origin_ws.z) <= 1e6f))
    return InvalidInput("heightfield origin must be finite, within 1e6 m");
  if (png.size() > static_cast<std::size_t>(std::numeric_limits<int>::max()))
    return InvalidInput("heightfield PNG is larger than 2 GiB");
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
