# The characters as they come (tools/characters/wild.cpp), written into the build tree by the
# target crowdik_wild_characters: each file's trait and truth file checked with tinygltf
# (wild_characters), each file passed by the Khronos glTF validator (wild_characters_valid).
if(TARGET crowdik_wild_characters)
  add_executable(wild_character_tests characters/wild_characters_test.cpp)
  target_link_libraries(wild_character_tests PRIVATE crowdik_test_main TinyGLTF::TinyGLTF
    nlohmann_json::nlohmann_json glm::glm crowdik_warnings)
  target_compile_definitions(wild_character_tests PRIVATE
    CROWDIK_WILD_CHARACTER_DIR="${CROWDIK_WILD_CHARACTER_DIR}")
  add_dependencies(wild_character_tests crowdik_wild_characters)
  add_test(NAME wild_characters COMMAND wild_character_tests "[wild]")
  set(wild_files "")
  foreach(name IN LISTS CROWDIK_WILD_CHARACTERS)
    list(APPEND wild_files ${CROWDIK_WILD_CHARACTER_DIR}/${name}.glb)
  endforeach()
  # Each one, from its .glb alone, walked and playing its own clips by both solvers
  # (humanoid_vk_walk.h's criteria), and the stored-differently files against their twin.
  target_sources(host_tests PRIVATE ${CMAKE_CURRENT_LIST_DIR}/wild_characters_motion_test.cpp)
  target_include_directories(host_tests PRIVATE ${CMAKE_CURRENT_LIST_DIR}/../host)
  target_compile_definitions(host_tests PRIVATE
    CROWDIK_WILD_CHARACTER_DIR="${CROWDIK_WILD_CHARACTER_DIR}")
  add_dependencies(host_tests crowdik_wild_characters)
  add_test(NAME wild_characters_motion COMMAND host_tests ${skip_without_vulkan} "[wild-motion]")
  set_tests_properties(wild_characters_motion PROPERTIES SKIP_RETURN_CODE 77)
  add_test(NAME wild_characters_valid COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/characters/validate.sh
           ${PROJECT_SOURCE_DIR} ${wild_files})
endif()
