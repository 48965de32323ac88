# ctest's mirror_names check (cmake -DROOT=<source dir> -P mirror_names.cmake): each GLSL file
# of the kernels and its C++ twin in the CPU reference define the same helper and stage names
# (docs/ALGORITHM.md). A name on one side only must be listed below for that side, with the
# reason; the check fails on any other one-sided name (a stage renamed on one side only shows on
# both) and on a listed name that is no longer one-sided (a stale list).
#
# A definition is a line, at the left margin or indented once (members of the CPU reference's
# working-set structs), of a return type, then a CamelCase name and "(": the project's style
# for functions on both sides (variables are snake_case).
cmake_minimum_required(VERSION 3.25)

function(defined_names out)
  set(names "")
  foreach(file IN LISTS ARGN)
    file(STRINGS ${ROOT}/${file} lines REGEX
         "^(  )?((inline|static|constexpr|const|precise) )*[A-Za-z_][A-Za-z0-9_:<>]*[&*]? +([A-Z][A-Za-z0-9_]*::)?[A-Z][A-Za-z0-9_]*\\(")
    foreach(line IN LISTS lines)
      if(line MATCHES "^ *(return|else|case|new|delete|throw) ")
        continue()
      endif()
      string(REGEX REPLACE "\\(.*" "" line "${line}")
      string(REGEX REPLACE ".*[ :]" "" name "${line}")
      list(APPEND names ${name})
    endforeach()
  endforeach()
  list(REMOVE_DUPLICATES names)
  list(SORT names)
  set(${out} ${names} PARENT_SCOPE)
endfunction()

set(failures "")
# mirror(NAME <pair> GLSL <files> CPP <files> GLSL_ONLY <names> CPP_ONLY <names>)
function(mirror)
  cmake_parse_arguments(PARSE_ARGV 0 arg "" "NAME" "GLSL;CPP;GLSL_ONLY;CPP_ONLY")
  defined_names(glsl ${arg_GLSL})
  defined_names(cpp ${arg_CPP})
  if(NOT glsl OR NOT cpp)
    list(APPEND failures "${arg_NAME}: no definition found in ${arg_GLSL} or ${arg_CPP}")
  endif()
  set(shared ${glsl})
  list(REMOVE_ITEM shared ${arg_GLSL_ONLY})
  foreach(side glsl cpp)
    string(TOUPPER ${side} SIDE)
    if(side STREQUAL "glsl")
      set(other ${cpp})
      set(files ${arg_GLSL})
      set(other_files ${arg_CPP})
    else()
      set(other ${glsl})
      set(files ${arg_CPP})
      set(other_files ${arg_GLSL})
    endif()
    foreach(name IN LISTS ${side})
      if(NOT name IN_LIST other AND NOT name IN_LIST arg_${SIDE}_ONLY)
        list(APPEND failures "${arg_NAME}: ${name} is defined in ${files} but not in ${other_files}")
      endif()
    endforeach()
    foreach(name IN LISTS arg_${SIDE}_ONLY)
      if(NOT name IN_LIST ${side})
        list(APPEND failures "${arg_NAME}: ${name}, listed as ${side} only, is not defined in ${files}")
      elseif(name IN_LIST other)
        list(APPEND failures "${arg_NAME}: ${name}, listed as ${side} only, is defined in ${other_files} too")
      endif()
    endforeach()
  endforeach()
  list(LENGTH shared count)
  message("${arg_NAME}: ${count} names on both sides: ${shared}")
  set(failures ${failures} PARENT_SCOPE)
endfunction()

mirror(NAME helpers GLSL shaders/fabrik_math.glsl CPP core/src/fabrik_math.h
  # Conversions between GLM's quaternion and the (x, y, z, w) vec4 of both solvers, and GLSL's
  # .xyz swizzle: GLSL has the vec4 natively.
  CPP_ONLY ToGlm ToQuat Xyz)

mirror(NAME validation GLSL shaders/validate.glsl CPP core/src/validate.h)

mirror(NAME chain_solver
  GLSL shaders/chain_solver.glsl shaders/chain_solver.comp
  CPP cpu_reference/src/chain_solver.cpp core/src/chain.cpp
  GLSL_ONLY
    # Records read from buffers and texels as words, outputs stored as 8-word blocks: the CPU
    # reads and writes the C++ structs.
    V3 Q4 RawInputRotation InputOrientationWeight LimitIndex ReadChain ReadJoints RecordWord
    RecordBlockWord RecordWordIn StoreOutputs
    # A long solve split over dispatches (docs/ALGORITHM.md, "The chain kernel"): the CPU runs
    # SolveChain's parts in one call.
    StartChain StretchIfBeyondReach IterateUntil FinishChain LoadProgress Progress ProgressPosition
    # q[] holds the input rotations only until Rotations overwrites it (the CPU keeps them
    # apart): ParentFrame and ApplyJointLimit with the parent's input rotation passed in.
    ParentFrameOf ApplyJointLimitIn
  CPP_ONLY
    # The API: batch checks, the thread split, the limit builders (angles to cosine/sine pairs
    # on the host, so that no solver evaluates a trigonometric function).
    Solve SolveChains ValidateBatch BatchProblem IdleLimitProblem HingeLimit ConeLimit TwistLimit)

mirror(NAME terrain GLSL shaders/terrain.glsl CPP core/src/terrain.h core/src/terrain.cpp
  # The API: the terrain's checks, the height and normal for callers; CellHeight and CellNormal
  # are the kernel's Height (humanoid_solver.comp) and TerrainNormal bodies, shared by the
  # CPU's solver and API.
  # CellUsable and GridUsable: the checks the terrain samplers make before they index a grid
  # that may not have passed Validate (a caller's), which the kernel's validated terrain needs not.
  CPP_ONLY TerrainProblem Validate TerrainHeight CellHeight CellNormal CellUsable GridUsable)

mirror(NAME humanoid_solver
  GLSL shaders/humanoid_solver.comp shaders/humanoid_rig.glsl shaders/humanoid_ground.glsl
       shaders/humanoid_record.glsl
  CPP cpu_reference/src/humanoid_solver.cpp core/src/animated_pose.h
      core/src/humanoid.cpp
  GLSL_ONLY
    # Records read from buffers and texels as words, the rig from specialisation constants, the
    # record stored as 8-word blocks: the CPU reads and writes the C++ structs.
    F V3 Q4 RigInfoFromWords RigJointFromWords RigChainFromWords JointLimitFromWords
    ReadInputs LocalRotation Target RecordWord
    # The accessors chain_solver.glsl asks its includer for (the CPU gives SolveRigChain a
    # chain batch of the body's pose).
    InputPosition RawInputRotation InputOrientationWeight LimitIndex JointLimitOf
    # One chain of the rig at a constant index: the kernel's loop over the rig's chains is
    # unrolled into calls (docs/ALGORITHM.md, "The humanoid kernel").
    SolveChainOfRig
  CPP_ONLY
    # The API: batch checks, the thread split, the loop budget, forward kinematics and the
    # local transforms of a pose for callers, the session that carries the ground state
    # between frames, the output sizes and the owning output.
    SolveHumanoids SolveHumanoid ValidateHumanoidBatch ValidateHumanoidInputs HumanoidBatchProblem
    CheckLoopTrips HumanoidLoopTrips ForwardKinematics WorldToLocal Batch Advance
    HumanoidOutputSizes Resize
    # Forward kinematics' check of a caller's rig before it indexes it.
    JointsWalkable)

if(failures)
  list(JOIN failures "\n  " text)
  message(FATAL_ERROR "the kernels and the CPU reference do not mirror each other's names:\n  ${text}")
endif()
