# crowdik::gltf: the solved crowd out as a binary glTF 2.0 file (crowdik/gltf.h), through
# Debian's tinygltf, which reads and writes the format's JSON and binary chunks.
find_package(TinyGLTF REQUIRED)
add_library(crowdik_gltf src/crowd_glb.cpp)
add_library(crowdik::gltf ALIAS crowdik_gltf)
set_target_properties(crowdik_gltf PROPERTIES EXPORT_NAME gltf POSITION_INDEPENDENT_CODE ON)
target_include_directories(crowdik_gltf PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(crowdik_gltf PUBLIC crowdik_core PRIVATE TinyGLTF::TinyGLTF
  $<BUILD_INTERFACE:crowdik_warnings>)
