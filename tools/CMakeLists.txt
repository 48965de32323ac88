find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
add_executable(crowdik crowdik.cpp picture.cpp crowd.cpp crowd_pictures.cpp figure_walk.cpp figure_foot.cpp
               figure_folded_leg.cpp)
target_link_libraries(crowdik PRIVATE crowdik::vk crowdik::motion crowdik_test_support CLI11::CLI11 PkgConfig::CAIRO crowdik_warnings)
install(TARGETS crowdik)
if(CROWDIK_BUILD_TESTS)
  add_test(NAME cli_chains COMMAND crowdik chains --count 5000)
  add_test(NAME cli_picture COMMAND crowdik picture --out ${CMAKE_CURRENT_BINARY_DIR}/chains.svg)
  add_test(NAME cli_refusals COMMAND bash ${PROJECT_SOURCE_DIR}/tests/cli/refusals.sh $<TARGET_FILE:crowdik>)
  add_test(NAME cli_crowd COMMAND crowdik crowd --count 500 --frames 20
           --out-dir ${CMAKE_CURRENT_BINARY_DIR}/pictures)
  add_test(NAME cli_killed_write COMMAND bash ${PROJECT_SOURCE_DIR}/tests/cli/killed_write.sh
           $<TARGET_FILE:crowdik> ${CMAKE_CURRENT_BINARY_DIR}/killed)
  add_test(NAME cli_out_of_memory COMMAND bash ${PROJECT_SOURCE_DIR}/tests/cli/out_of_memory.sh $<TARGET_FILE:crowdik>)
endif()
