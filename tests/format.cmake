# ctest's format check (cmake -DROOT=<source dir> -DCLANG_FORMAT=<clang-format> -P format.cmake):
# every C++ file of the project is as clang-format writes it with the committed .clang-format.
# The GLSL is kept in the same style by hand (clang-format does not parse it).
cmake_minimum_required(VERSION 3.25)
set(patterns "")
foreach(folder core cpu_reference host motion io draw tools python bench tests)
  list(APPEND patterns ${ROOT}/${folder}/*.cpp ${ROOT}/${folder}/*.h)
endforeach()
file(GLOB_RECURSE files RELATIVE ${ROOT} ${patterns})
list(LENGTH files count)
if(count EQUAL 0)
  message(FATAL_ERROR "no C++ file found under ${ROOT}")
endif()
execute_process(COMMAND ${CLANG_FORMAT} --dry-run --Werror ${files} WORKING_DIRECTORY ${ROOT}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "not as clang-format writes them (run `clang-format -i` on the files named):\n${out}")
endif()
message("${count} C++ files formatted as .clang-format says")
