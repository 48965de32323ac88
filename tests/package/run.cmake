# ctest's find_package check: install the build tree into a scratch prefix, then configure,
# build and run tests/package against it, as a user would: its consumer and the README's "API
# in ten lines", taken from the README as written.
function(run)
  execute_process(COMMAND ${ARGV} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGV}\n${out}")
  endif()
  message("${out}")
endfunction()
file(REMOVE_RECURSE ${WORK})
file(READ ${README} readme)
string(REGEX MATCH "## The API in ten lines\n\n```cpp\n(.*)\n```\n\nChains alone" found "${readme}")
if(NOT found)
  message(FATAL_ERROR "README.md: no C++ block under \"## The API in ten lines\"")
endif()
file(WRITE ${WORK}/readme_api.cpp "${CMAKE_MATCH_1}\n")
run(${CMAKE_COMMAND} --install ${BUILD} --prefix ${WORK}/prefix)
run(${CMAKE_COMMAND} -S ${SOURCE} -B ${WORK}/build -DCMAKE_PREFIX_PATH=${WORK}/prefix
    -DCMAKE_BUILD_TYPE=Release -DREADME_API=${WORK}/readme_api.cpp)
run(${CMAKE_COMMAND} --build ${WORK}/build)
run(${WORK}/build/consumer)
run(${WORK}/build/readme_api)
