# The Python package crowdik (docs/PYTHON.md): crowdik._crowdik, a pybind11 module over the
# libraries, and the package's Python files (crowdik/*.py), laid out together in the build tree
# (build/python/crowdik) for the tests, and installed by `cmake --install` into
# CROWDIK_PYTHON_INSTALL_DIR under the prefix. Debian's packages: python3-dev, python3-pybind11,
# python3-numpy; crowdik.dataset also python3-dask and python3-distributed.
#
# Debian's interpreter, whose site holds Debian's numpy, pybind11 and dask: a python3 earlier on
# PATH (pyenv, a virtual environment) may hold none of them. -DPython3_EXECUTABLE=... picks
# another.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG REQUIRED)
find_package(nlohmann_json REQUIRED)  # run_scene's stats

pybind11_add_module(crowdik_python MODULE NO_EXTRAS src/module.cpp src/records.cpp src/model.cpp
  src/cpu.cpp src/vk.cpp src/scene.cpp)
set_target_properties(crowdik_python PROPERTIES OUTPUT_NAME _crowdik
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/crowdik)
target_compile_definitions(crowdik_python PRIVATE CROWDIK_VERSION="${PROJECT_VERSION}")
# pybind11's headers are included as system headers: the warnings are the module's own.
target_link_libraries(crowdik_python PRIVATE crowdik::cpu crowdik::vk crowdik::motion crowdik::io
  nlohmann_json::nlohmann_json crowdik_fp crowdik_warnings)

set(crowdik_python_files __init__.py cpu.py vk.py dataset.py)
foreach(file IN LISTS crowdik_python_files)
  configure_file(crowdik/${file} ${CMAKE_CURRENT_BINARY_DIR}/crowdik/${file} COPYONLY)
endforeach()
set(CROWDIK_PYTHON_DIR ${CMAKE_CURRENT_BINARY_DIR} CACHE INTERNAL
    "the build tree's folder holding the package crowdik, for PYTHONPATH")

# Debian's interpreter looks for local packages in lib/python3.X/dist-packages under /usr/local.
set(CROWDIK_PYTHON_INSTALL_DIR
    lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages CACHE STRING
    "Where the package crowdik is installed, relative to the install prefix")
install(TARGETS crowdik_python LIBRARY DESTINATION ${CROWDIK_PYTHON_INSTALL_DIR}/crowdik
        COMPONENT python)
list(TRANSFORM crowdik_python_files PREPEND crowdik/)
install(FILES ${crowdik_python_files} DESTINATION ${CROWDIK_PYTHON_INSTALL_DIR}/crowdik
        COMPONENT python)

if(CROWDIK_BUILD_TESTS)
  add_subdirectory(${PROJECT_SOURCE_DIR}/tests/python ${CMAKE_BINARY_DIR}/tests/python)
endif()
