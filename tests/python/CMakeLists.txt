# The Python package's tests (pytest, Debian's python3-pytest), one ctest each, run by Debian's
# interpreter on the build tree's package (CROWDIK_PYTHON_DIR), label "python"
# (docs/TESTING.md, "Python").
set(crowdik_python_tests records solvers files dataset readme)
set(crowdik_python_env "")
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize=[^ ]*address")
  # The interpreter is not instrumented: clang's ASan runtime is preloaded for the module. Leaks
  # are not checked: CPython leaves most of what it allocated to the end of the process. The
  # dataset's and the README's tests are Dask and Python, not the module's C++: release only.
  execute_process(COMMAND ${CMAKE_CXX_COMPILER}
                          -print-file-name=libclang_rt.asan-${CMAKE_SYSTEM_PROCESSOR}.so
                  OUTPUT_VARIABLE asan_runtime OUTPUT_STRIP_TRAILING_WHITESPACE)
  set(crowdik_python_tests records solvers files)
  set(crowdik_python_env "LD_PRELOAD=${asan_runtime};ASAN_OPTIONS=detect_leaks=0;")
endif()
foreach(name IN LISTS crowdik_python_tests)
  add_test(NAME python_${name}
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/test_${name}.py
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(python_${name} PROPERTIES LABELS python ENVIRONMENT
    "${crowdik_python_env}PYTHONDONTWRITEBYTECODE=1;PYTHONPATH=${CROWDIK_PYTHON_DIR};CROWDIK_SOURCE_DIR=${PROJECT_SOURCE_DIR};CROWDIK_TOOL=$<TARGET_FILE:crowdik>")
endforeach()
# Their seconds in CI's sanitizer run as COST (python_dataset: release only, about twice its
# release seconds), so that ctest starts them first (tests/CMakeLists.txt).
set_tests_properties(python_solvers PROPERTIES COST 49)
if(TEST python_dataset)
  set_tests_properties(python_dataset PROPERTIES COST 38)
endif()
