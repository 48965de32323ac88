// Text from files on the user's terminal: a scene's name, a file name or a joint name inside an
// error message can hold escape sequences that would retitle, recolour or clear the terminal.
// Every such text the CLI prints passes through Printable.
#pragma once

#include <cstdio>
#include <string>
#include <string_view>

namespace crowdik {

// `text` with every control character (C0, DEL, and C1 whether written as UTF-8 or as a raw
// byte) and every byte that is not part of valid UTF-8 written as \xNN; the rest, printable
// ASCII and valid UTF-8, as it is.
inline std::string Printable(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  const auto escape = [&out](unsigned char byte) {
    char hex[5];
    std::snprintf(hex, sizeof hex, "\\x%02x", byte);
    out += hex;
  };
  for (std::size_t i = 0; i < text.size();) {
    const auto byte = static_cast<unsigned char>(text[i]);
    if (byte < 0x80) {
      if (byte < 0x20 || byte == 0x7f)
        escape(byte);
      else
        out += static_cast<char>(byte);
      ++i;
      continue;
    }
    // A UTF-8 sequence: its length from the lead byte, each continuation byte 10xxxxxx, the
    // shortest form, and no C1 control (U+0080 to U+009F) or value past U+10FFFF.
    const std::size_t length = byte >= 0xc2 && byte <= 0xdf   ? 2
                               : byte >= 0xe0 && byte <= 0xef ? 3
                               : byte >= 0xf0 && byte <= 0xf4 ? 4
                                                              : 0;
    char32_t code = length == 2 ? byte & 0x1fu : length == 3 ? byte & 0x0fu : byte & 0x07u;
    bool valid = length > 0 && i + length <= text.size();
    for (std::size_t k = 1; valid && k < length; ++k) {
      const auto next = static_cast<unsigned char>(text[i + k]);
      valid = (next & 0xc0) == 0x80;
      code = (code << 6) | (next & 0x3fu);
    }
    valid = valid &&
            code >= (length == 2   ? 0xa0u
                     : length == 3 ? 0x800u
                                   : 0x10000u) &&
            code <= 0x10ffff && !(code >= 0xd800 && code <= 0xdfff);
    if (valid) {
      out.append(text.substr(i, length));
      i += length;
    } else {
      escape(byte);
      ++i;
    }
  }
  return out;
}

}  // namespace crowdik
