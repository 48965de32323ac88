# A user's project: finds the installed crowdik and solves batches with it.
cmake_minimum_required(VERSION 3.25)
project(crowdik_consumer CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(crowdik REQUIRED)
# Each solver library alone: the CPU reference without Vulkan, the Vulkan solvers without the
# CPU reference or the motion library.
add_executable(consumer_cpu consumer_cpu.cpp)
target_link_libraries(consumer_cpu PRIVATE crowdik::cpu)
add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE crowdik::vk)
# The README's and docs/API.md's code blocks are built by run.cmake, each as a project of its own
# made of the README's CMake block.
