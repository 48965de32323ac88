# crowdik::cpu, the CPU reference solvers and nothing else: cpu::Solve (chains) and
# cpu::SolveHumanoids, on the model of crowdik::core.
add_library(crowdik_cpu src/chain_solver.cpp src/humanoid_solver.cpp)
add_library(crowdik::cpu ALIAS crowdik_cpu)
set_target_properties(crowdik_cpu PROPERTIES EXPORT_NAME cpu POSITION_INDEPENDENT_CODE ON)
target_include_directories(crowdik_cpu PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(crowdik_cpu PUBLIC crowdik_core Threads::Threads
  PRIVATE $<BUILD_INTERFACE:crowdik_core_internal> $<BUILD_INTERFACE:crowdik_fp>
          $<BUILD_INTERFACE:crowdik_warnings>)
