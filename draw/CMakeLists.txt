# crowdik_draw (never installed): what the programs that draw with cairo share, the command-line
# tool's pictures and the benchmark's plot: font_caches.h, which frees cairo's and fontconfig's
# caches at exit.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
pkg_check_modules(FONTCONFIG REQUIRED IMPORTED_TARGET fontconfig)
add_library(crowdik_draw INTERFACE)
target_include_directories(crowdik_draw INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(crowdik_draw INTERFACE PkgConfig::CAIRO PkgConfig::FONTCONFIG)
