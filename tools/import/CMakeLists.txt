# crowdik::import: the user's own inputs in. Scene files (crowdik/scene.h, read with the JSON
# field readers rig files use), heightfields from 16-bit PNG images (crowdik/heightfield.h,
# decoded by Debian's stb_image, compiled into this library), characters and their clips from
# glTF files (crowdik/character.h, read by Debian's tinygltf).
find_package(nlohmann_json REQUIRED)
find_package(TinyGLTF REQUIRED)
add_library(crowdik_import src/scene.cpp src/heightfield_png.cpp src/heightfield_gltf.cpp
  src/gltf_model.cpp src/gltf_character.cpp src/gltf_clip.cpp)
add_library(crowdik::import ALIAS crowdik_import)
set_target_properties(crowdik_import PROPERTIES EXPORT_NAME import POSITION_INDEPENDENT_CODE ON)
target_include_directories(crowdik_import PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(crowdik_import PUBLIC crowdik_core crowdik_motion
  PRIVATE TinyGLTF::TinyGLTF $<BUILD_INTERFACE:crowdik_core_internal>
          $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>
          $<BUILD_INTERFACE:crowdik_warnings>)
# stb_image copies a zero-length chunk (a PNG whose first IDAT is empty) with memcpy(NULL, p, 0):
# undefined in C, harmless in practice; found by fuzz_heightfield (its input is a corpus row,
# heightfield.png.empty_idat). Only UBSan's nonnull check is turned off, and for this file only.
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize=[^ ]*undefined")
  set_source_files_properties(src/heightfield_png.cpp PROPERTIES COMPILE_OPTIONS -fno-sanitize=nonnull-attribute)
endif()
