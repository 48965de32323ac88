find_package(CLI11 REQUIRED)
add_subdirectory(viewer)
find_package(nlohmann_json REQUIRED)  # the run's stats
add_executable(crowdik crowdik.cpp chains.cpp random_chains.cpp picture.cpp crowd.cpp run.cpp progress.cpp crowd_pictures.cpp inspect.cpp
               figure_walk.cpp figure_foot.cpp figure_folded_leg.cpp viewer_page.cpp)
target_compile_definitions(crowdik PRIVATE CROWDIK_VERSION="${PROJECT_VERSION}")
if(CROWDIK_VIEWER_DIR)
  add_dependencies(crowdik crowdik_viewer)
  target_compile_definitions(crowdik PRIVATE CROWDIK_VIEWER_DIR="${CROWDIK_VIEWER_DIR}")
  set_source_files_properties(viewer_page.cpp PROPERTIES
    OBJECT_DEPENDS "${CROWDIK_VIEWER_DIR}/viewer.js;${CROWDIK_VIEWER_DIR}/index.html")
endif()
# crowdik_core_internal: the seeded generator of `crowdik chains` (rng.h).
target_link_libraries(crowdik PRIVATE crowdik::cpu crowdik::vk crowdik::motion crowdik::io crowdik_draw
  crowdik_core_internal nlohmann_json::nlohmann_json CLI11::CLI11 crowdik_warnings)
install(TARGETS crowdik)
if(CROWDIK_BUILD_TESTS)
  add_test(NAME cli_chains COMMAND crowdik chains --count 5000)
  add_test(NAME cli_version COMMAND crowdik --version)
  set_tests_properties(cli_version PROPERTIES PASS_REGULAR_EXPRESSION "^crowdik ${PROJECT_VERSION}")
  add_test(NAME cli_picture COMMAND crowdik picture --out ${CMAKE_CURRENT_BINARY_DIR}/chains.svg)
  add_test(NAME cli_refusals COMMAND bash ${PROJECT_SOURCE_DIR}/tests/cli/refusals.sh $<TARGET_FILE:crowdik>)
  add_test(NAME cli_crowd COMMAND bash ${PROJECT_SOURCE_DIR}/tests/cli/crowd_glb.sh $<TARGET_FILE:crowdik>
           ${CMAKE_CURRENT_BINARY_DIR}/crowd ${PROJECT_SOURCE_DIR})
  add_test(NAME cli_run COMMAND bash ${PROJECT_SOURCE_DIR}/tests/cli/run_scene.sh $<TARGET_FILE:crowdik>
           ${CMAKE_CURRENT_BINARY_DIR}/run ${PROJECT_SOURCE_DIR})
  add_test(NAME cli_stairs_scenes COMMAND bash ${PROJECT_SOURCE_DIR}/tests/cli/stairs_scenes.sh
           $<TARGET_FILE:crowdik> ${CMAKE_CURRENT_BINARY_DIR}/stairs_scenes ${PROJECT_SOURCE_DIR})
  add_test(NAME cli_killed_write COMMAND bash ${PROJECT_SOURCE_DIR}/tests/cli/killed_write.sh
           $<TARGET_FILE:crowdik> ${CMAKE_CURRENT_BINARY_DIR}/killed ${PROJECT_SOURCE_DIR})
  # Their seconds in CI's sanitizer run: ctest starts the longest first (tests/CMakeLists.txt).
  set_tests_properties(cli_run PROPERTIES COST 67)
  set_tests_properties(cli_crowd PROPERTIES COST 63)
  set_tests_properties(cli_killed_write PROPERTIES COST 16)
  set_tests_properties(cli_stairs_scenes PROPERTIES COST 60)
  # AddressSanitizer reserves terabytes of address space and ends the process on a failed `new`
  # instead of throwing: under it the check cannot run, and says so (skipped, exit code 77).
  set(sanitized "")
  if(CMAKE_CXX_FLAGS MATCHES "-fsanitize=[^ ]*address")
    set(sanitized sanitized)
  endif()
  add_test(NAME cli_out_of_memory COMMAND bash ${PROJECT_SOURCE_DIR}/tests/cli/out_of_memory.sh $<TARGET_FILE:crowdik>
           ${sanitized})
  set_tests_properties(cli_out_of_memory PROPERTIES SKIP_RETURN_CODE 77)
endif()

# The test characters of scenes/characters/ (committed; characters_up_to_date checks that this
# program writes them unchanged). Never installed.
find_package(TinyGLTF REQUIRED)
add_executable(crowdik_make_characters characters/make_characters.cpp characters/skeleton.cpp
  characters/model.cpp characters/clips.cpp characters/wild.cpp characters/wild_traits.cpp)
target_link_libraries(crowdik_make_characters PRIVATE crowdik_io crowdik_cpu crowdik_motion
  TinyGLTF::TinyGLTF nlohmann_json::nlohmann_json glm::glm crowdik_fp crowdik_warnings)
target_compile_definitions(crowdik_make_characters PRIVATE
  CROWDIK_ROLES_DIR="${PROJECT_SOURCE_DIR}/scenes/characters")
if(CROWDIK_BUILD_TESTS)
  add_test(NAME characters_up_to_date COMMAND bash ${PROJECT_SOURCE_DIR}/tests/cli/characters_up_to_date.sh
           $<TARGET_FILE:crowdik_make_characters> ${CMAKE_CURRENT_BINARY_DIR}/characters ${PROJECT_SOURCE_DIR})
endif()

# The characters "as they come" (tools/characters/wild.cpp: one trait of real exported files
# each, NAME.glb with NAME.truth.json and NAME.roles.json), written at build time into the build
# tree, never the source tree. Tests reach the folder through CROWDIK_WILD_CHARACTER_DIR (a
# compile definition of that name, or the path in a test's command) and depend on the target
# crowdik_wild_characters (tests/characters/tests.cmake).
set(CROWDIK_WILD_CHARACTERS tpose_metres mixamo centimetres crouch_rest unnamed arm_loop draco
    CACHE INTERNAL "the characters as they come, NAME.glb each")
set(CROWDIK_WILD_CHARACTER_DIR ${CMAKE_BINARY_DIR}/wild_characters
    CACHE INTERNAL "where crowdik_make_characters --wild writes them")
set(wild_outputs "")
foreach(name IN LISTS CROWDIK_WILD_CHARACTERS)
  foreach(suffix .glb .truth.json .roles.json)
    list(APPEND wild_outputs ${CROWDIK_WILD_CHARACTER_DIR}/${name}${suffix})
  endforeach()
endforeach()
add_custom_command(OUTPUT ${wild_outputs}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${CROWDIK_WILD_CHARACTER_DIR}
  COMMAND crowdik_make_characters --wild ${CROWDIK_WILD_CHARACTER_DIR}
  DEPENDS crowdik_make_characters
  COMMENT "Writing the characters as they come into ${CROWDIK_WILD_CHARACTER_DIR}"
  VERBATIM)
add_custom_target(crowdik_wild_characters ALL DEPENDS ${wild_outputs})
