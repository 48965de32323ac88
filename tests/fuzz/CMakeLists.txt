# Fuzz targets (clang's libFuzzer), built by `scripts/dev.sh fuzz` in a tree of their own
# (build-fuzz) where the whole project is compiled with AddressSanitizer and
# UndefinedBehaviorSanitizer: CROWDIK_FUZZ needs clang.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "CROWDIK_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
endif()
add_executable(fuzz_rig fuzz_rig.cpp)
target_link_libraries(fuzz_rig PRIVATE crowdik_cpu)
add_executable(fuzz_chains fuzz_chains.cpp)
add_executable(fuzz_humanoids fuzz_humanoids.cpp)
foreach(target fuzz_chains fuzz_humanoids)
  target_link_libraries(${target} PRIVATE crowdik_cpu crowdik_vk crowdik_motion crowdik_test_support)
endforeach()
add_executable(fuzz_scene fuzz_scene.cpp)
add_executable(fuzz_heightfield fuzz_heightfield.cpp)
add_executable(fuzz_mesh_heightfield fuzz_mesh_heightfield.cpp)
add_executable(fuzz_character fuzz_character.cpp)
add_executable(fuzz_clip fuzz_clip.cpp)
foreach(target fuzz_scene fuzz_heightfield fuzz_mesh_heightfield fuzz_character fuzz_clip)
  target_link_libraries(${target} PRIVATE crowdik_io)
endforeach()
# The files a scene (or a .gltf's buffers) names are read from the corpus's data.
foreach(target fuzz_scene fuzz_mesh_heightfield)
  target_compile_definitions(${target} PRIVATE CROWDIK_CORPUS_DATA="${PROJECT_SOURCE_DIR}/tests/corpus/data")
endforeach()
# The character and clip targets read the tall test character (its role map; the clip's rig);
# their seeds are the test characters themselves (scripts/dev.sh).
foreach(target fuzz_character fuzz_clip)
  target_compile_definitions(${target} PRIVATE CROWDIK_CHARACTER_DIR="${PROJECT_SOURCE_DIR}/scenes/characters")
endforeach()
foreach(target fuzz_rig fuzz_chains fuzz_humanoids fuzz_scene fuzz_heightfield fuzz_mesh_heightfield
        fuzz_character fuzz_clip)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
