# A user's project: finds the installed crowdik and solves a batch with it.
cmake_minimum_required(VERSION 3.25)
project(crowdik_consumer CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(crowdik REQUIRED)
add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE crowdik::vk)
