// Corpus rows of PNG heightfields refused by their structure before any pixel is decoded
// (LoadPngHeightfield on files of tests/corpus/data/): a chunk whose CRC is wrong, named with its
// byte offset, and an image larger than a heightfield may be, with its size and the limit.
#include "corpus.h"

#include <crowdik/heightfield.h>
#include <crowdik/scene.h>

#include <filesystem>
#include <string>
#include <vector>

namespace crowdik::corpus {

namespace {

struct PngRow {
  const char* name;
  const char* file;
  Expected expected;
};

std::string CheckPng(const PngRow& row) {
  std::string bytes;
  if (Error error = ReadFile(std::filesystem::path(CROWDIK_CORPUS_DATA) / row.file,
                             std::size_t{1} << 20, bytes))
    return "cannot read the row's file: " + error.message + "\n";
  Terrain terrain;
  terrain.cell = 0.125f;  // not the default: a refusal must leave it
  const Error error = LoadPngHeightfield(
      {reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()}, {}, terrain);
  Report report;
  CheckRefusal(row.expected, error, "LoadPngHeightfield", report);
  if (terrain.cell != 0.125f) report.Add("the refused load changed the terrain");
  return report.text();
}

[[maybe_unused]] const bool kRegistered = [] {
  const std::vector<PngRow> rows = {
      // heightfield_3x2.png with one bit of its pixel data flipped, the CRC as it was: stb_image
      // decoded it.
      {"heightfield.png.crc_wrong", "heightfield_crc_wrong.png",
       Refused("heightfield PNG cannot be decoded: its 'IDAT' chunk at byte 33 has a wrong CRC")},
      // A valid header of 65535 x 65535 16-bit samples: stb_image called it not a PNG image.
      {"heightfield.png.65535x65535", "heightfield_65535.png",
       Refused("heightfield PNG is 65535 x 65535 pixels; each side must be 2 to 4097 (too "
               "large)")},
  };
  for (const PngRow& row : rows)
    RegisterRow({row.name, "heightfields", row.expected.outcome, nullptr},
                [row] { return CheckPng(row); });
  return true;
}();

}  // namespace

}  // namespace crowdik::corpus
