#include "viewer_page.h"

#include <crowdik/write_file.h>

#include <filesystem>
#include <fstream>
#include <string_view>

// The page's two files as the build made them (tools/viewer/CMakeLists.txt), assembled into
// read-only data by .incbin: no generated source of a megabyte of hex.
#ifdef CROWDIK_VIEWER_DIR
asm(".section .rodata\n"
    ".global crowdik_viewer_js\n"
    "crowdik_viewer_js:\n"
    ".incbin \"" CROWDIK_VIEWER_DIR
    "/viewer.js\"\n"
    ".global crowdik_viewer_js_end\n"
    "crowdik_viewer_js_end:\n"
    ".global crowdik_viewer_html\n"
    "crowdik_viewer_html:\n"
    ".incbin \"" CROWDIK_VIEWER_DIR
    "/index.html\"\n"
    ".global crowdik_viewer_html_end\n"
    "crowdik_viewer_html_end:\n"
    ".previous\n");
extern "C" const char crowdik_viewer_js[], crowdik_viewer_js_end[], crowdik_viewer_html[],
    crowdik_viewer_html_end[];
#endif

namespace crowdik {

#ifdef CROWDIK_VIEWER_DIR
namespace {

// `text` as the value of a double-quoted HTML attribute: no character of it can end the value
// or start markup, whatever file name a scene gave.
std::string AttributeText(std::string_view text) {
  std::string out;
  for (const char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

}  // namespace
#endif

Error WriteViewerPage(const std::string& glb) {
#ifdef CROWDIK_VIEWER_DIR
  const std::filesystem::path path(glb);
  std::string html(crowdik_viewer_html, crowdik_viewer_html_end);
  // The page loads the .glb named by its body's data-glb (viewer.js).
  const std::string body = "<body>";
  const std::size_t at = html.find(body);
  if (at == std::string::npos) return {ErrorCode::kIo, "the embedded viewer page has no <body>"};
  html.replace(at, body.size(),
               "<body data-glb=\"" + AttributeText(path.filename().string()) + "\">");
  const std::filesystem::path dir = path.parent_path();
  Error error = WriteBytes((dir / path.stem()).string() + ".html", html);
  if (!error)
    error = WriteBytes(
        (dir / "viewer.js").string(),
        std::string_view(crowdik_viewer_js,
                         static_cast<std::size_t>(crowdik_viewer_js_end - crowdik_viewer_js)));
  return error;
#else
  (void)glb;
  return {ErrorCode::kUnsupported,
          "this crowdik was built without the viewer page (npm ci --prefix tools/viewer, then "
          "build again)"};
#endif
}

}  // namespace crowdik
