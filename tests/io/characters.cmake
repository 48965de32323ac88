# Characters as they come (crowdik/character.h, crowdik/role_map.h): the bind pose, units and
# heights, the inferred role map and `crowdik inspect`, on the committed test characters edited
# in the tests (io/character_files.h); the refusals as corpus rows of their own (corpus.<row>).
add_executable(character_tests ${CMAKE_CURRENT_LIST_DIR}/role_map_test.cpp)
target_link_libraries(character_tests PRIVATE crowdik_test_main crowdik::io TinyGLTF::TinyGLTF
  nlohmann_json::nlohmann_json crowdik_warnings)
target_compile_definitions(character_tests PRIVATE
  CROWDIK_CHARACTER_DIR="${PROJECT_SOURCE_DIR}/scenes/characters")
add_test(NAME import_character_as_it_comes COMMAND character_tests "[role-map]")
# `crowdik inspect`'s text and JSON (tools/inspect.cpp, built in), and on the characters as
# they come where crowdik_make_characters --wild writes them (tests/characters/tests.cmake).
find_package(CLI11 REQUIRED)
target_sources(character_tests PRIVATE ${CMAKE_CURRENT_LIST_DIR}/../cli/inspect_test.cpp
  ${PROJECT_SOURCE_DIR}/tools/inspect.cpp)
target_include_directories(character_tests PRIVATE ${PROJECT_SOURCE_DIR}/tools)
target_link_libraries(character_tests PRIVATE CLI11::CLI11)
add_test(NAME inspect_character COMMAND character_tests "[inspect]")
if(TARGET crowdik_wild_characters)
  target_compile_definitions(character_tests PRIVATE
    CROWDIK_WILD_CHARACTER_DIR="${CROWDIK_WILD_CHARACTER_DIR}")
  add_dependencies(character_tests crowdik_wild_characters)
  add_test(NAME inspect_wild_characters COMMAND character_tests "[wild-inspect]")
endif()
# The corpus rows of characters as they come (tests/corpus/corpus_role_map_test.cpp), each a
# ctest test corpus.<row> beside the corpus's other rows.
add_executable(character_corpus_tests ${CMAKE_CURRENT_LIST_DIR}/../corpus/corpus.cpp
  ${CMAKE_CURRENT_LIST_DIR}/../corpus/corpus_role_map_test.cpp)
target_include_directories(character_corpus_tests PRIVATE ${CMAKE_CURRENT_LIST_DIR})
target_link_libraries(character_corpus_tests PRIVATE crowdik_test_main crowdik::io
  TinyGLTF::TinyGLTF nlohmann_json::nlohmann_json crowdik_warnings)
target_compile_definitions(character_corpus_tests PRIVATE
  CROWDIK_CHARACTER_DIR="${PROJECT_SOURCE_DIR}/scenes/characters")
include(${Catch2_DIR}/Catch.cmake)
catch_discover_tests(character_corpus_tests TEST_SPEC "[corpus]" TEST_PREFIX "corpus."
  PROPERTIES TIMEOUT 120)
# The program end to end (tests/cli/inspect_run.sh): `crowdik inspect --json --roles-out`, then
# `crowdik run` of the built-in walk and of a clip picked by index with the role map written,
# then of the file alone on both backends, on the committed characters and on the characters as
# they come.
if(TARGET crowdik)
  set(inspect_run ${CMAKE_CURRENT_LIST_DIR}/../cli/inspect_run.sh)
  add_test(NAME inspect_run_tall COMMAND bash ${inspect_run} $<TARGET_FILE:crowdik>
           ${PROJECT_SOURCE_DIR}/scenes/characters/tall.gltf 1)
  add_test(NAME inspect_run_stocky COMMAND bash ${inspect_run} $<TARGET_FILE:crowdik>
           ${PROJECT_SOURCE_DIR}/scenes/characters/stocky.gltf 0)
  if(TARGET crowdik_wild_characters)
    foreach(name IN LISTS CROWDIK_WILD_CHARACTERS)
      add_test(NAME inspect_run_wild_${name} COMMAND bash ${inspect_run} $<TARGET_FILE:crowdik>
               ${CROWDIK_WILD_CHARACTER_DIR}/${name}.glb 0)
    endforeach()
  endif()
endif()
