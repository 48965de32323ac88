# The named bad-input corpus (issue 10, item 1). Each row of the tables in the *_test.cpp files
# is a Catch2 test case of its own (corpus.h, RegisterRow): `corpus_tests --list-tests` lists
# them and each is one ctest test, corpus.<row>, checked on the CPU reference (the rig files and
# the command lines have no other solver). The kernels are slow to build on lavapipe (a humanoid
# solver 30-60 s, its pipelines compiled for the rig), so the rows that need one run on it
# together, the kernel built once: corpus.kernel.chains and corpus.kernel.humanoids.
add_executable(corpus_tests
  corpus.cpp
  corpus_chains.cpp
  corpus_chains_test.cpp
  corpus_limits_test.cpp
  corpus_humanoids.cpp
  corpus_humanoids_test.cpp
  corpus_walkers_test.cpp
  corpus_terrains_test.cpp
  corpus_rig_api_test.cpp
  corpus_png_structure_test.cpp
  corpus_rig_files.cpp
  corpus_rig_json_test.cpp
  corpus_rig_json_values_test.cpp
  corpus_scenes_test.cpp
  corpus_characters_test.cpp
  corpus_clips_test.cpp)
target_link_libraries(corpus_tests PRIVATE crowdik_vk_test_main crowdik::cpu crowdik::vk
  crowdik::motion crowdik::io TinyGLTF::TinyGLTF crowdik_test_support crowdik_test_headers crowdik_fp
  crowdik_warnings)
target_compile_definitions(corpus_tests PRIVATE
  CROWDIK_RIG_DIR="${PROJECT_SOURCE_DIR}/rigs"
  CROWDIK_CORPUS_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  CROWDIK_SCENE_DIR="${PROJECT_SOURCE_DIR}/scenes"
  CROWDIK_CHARACTER_DIR="${PROJECT_SOURCE_DIR}/scenes/characters")
# The command-line rows run the crowdik binary, where it is built.
if(TARGET crowdik)
  target_sources(corpus_tests PRIVATE corpus_cli_test.cpp)
  target_compile_definitions(corpus_tests PRIVATE CROWDIK_CLI="$<TARGET_FILE:crowdik>")
  add_dependencies(corpus_tests crowdik)
endif()

include(${Catch2_DIR}/Catch.cmake)
# One ctest test per row; fixme rows are hidden ([.fixme]) and so not discovered.
catch_discover_tests(corpus_tests TEST_SPEC "[corpus]~[fixme]" TEST_PREFIX "corpus."
  PROPERTIES TIMEOUT 120)
add_test(NAME corpus.kernel.chains COMMAND corpus_tests ${skip_without_vulkan} "[kernel-chains]")
add_test(NAME corpus.kernel.humanoids COMMAND corpus_tests ${skip_without_vulkan} "[kernel-humanoids]")
# Its seconds in CI's sanitizer run: ctest starts the longest first (tests/CMakeLists.txt).
set_tests_properties(corpus.kernel.humanoids PROPERTIES COST 17)
add_test(NAME corpus.summary COMMAND corpus_tests "[summary]")
set_tests_properties(corpus.kernel.chains corpus.kernel.humanoids PROPERTIES TIMEOUT 600
  SKIP_RETURN_CODE 77)
