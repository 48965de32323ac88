# Test support, never installed: seeded random chain batches (scenarios.h), for the tests, the
# fuzz targets and the benchmark.
add_library(crowdik_test_support STATIC scenarios.cpp)
target_include_directories(crowdik_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# crowdik_fp: the same batches, to the bit, on every machine.
target_link_libraries(crowdik_test_support PUBLIC crowdik_core PRIVATE crowdik_core_internal crowdik_fp crowdik_warnings)
