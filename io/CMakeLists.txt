# crowdik::io: files in and out. In: scene files (crowdik/scene.h, read with the JSON field
# readers rig files use), heightfields from 16-bit PNG images (crowdik/heightfield.h, decoded by
# Debian's stb_image, compiled into this library), characters and their clips from glTF files
# (crowdik/character.h). Out: a recording of world poses (crowdik/recording.h), one binary glTF
# 2.0 file of the whole crowd (crowdik/gltf.h), BVH of one humanoid (crowdik/bvh.h), and files
# written whole or not at all (crowdik/write_file.h). Debian's tinygltf reads and writes glTF's
# JSON and binary chunks.
find_package(nlohmann_json REQUIRED)
find_package(TinyGLTF REQUIRED)
add_library(crowdik_io src/scene.cpp src/heightfield_png.cpp src/heightfield_gltf.cpp
  src/gltf_model.cpp src/gltf_checks.cpp src/file_rules.cpp src/gltf_character.cpp src/role_map.cpp src/rest_pose.cpp src/gltf_inspect.cpp src/gltf_clip.cpp
  src/gltf_clip_tracks.cpp
  src/recording.cpp src/crowd_glb.cpp src/crowd_glb_character.cpp src/bvh.cpp src/write_file.cpp)
add_library(crowdik::io ALIAS crowdik_io)
set_target_properties(crowdik_io PROPERTIES EXPORT_NAME io POSITION_INDEPENDENT_CODE ON)
target_include_directories(crowdik_io PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(crowdik_io PUBLIC crowdik_core crowdik_motion
  PRIVATE TinyGLTF::TinyGLTF $<BUILD_INTERFACE:crowdik_core_internal>
          $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>
          $<BUILD_INTERFACE:crowdik_warnings>)
# stb_image copies a zero-length chunk (a PNG whose first IDAT is empty) with memcpy(NULL, p, 0):
# undefined in C, harmless in practice; found by fuzz_heightfield (its input is a corpus row,
# heightfield.png.empty_idat). Only UBSan's nonnull check is turned off, and for this file only.
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize=[^ ]*undefined")
  set_source_files_properties(src/heightfield_png.cpp PROPERTIES COMPILE_OPTIONS -fno-sanitize=nonnull-attribute)
endif()
