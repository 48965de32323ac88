# A user's project: finds the installed crowdik and solves a batch with it.
cmake_minimum_required(VERSION 3.25)
project(crowdik_consumer CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(crowdik REQUIRED)
add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE crowdik::vk)
# The README's "API in ten lines", extracted by run.cmake.
add_executable(readme_api ${README_API})
target_link_libraries(readme_api PRIVATE crowdik::vk)
