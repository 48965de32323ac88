# Characters as they come (crowdik/character.h, crowdik/role_map.h): the bind pose, units and
# heights, the inferred role map and `crowdik inspect`, on the committed test characters edited
# in the tests (io/character_files.h); the refusals as corpus rows of their own (corpus.<row>).
add_executable(character_tests ${CMAKE_CURRENT_LIST_DIR}/role_map_test.cpp)
target_link_libraries(character_tests PRIVATE crowdik_test_main crowdik::io TinyGLTF::TinyGLTF
  nlohmann_json::nlohmann_json crowdik_warnings)
target_compile_definitions(character_tests PRIVATE
  CROWDIK_CHARACTER_DIR="${PROJECT_SOURCE_DIR}/scenes/characters")
add_test(NAME import_character_as_it_comes COMMAND character_tests "[role-map]")
