# msk — musculoskeletal motor control pipeline.
# Layout conventions (so independent rooms never edit a shared list):
#   pipeline/**/*.cpp, runners/*.cpp      -> static library msk (libmsk)
#   stages/msk-<name>/*.cpp               -> executable build/bin/msk-<name>
#   tests/unit/<room>_*_test.cpp                   -> gtest binary build/tests/unit_<room>
#   tests/{integration,regression}/*_test.cpp     -> build/tests/{integration,regression}
#   (ctest label = folder; ctest runs every TEST in a process of its own)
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

# ---------------------------------------------------------------- unity batches
# Most of a clean build is the same header templates (Eigen, nlohmann-json, Simbody, gtest)
# parsed, instantiated and compiled at -O2 once per translation unit. Compiling a target's
# sources in batches of MSK_UNITY_BATCH files does that work once per batch
# (docs/benchmarks.md §6). -DMSK_UNITY_BUILD=OFF compiles file by file, which is also how to
# check that every file includes what it uses.
option(MSK_UNITY_BUILD "Compile each target's sources in unity batches" ON)
set(MSK_UNITY_BATCH 16 CACHE STRING "Source files per unity batch")
function(msk_unity tgt)
  if(MSK_UNITY_BUILD)
    set_target_properties(${tgt} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE ${MSK_UNITY_BATCH})
  endif()
endfunction()

# Simbody's headers (through pipeline/model/simbody_guard.h) take a third of the CPU of a unit
# that includes them. The targets whose units do (rooms model, kinematics, control, sim, the
# stages that link model, their tests) share one precompiled header, built with msk_model's
# flags; -Winvalid-pch says so if a target's flags ever make GCC refuse it. -DMSK_PCH=OFF
# compiles without it.
option(MSK_PCH "Precompile Simbody's headers for the targets that include them" ON)
function(msk_simbody_pch tgt)
  if(MSK_PCH)
    if(tgt STREQUAL "msk_model")
      target_precompile_headers(msk_model PRIVATE ${CMAKE_SOURCE_DIR}/pipeline/model/simbody_guard.h)
    else()
      target_precompile_headers(${tgt} REUSE_FROM msk_model)
    endif()
    target_compile_options(${tgt} PRIVATE -Winvalid-pch)
  endif()
endfunction()
set(MSK_SIMBODY_ROOMS model kinematics control sim)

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
    msk_unity(msk_${room})
    if(room IN_LIST MSK_SIMBODY_ROOMS)
      msk_simbody_pch(msk_${room})
    endif()
    # The NNMF's H pass at fixed ranks stays out of the batches: GCC's time for Eigen's
    # fixed-size instantiations grows faster than their number when they share a unit
    # (pipeline/synergy/nnmf_h_pass.h; docs/benchmarks.md §6).
    foreach(src ${srcs})
      if(src MATCHES "/nnmf_h_pass[^/]*\\.cpp$")
        set_source_files_properties(${src} PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
      endif()
    endforeach()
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
  msk_unity(msk_stage_common)
  target_link_libraries(msk_stage_common PUBLIC msk_core CLI11::CLI11)
else()
  add_library(msk_stage_common INTERFACE)
  target_link_libraries(msk_stage_common INTERFACE msk_core CLI11::CLI11)
endif()

# ---------------------------------------------------------------- tests
# Defined before the stages: ninja starts ready compiles in the order they are declared, and
# the test units are the build's longest (docs/benchmarks.md §6).
enable_testing()
include(GoogleTest)
# Fails a test when a library prints a warning (tests/common/warning_guard.cpp); compiled once,
# linked as an object into every test binary (a static library would drop its registration).
add_library(msk_warning_guard OBJECT ${CMAKE_SOURCE_DIR}/tests/common/warning_guard.cpp)
target_include_directories(msk_warning_guard PRIVATE ${CMAKE_SOURCE_DIR})
target_link_libraries(msk_warning_guard PRIVATE GTest::gtest glog::glog)
# One gtest binary per label and room: tests/unit/<room>_*_test.cpp -> build/tests/unit_<room>
# (links only its room, so a half-finished file in another room does not break it);
# tests/integration/*_test.cpp -> build/tests/integration, tests/regression/*_test.cpp ->
# build/tests/regression (these link everything and run the stage executables). ctest still
# sees every TEST as its own test (gtest_discover_tests) and runs each in its own process.
# Each test file keeps its helpers in an anonymous namespace, so the files of one binary can
# share a unity batch.
foreach(label unit integration regression)
  file(GLOB tests CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/${label}/*_test.cpp)
  set(groups "")
  foreach(src ${tests})
    get_filename_component(name ${src} NAME_WE)
    string(REGEX MATCH "^[a-z]+" prefix ${name})
    if(label STREQUAL "unit" AND prefix IN_LIST MSK_ROOMS)
      set(group ${label}_${prefix})
    else()
      set(group ${label})
    endif()
    list(APPEND groups ${group})
    list(APPEND MSK_TEST_SOURCES_${group} ${src})
  endforeach()
  list(REMOVE_DUPLICATES groups)
  foreach(tgt ${groups})
    # The sources compile as an object library, so that only the link of a test binary that
    # runs the stages waits for them (add_dependencies on the executable would hold back its
    # compiles too).
    add_library(${tgt}_objects OBJECT ${MSK_TEST_SOURCES_${tgt}})
    msk_unity(${tgt}_objects)
    string(REGEX REPLACE "^${label}_" "" room ${tgt})
    if(label STREQUAL "unit" AND room IN_LIST MSK_ROOMS)
      set(libs msk_${room})
      if(room IN_LIST MSK_SIMBODY_ROOMS)
        msk_simbody_pch(${tgt}_objects)
      endif()
    else()
      set(libs msk msk_stage_common)
      list(APPEND MSK_TESTS_RUNNING_STAGES ${tgt})
      if(label STREQUAL "integration")
        msk_simbody_pch(${tgt}_objects)
      endif()
    endif()
    target_link_libraries(${tgt}_objects PUBLIC ${libs} GTest::gtest GTest::gtest_main glog::glog)
    target_compile_definitions(${tgt}_objects PRIVATE MSK_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
    # Linking the object library links its objects (and what it links).
    add_executable(${tgt} $<TARGET_OBJECTS:msk_warning_guard>)
    set_target_properties(${tgt} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
    target_link_libraries(${tgt} PRIVATE ${tgt}_objects)
    gtest_discover_tests(${tgt} PROPERTIES LABELS ${label} DISCOVERY_TIMEOUT 60
      WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
  endforeach()
endforeach()

# ---------------------------------------------------------------- stages
file(GLOB MSK_STAGE_DIRS LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/stages/msk-*)
set(MSK_STAGE_TARGETS "")
foreach(dir ${MSK_STAGE_DIRS})
  if(IS_DIRECTORY ${dir})
    get_filename_component(exe ${dir} NAME)
    file(GLOB srcs CONFIGURE_DEPENDS ${dir}/*.cpp)
    if(srcs)
      add_executable(${exe} ${srcs})
      msk_unity(${exe})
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
      if(NOT EXISTS ${dir}/rooms.txt OR "msk_model" IN_LIST rooms)
        msk_simbody_pch(${exe})
      endif()
      list(APPEND MSK_STAGE_TARGETS ${exe})
    endif()
  endif()
endforeach()

# Integration and regression tests run the stage executables: building them builds the stages.
foreach(tgt ${MSK_TESTS_RUNNING_STAGES})
  add_dependencies(${tgt} ${MSK_STAGE_TARGETS})
endforeach()

# ---------------------------------------------------------------- benchmarks
file(GLOB MSK_BENCHES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/bench/*_bench.cpp)
add_custom_target(benchmarks)
foreach(src ${MSK_BENCHES})
  get_filename_component(name ${src} NAME_WE)
  # Not part of `all` (so not of `make build`, `make test` or CI): `make bench` builds them.
  add_executable(${name} EXCLUDE_FROM_ALL ${src})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
  # bench/<room>_*_bench.cpp links only its room (like unit tests).
  string(REGEX MATCH "^[a-z]+" prefix ${name})
  if(prefix IN_LIST MSK_ROOMS)
    target_link_libraries(${name} PRIVATE msk_${prefix} benchmark::benchmark)
  else()
    target_link_libraries(${name} PRIVATE msk benchmark::benchmark)
  endif()
  target_compile_definitions(${name} PRIVATE MSK_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
  add_dependencies(benchmarks ${name})
endforeach()
