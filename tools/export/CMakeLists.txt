# crowdik::export: the solved crowd out. A recording of world poses (crowdik/recording.h), one
# binary glTF 2.0 file of the whole crowd (crowdik/gltf.h, through Debian's tinygltf, which
# reads and writes the format's JSON and binary chunks) and BVH of one humanoid
# (crowdik/bvh.h).
find_package(TinyGLTF REQUIRED)
add_library(crowdik_export src/recording.cpp src/crowd_glb.cpp src/bvh.cpp)
add_library(crowdik::export ALIAS crowdik_export)
set_target_properties(crowdik_export PROPERTIES EXPORT_NAME export POSITION_INDEPENDENT_CODE ON)
target_include_directories(crowdik_export PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(crowdik_export PUBLIC crowdik_core PRIVATE TinyGLTF::TinyGLTF
  $<BUILD_INTERFACE:crowdik_warnings>)
