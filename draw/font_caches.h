// Cairo and fontconfig keep their font caches for the life of the process, by design. A
// FontCaches object frees them when it goes out of scope (at the end of main, after the last
// text is drawn), so that LeakSanitizer, in the sanitizer build of the suite, reports only
// leaks of crowdik's own.
#pragma once

#include <cairo.h>
#include <fontconfig/fontconfig.h>

struct FontCaches {
  FontCaches() = default;
  FontCaches(const FontCaches&) = delete;
  FontCaches& operator=(const FontCaches&) = delete;
  ~FontCaches() {
    cairo_debug_reset_static_data();  // drops cairo's references to fontconfig's objects first
    FcFini();
  }
};
