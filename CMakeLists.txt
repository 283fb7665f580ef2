# msk — musculoskeletal motor control pipeline.
# Layout conventions (so independent rooms never edit a shared list):
#   pipeline/**/*.cpp, runners/*.cpp      -> static library msk (libmsk)
#   stages/msk-<name>/*.cpp               -> executable build/bin/msk-<name>
#   tests/{unit,integration,regression}/*_test.cpp -> one gtest binary each, ctest label = folder
#   bench/*_bench.cpp                     -> one Google Benchmark binary each (build/bench/)
cmake_minimum_required(VERSION 3.20)
# C is enabled because find_package(HDF5 COMPONENTS C CXX) needs it.
project(msk VERSION 0.1.0 LANGUAGES C CXX)

# Simbody 3.7 headers do not compile as C++20 (ambiguous operator==).
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# Debian's Simbody 3.7 is built without NDEBUG; a TU that includes Simbody with
# NDEBUG defined crashes in realizeTopology (object layouts differ). CMake's
# stock Release/RelWithDebInfo/MinSizeRel flags add -DNDEBUG, so every
# configuration's flags are replaced here. Eigen's asserts are dropped with
# EIGEN_NO_DEBUG instead. pipeline/model/simbody_guard.h turns a violation into
# a compile error.
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Optimized CACHE STRING "Build type (flags never define NDEBUG)" FORCE)
endif()
set(MSK_OPT_FLAGS "-O2 -DEIGEN_NO_DEBUG")
foreach(cfg OPTIMIZED RELEASE RELWITHDEBINFO MINSIZEREL)
  set(CMAKE_CXX_FLAGS_${cfg} "${MSK_OPT_FLAGS}" CACHE STRING "" FORCE)
  set(CMAKE_C_FLAGS_${cfg} "${MSK_OPT_FLAGS}" CACHE STRING "" FORCE)
endforeach()
set(CMAKE_CXX_FLAGS_DEBUG "-O0 -g" CACHE STRING "" FORCE)
add_compile_options(-Wall -Wextra -Wno-unused-parameter)

# Link with gold (it comes with binutils) when the toolchain can: about half of ld.bfd's CPU
# per executable here, and the build links ~75 (docs/benchmarks.md §6). The linker does not
# change the compiled code. -DMSK_LINKER=bfd|lld|gold|default chooses.
set(MSK_LINKER gold CACHE STRING "Linker for -fuse-ld= (default: the compiler's)")
if(NOT MSK_LINKER STREQUAL "default")
  include(CheckLinkerFlag)
  check_linker_flag(CXX -fuse-ld=${MSK_LINKER} MSK_HAVE_LD_${MSK_LINKER})
  if(MSK_HAVE_LD_${MSK_LINKER})
    add_link_options(-fuse-ld=${MSK_LINKER})
  endif()
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Ceres REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C CXX)
find_package(Simbody REQUIRED)
find_package(TBB REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(valijson REQUIRED)
find_package(OpenSSL REQUIRED)
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
find_package(Threads REQUIRED)

# `git describe` goes into one generated header, refreshed at every build but
# rewritten only when it changes (see cmake/git_describe.cmake); only
# pipeline/core/version.cpp includes it.
set(MSK_GENERATED_DIR ${CMAKE_BINARY_DIR}/generated)
add_custom_target(msk_git_describe
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DOUT=${MSK_GENERATED_DIR}/msk_git_describe.h
          -P ${CMAKE_SOURCE_DIR}/cmake/git_describe.cmake
  BYPRODUCTS ${MSK_GENERATED_DIR}/msk_git_describe.h
  COMMENT "" VERBATIM)

# ---------------------------------------------------------------- libmsk
# One static library per room (docs/design.md §2), linked along the allowed
# dependencies; `msk` is all of them. A test named <room>_*_test.cpp links only
# its room, so a half-finished file in another room does not break it.
set(MSK_ROOMS core io model kinematics control synergy sim runners)
set(MSK_DEPS_core "")
set(MSK_DEPS_io core)
set(MSK_DEPS_model core)
set(MSK_DEPS_kinematics model)
set(MSK_DEPS_control model kinematics)
set(MSK_DEPS_synergy core)
set(MSK_DEPS_sim model control)
set(MSK_DEPS_runners core io)
add_library(msk INTERFACE)
foreach(room ${MSK_ROOMS})
  if(room STREQUAL "runners")
    file(GLOB_RECURSE srcs CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/runners/*.cpp)
  else()
    file(GLOB_RECURSE srcs CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/pipeline/${room}/*.cpp)
  endif()
  if(srcs)
    add_library(msk_${room} STATIC ${srcs})
  else()
    add_library(msk_${room} INTERFACE)
  endif()
  get_target_property(kind msk_${room} TYPE)
  if(kind STREQUAL "INTERFACE_LIBRARY")
    set(vis INTERFACE)
  else()
    set(vis PUBLIC)
  endif()
  target_include_directories(msk_${room} ${vis} ${CMAKE_SOURCE_DIR} ${HDF5_INCLUDE_DIRS})
  target_compile_definitions(msk_${room} ${vis}
    MSK_VERSION="${PROJECT_VERSION}" MSK_SOURCE_DIR="${CMAKE_SOURCE_DIR}" ${HDF5_DEFINITIONS})
  target_link_libraries(msk_${room} ${vis}
    Eigen3::Eigen Ceres::ceres SimTKsimbody SimTKmath SimTKcommon
    TBB::tbb nlohmann_json::nlohmann_json valijson OpenSSL::Crypto
    ${HDF5_LIBRARIES} ${HDF5_CXX_LIBRARIES} Threads::Threads)
  foreach(dep ${MSK_DEPS_${room}})
    target_link_libraries(msk_${room} ${vis} msk_${dep})
  endforeach()
  target_link_libraries(msk INTERFACE msk_${room})
endforeach()
add_dependencies(msk_core msk_git_describe)
target_include_directories(msk_core PRIVATE ${MSK_GENERATED_DIR})

# Shared command-line plumbing of the stages (CLI11 lives only here and in stages/).
file(GLOB MSK_STAGE_COMMON CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/stages/common/*.cpp)
if(MSK_STAGE_COMMON)
  add_library(msk_stage_common STATIC ${MSK_STAGE_COMMON})
  target_link_libraries(msk_stage_common PUBLIC msk_core CLI11::CLI11)
else()
  add_library(msk_stage_common INTERFACE)
  target_link_libraries(msk_stage_common INTERFACE msk_core CLI11::CLI11)
endif()

# ---------------------------------------------------------------- stages
file(GLOB MSK_STAGE_DIRS LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/stages/msk-*)
set(MSK_STAGE_TARGETS "")
foreach(dir ${MSK_STAGE_DIRS})
  if(IS_DIRECTORY ${dir})
    get_filename_component(exe ${dir} NAME)
    file(GLOB srcs CONFIGURE_DEPENDS ${dir}/*.cpp)
    if(srcs)
      add_executable(${exe} ${srcs})
      # stages/msk-x/rooms.txt (optional) lists the rooms the stage links;
      # default: all of libmsk.
      set(rooms msk)
      if(EXISTS ${dir}/rooms.txt)
        file(STRINGS ${dir}/rooms.txt lines)
        string(REPLACE " " ";" lines "${lines}")
        set(rooms "")
        foreach(r ${lines})
          list(APPEND rooms msk_${r})
        endforeach()
      endif()
      target_link_libraries(${exe} PRIVATE msk_stage_common ${rooms})
      list(APPEND MSK_STAGE_TARGETS ${exe})
    endif()
  endif()
endforeach()

# ---------------------------------------------------------------- tests
enable_testing()
include(GoogleTest)
# Fails a test when a library prints a warning (tests/common/warning_guard.cpp); compiled once,
# linked as an object into every test binary (a static library would drop its registration).
add_library(msk_warning_guard OBJECT ${CMAKE_SOURCE_DIR}/tests/common/warning_guard.cpp)
target_include_directories(msk_warning_guard PRIVATE ${CMAKE_SOURCE_DIR})
target_link_libraries(msk_warning_guard PRIVATE GTest::gtest glog::glog)
foreach(label unit integration regression)
  file(GLOB tests CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/${label}/*_test.cpp)
  foreach(src ${tests})
    get_filename_component(name ${src} NAME_WE)
    set(tgt ${label}_${name})
    add_executable(${tgt} ${src} $<TARGET_OBJECTS:msk_warning_guard>)
    set_target_properties(${tgt} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
    string(REGEX MATCH "^[a-z]+" prefix ${name})
    if(label STREQUAL "unit" AND prefix IN_LIST MSK_ROOMS)
      target_link_libraries(${tgt} PRIVATE msk_${prefix} GTest::gtest GTest::gtest_main)
    else()
      target_link_libraries(${tgt} PRIVATE msk msk_stage_common GTest::gtest GTest::gtest_main)
    endif()
    target_link_libraries(${tgt} PRIVATE glog::glog)
    target_compile_definitions(${tgt} PRIVATE MSK_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
    # Integration and regression tests run the stage executables.
    if(MSK_STAGE_TARGETS AND NOT label STREQUAL "unit")
      add_dependencies(${tgt} ${MSK_STAGE_TARGETS})
    endif()
    gtest_discover_tests(${tgt} PROPERTIES LABELS ${label} DISCOVERY_TIMEOUT 60
      WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
  endforeach()
endforeach()

# ---------------------------------------------------------------- benchmarks
file(GLOB MSK_BENCHES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/bench/*_bench.cpp)
foreach(src ${MSK_BENCHES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
  # bench/<room>_*_bench.cpp links only its room (like unit tests).
  string(REGEX MATCH "^[a-z]+" prefix ${name})
  if(prefix IN_LIST MSK_ROOMS)
    target_link_libraries(${name} PRIVATE msk_${prefix} benchmark::benchmark)
  else()
    target_link_libraries(${name} PRIVATE msk benchmark::benchmark)
  endif()
  target_compile_definitions(${name} PRIVATE MSK_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
endforeach()
