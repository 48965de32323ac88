find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
add_executable(crowdik_bench crowdik_bench.cpp plot.cpp rows.cpp)
target_link_libraries(crowdik_bench PRIVATE crowdik::cpu crowdik::vk crowdik::motion crowdik::io crowdik_draw
  crowdik_test_support CLI11::CLI11 nlohmann_json::nlohmann_json crowdik_warnings)
if(CROWDIK_BUILD_TESTS)
  # Proves the benchmark runs and its kernel output matches; asserts nothing about time.
  add_test(NAME bench_smoke COMMAND crowdik_bench --sizes 1000 --joints 4 --humanoids 200 --reaching 200 --runs 1
           --json ${CMAKE_CURRENT_BINARY_DIR}/bench_smoke.json --plot ${CMAKE_CURRENT_BINARY_DIR}/bench_smoke.png)
  # About twice its release seconds: ctest starts the longest first (tests/CMakeLists.txt).
  set_tests_properties(bench_smoke PROPERTIES COST 60)
endif()
