cmake_minimum_required(VERSION 3.16)
project(legged_nmpc VERSION 0.1.0 LANGUAGES C CXX)

# One CMakeLists.txt, two ways to build it:
#  * plain CMake (`cmake -S . -B build`): the ROS-free core, the MuJoCo simulator wrapper, the
#    command-line tools, tests and benchmarks;
#  * colcon (catkin build type): the same, plus the ROS 1 nodes in nodes/. colcon's catkin task
#    passes CATKIN_INSTALL_INTO_PREFIX_ROOT, which is how we tell the two apart; the option can
#    also be set by hand.

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  # The closed-loop tests run the robot in physics: an unoptimised build is 10-50x slower.
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

if(DEFINED CATKIN_INSTALL_INTO_PREFIX_ROOT OR DEFINED CATKIN_DEVEL_PREFIX)
  set(_legged_nmpc_ros_default ON)
else()
  set(_legged_nmpc_ros_default OFF)
endif()
option(LEGGED_NMPC_WITH_ROS "Build the ROS 1 nodes (needs catkin and roscpp)" ${_legged_nmpc_ros_default})
option(LEGGED_NMPC_BUILD_TESTS "Build the gtest suites" ON)
option(LEGGED_NMPC_BUILD_BENCHMARKS "Build the Google Benchmark suite" ON)
# The QP and the model are small dense kernels (24 x 24 blocks): with the build machine's vector
# units (AVX2/AVX-512 + FMA instead of the SSE2 baseline) Eigen runs them 2-4x faster, so native
# code is the default, as in OCS2. The flag is a PUBLIC compile option of the core so that every
# consumer (our nodes, tests, and projects using the installed package) compiles Eigen with the
# same vector width and alignment: mixing them would break the ABI of fixed-size Eigen members.
# Turn it OFF for binaries that must run on other CPUs (e.g. a Debian package).
include(CheckCXXCompilerFlag)
check_cxx_compiler_flag(-march=native LEGGED_NMPC_COMPILER_HAS_MARCH_NATIVE)
option(LEGGED_NMPC_NATIVE "Compile for this machine's CPU (-march=native; faster, not portable)"
  ${LEGGED_NMPC_COMPILER_HAS_MARCH_NATIVE})

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

add_compile_options(-Wall -Wextra -Wno-unused-parameter)
if(LEGGED_NMPC_NATIVE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU"
   AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  # GCC 12's own AVX-512 intrinsics (_mm512_extractf64x4_pd via _mm256_undefined_pd) trip
  # -W(maybe-)uninitialized once inlined into Eigen's packet code: ~1000 false positives per
  # build (GCC bug 105593, fixed in GCC 13); and Eigen's runtime-size packet loops on
  # fixed-size storage (v.head(n) of a Vector<16>) trip -Warray-bounds in code GCC cannot prove
  # dead; with AVX2, Eigen's BlasUtil index arithmetic trips -Waggressive-loop-optimizations the
  # same way. Our own targets only; consumers are unaffected.
  add_compile_options(-Wno-maybe-uninitialized -Wno-uninitialized -Wno-array-bounds
    -Wno-aggressive-loop-optimizations)
endif()

# ---------------------------------------------------------------------------------------------
# Dependencies (all from Debian's packages, see scripts/deps.sh)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(urdfdom REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(Threads REQUIRED)
if(LEGGED_NMPC_BUILD_TESTS)
  # Most suites run the robot in the MuJoCo simulator: without it they cannot build.
  find_package(mujoco REQUIRED)
else()
  find_package(mujoco QUIET)
endif()

if(LEGGED_NMPC_BUILD_TESTS OR LEGGED_NMPC_BUILD_BENCHMARKS)
  # SuiteSparse 5 (Debian 12) ships no CMake config: find the pieces the reference QP (the
  # sparse KKT solver of legged_nmpc_testing, a test-only oracle) uses.
  find_path(SUITESPARSE_INCLUDE_DIR NAMES umfpack.h cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
  foreach(_lib umfpack cholmod amd colamd suitesparseconfig)
    find_library(SUITESPARSE_${_lib}_LIBRARY NAMES ${_lib} REQUIRED)
    list(APPEND SUITESPARSE_LIBRARIES ${SUITESPARSE_${_lib}_LIBRARY})
  endforeach()
endif()

# ---------------------------------------------------------------------------------------------
# ROS (catkin) — only the nodes use it; the core never includes a ROS header.
if(LEGGED_NMPC_WITH_ROS)
  set(LEGGED_NMPC_CATKIN_COMPONENTS roscpp std_msgs geometry_msgs sensor_msgs nav_msgs
      visualization_msgs diagnostic_msgs tf2_ros)
  find_package(catkin REQUIRED COMPONENTS ${LEGGED_NMPC_CATKIN_COMPONENTS} message_generation)
  # The package's own messages and services (msg/, srv/): torque commands, contacts, the policy.
  file(GLOB LEGGED_NMPC_MSG_FILES RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/msg CONFIGURE_DEPENDS
    ${CMAKE_CURRENT_SOURCE_DIR}/msg/*.msg)
  file(GLOB LEGGED_NMPC_SRV_FILES RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/srv CONFIGURE_DEPENDS
    ${CMAKE_CURRENT_SOURCE_DIR}/srv/*.srv)
  add_message_files(FILES ${LEGGED_NMPC_MSG_FILES})
  add_service_files(FILES ${LEGGED_NMPC_SRV_FILES})
  generate_messages(DEPENDENCIES std_msgs geometry_msgs)
  catkin_package(
    INCLUDE_DIRS include
    LIBRARIES legged_nmpc_core
    CATKIN_DEPENDS ${LEGGED_NMPC_CATKIN_COMPONENTS} message_runtime
    DEPENDS EIGEN3)
  # Generated message headers (legged_nmpc/MpcPolicy.h, ...) live in the devel space.
  set(LEGGED_NMPC_ROS_INCLUDE_DIRS ${CATKIN_DEVEL_PREFIX}/${CATKIN_GLOBAL_INCLUDE_DESTINATION}
    ${catkin_INCLUDE_DIRS})
endif()

set(LEGGED_NMPC_SHARE_DIR "${CMAKE_INSTALL_FULL_DATADIR}/legged_nmpc")

# ---------------------------------------------------------------------------------------------
# The core: header-first (include/legged_nmpc/...: every interface and its contract), each heavy
# class's member definitions in a .cpp beside it in src/, compiled once here rather than in every
# test and tool that includes the header. ROS-free and MuJoCo-free.
file(GLOB_RECURSE LEGGED_NMPC_CORE_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/src/common/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/model/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/solver/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/ocp/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/mpc/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/control/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/estimation/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/runner/*.cpp)
# The closed-loop runner steps the MuJoCo simulator: it belongs to the sim-side library.
set(LEGGED_NMPC_CLOSED_LOOP_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/src/runner/closed_loop.cpp)
list(REMOVE_ITEM LEGGED_NMPC_CORE_SOURCES ${LEGGED_NMPC_CLOSED_LOOP_SOURCES})
add_library(legged_nmpc_core STATIC ${LEGGED_NMPC_CORE_SOURCES})
add_library(legged_nmpc::core ALIAS legged_nmpc_core)
set_target_properties(legged_nmpc_core PROPERTIES EXPORT_NAME core OUTPUT_NAME legged_nmpc_core)
target_include_directories(legged_nmpc_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(legged_nmpc_core SYSTEM PRIVATE ${urdfdom_INCLUDE_DIRS})
target_link_libraries(legged_nmpc_core
  PUBLIC Eigen3::Eigen Threads::Threads yaml-cpp
  PRIVATE ${urdfdom_LIBRARIES})
target_compile_definitions(legged_nmpc_core PUBLIC EIGEN_MPL2_ONLY)
# Every TU of the core parses Eigen and the standard library: parse them once (a precompiled
# header, PRIVATE: consumers and the installed headers are unaffected).
set(LEGGED_NMPC_PCH_HEADERS <Eigen/Core> <Eigen/Geometry> <algorithm> <array> <cmath> <memory>
  <string> <vector>)
target_precompile_headers(legged_nmpc_core PRIVATE ${LEGGED_NMPC_PCH_HEADERS})
if(LEGGED_NMPC_NATIVE)
  # AVX-512 off even where the CPU has it: with 512-bit packets Eigen's small fixed-size model
  # code and the 24-wide QP blocks run no faster, and GCC 12 warns a lot. AVX2 + FMA is what the
  # kernels need. PUBLIC: a consumer must compile Eigen with the same vector width (see
  # cmake/legged_nmpcConfig.cmake.in, legged_nmpc_NATIVE).
  target_compile_options(legged_nmpc_core PUBLIC -march=native -mno-avx512f)
endif()

# The MuJoCo wrapper lives in its own library so that the core stays MuJoCo-free.
file(GLOB_RECURSE LEGGED_NMPC_SIM_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/src/sim/*.cpp)
set(LEGGED_NMPC_HAVE_SIM OFF)
if(mujoco_FOUND AND LEGGED_NMPC_SIM_SOURCES)
  set(LEGGED_NMPC_HAVE_SIM ON)
  add_library(legged_nmpc_sim STATIC ${LEGGED_NMPC_SIM_SOURCES}
    ${LEGGED_NMPC_CLOSED_LOOP_SOURCES})
  add_library(legged_nmpc::sim ALIAS legged_nmpc_sim)
  set_target_properties(legged_nmpc_sim PROPERTIES EXPORT_NAME sim OUTPUT_NAME legged_nmpc_sim)
  target_link_libraries(legged_nmpc_sim PUBLIC legged_nmpc_core mujoco::mujoco)
  target_precompile_headers(legged_nmpc_sim REUSE_FROM legged_nmpc_core)
endif()

# ---------------------------------------------------------------------------------------------
# Command-line tools: src/apps/<name>.cpp -> legged_nmpc_<name>
file(GLOB LEGGED_NMPC_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/apps/*.cpp)
# legged_nmpc_record (scripts/record.sh) renders offscreen: it needs MuJoCo and a GLFW window
# for the OpenGL context (libglfw3-dev); without them the other tools still build.
find_package(glfw3 3.3 QUIET)
if(LEGGED_NMPC_HAVE_SIM AND TARGET glfw)
  set(LEGGED_NMPC_HAVE_RECORD ON)
else()
  set(LEGGED_NMPC_HAVE_RECORD OFF)
  list(FILTER LEGGED_NMPC_APP_SOURCES EXCLUDE REGEX "/record\\.cpp$")
  message(STATUS "legged_nmpc_record not built: it needs MuJoCo and GLFW (libglfw3-dev)")
endif()
if(NOT LEGGED_NMPC_HAVE_SIM)
  # The scenario runner (legged_nmpc_run) steps the closed loop in MuJoCo.
  list(FILTER LEGGED_NMPC_APP_SOURCES EXCLUDE REGEX "/run\\.cpp$")
  message(STATUS "legged_nmpc_run not built: it needs MuJoCo")
endif()
set(LEGGED_NMPC_APPS)
foreach(_src ${LEGGED_NMPC_APP_SOURCES})
  get_filename_component(_name ${_src} NAME_WE)
  set(_target legged_nmpc_${_name})
  add_executable(${_target} ${_src})
  target_link_libraries(${_target} PRIVATE legged_nmpc_core yaml-cpp)
  if(LEGGED_NMPC_HAVE_SIM)
    target_link_libraries(${_target} PRIVATE legged_nmpc_sim)
  endif()
  target_compile_definitions(${_target} PRIVATE
    LEGGED_NMPC_SHARE_DIR="${LEGGED_NMPC_SHARE_DIR}"
    LEGGED_NMPC_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  list(APPEND LEGGED_NMPC_APPS ${_target})
endforeach()
if(LEGGED_NMPC_HAVE_RECORD)
  target_link_libraries(legged_nmpc_record PRIVATE glfw)
  # The live viewer (legged_nmpc_run --viewer, include/legged_nmpc/sim/viewer.h) needs the same
  # GLFW window: its own library, so that legged_nmpc_sim stays free of GLFW.
  add_library(legged_nmpc_viewer STATIC ${CMAKE_CURRENT_SOURCE_DIR}/src/viewer/viewer.cpp)
  target_link_libraries(legged_nmpc_viewer PUBLIC legged_nmpc_sim PRIVATE glfw)
  target_link_libraries(legged_nmpc_run PRIVATE legged_nmpc_viewer)
  target_compile_definitions(legged_nmpc_run PRIVATE LEGGED_NMPC_HAVE_VIEWER=1)
endif()

# ---------------------------------------------------------------------------------------------
# ROS nodes: nodes/<name>.cpp -> <name> (rosrun legged_nmpc <name>)
if(LEGGED_NMPC_WITH_ROS)
  file(GLOB LEGGED_NMPC_NODE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/nodes/*.cpp)
  foreach(_src ${LEGGED_NMPC_NODE_SOURCES})
    get_filename_component(_name ${_src} NAME_WE)
    add_executable(${_name} ${_src})
    target_include_directories(${_name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/nodes)
    target_include_directories(${_name} SYSTEM PRIVATE ${LEGGED_NMPC_ROS_INCLUDE_DIRS})
    target_link_libraries(${_name} PRIVATE legged_nmpc_core ${catkin_LIBRARIES})
    add_dependencies(${_name} ${PROJECT_NAME}_generate_messages_cpp)
    if(LEGGED_NMPC_HAVE_SIM)
      target_link_libraries(${_name} PRIVATE legged_nmpc_sim)
    endif()
    target_compile_definitions(${_name} PRIVATE
      LEGGED_NMPC_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
    install(TARGETS ${_name} RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
  endforeach()
  install(DIRECTORY msg srv DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

  # ROS-only tests (test/ros/): gtests of the ROS glue (*_gtest.cpp, plain ctest), and rostests
  # (*.test) whose test nodes are test/ros/*_rostest.cpp (gtest + roscpp, own main).
  if(LEGGED_NMPC_BUILD_TESTS AND CATKIN_ENABLE_TESTING)
    find_package(rostest REQUIRED)
    file(GLOB LEGGED_NMPC_ROS_GTESTS CONFIGURE_DEPENDS
      ${CMAKE_CURRENT_SOURCE_DIR}/test/ros/*_gtest.cpp)
    file(GLOB LEGGED_NMPC_ROS_TEST_NODES CONFIGURE_DEPENDS
      ${CMAKE_CURRENT_SOURCE_DIR}/test/ros/*_rostest.cpp)
    foreach(_src ${LEGGED_NMPC_ROS_GTESTS} ${LEGGED_NMPC_ROS_TEST_NODES})
      get_filename_component(_name ${_src} NAME_WE)
      set(_target test_ros_${_name})
      add_executable(${_target} ${_src})
      target_include_directories(${_target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/nodes
        ${CMAKE_CURRENT_SOURCE_DIR}/test)
      target_include_directories(${_target} SYSTEM PRIVATE ${LEGGED_NMPC_ROS_INCLUDE_DIRS})
      target_link_libraries(${_target} PRIVATE legged_nmpc_core ${catkin_LIBRARIES})
      add_dependencies(${_target} ${PROJECT_NAME}_generate_messages_cpp)
      target_compile_definitions(${_target} PRIVATE
        LEGGED_NMPC_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
      if(_name MATCHES "_gtest$")
        target_link_libraries(${_target} PRIVATE GTest::gtest_main)
        add_test(NAME ros/${_name} COMMAND ${_target}
          WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
      else()
        target_link_libraries(${_target} PRIVATE GTest::gtest)
      endif()
    endforeach()
    file(GLOB LEGGED_NMPC_ROSTESTS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} CONFIGURE_DEPENDS
      ${CMAKE_CURRENT_SOURCE_DIR}/test/ros/*.test)
    foreach(_test ${LEGGED_NMPC_ROSTESTS})
      set(_deps)
      foreach(_src ${LEGGED_NMPC_NODE_SOURCES} ${LEGGED_NMPC_ROS_TEST_NODES})
        get_filename_component(_name ${_src} NAME_WE)
        if(_src MATCHES "_rostest.cpp$")
          list(APPEND _deps test_ros_${_name})
        else()
          list(APPEND _deps ${_name})
        endif()
      endforeach()
      add_rostest(${_test} DEPENDENCIES ${_deps})
    endforeach()
  endif()
endif()

# ---------------------------------------------------------------------------------------------
# Install + package config (find_package(legged_nmpc) -> legged_nmpc::core [, legged_nmpc::sim])
install(DIRECTORY include/legged_nmpc DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS legged_nmpc_core EXPORT legged_nmpcCoreTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(EXPORT legged_nmpcCoreTargets NAMESPACE legged_nmpc::
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/legged_nmpc)
if(LEGGED_NMPC_HAVE_SIM)
  install(TARGETS legged_nmpc_sim EXPORT legged_nmpcSimTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(EXPORT legged_nmpcSimTargets NAMESPACE legged_nmpc::
    DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/legged_nmpc)
endif()
if(LEGGED_NMPC_APPS)
  install(TARGETS ${LEGGED_NMPC_APPS} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
foreach(_data_dir urdf config launch)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${_data_dir})
    install(DIRECTORY ${_data_dir} DESTINATION ${CMAKE_INSTALL_DATADIR}/legged_nmpc)
  endif()
endforeach()
set(LEGGED_NMPC_SHARE_DIR_REL ${CMAKE_INSTALL_DATADIR}/legged_nmpc)
configure_package_config_file(cmake/legged_nmpcConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/legged_nmpcConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/legged_nmpc
  PATH_VARS LEGGED_NMPC_SHARE_DIR_REL)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/legged_nmpcConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/legged_nmpcConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/legged_nmpcConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/legged_nmpc)

# ---------------------------------------------------------------------------------------------
# Test and benchmark support (test/support/): random LQ problems, the automatic-differentiation
# reference of the dynamics, the SuiteSparse KKT reference of the QP. Oracles for the suites,
# not part of the installed library: SuiteSparse is a test dependency only.
if(LEGGED_NMPC_BUILD_TESTS OR LEGGED_NMPC_BUILD_BENCHMARKS)
  file(GLOB LEGGED_NMPC_TESTING_SOURCES CONFIGURE_DEPENDS
    ${CMAKE_CURRENT_SOURCE_DIR}/test/support/src/*.cpp)
  add_library(legged_nmpc_testing STATIC ${LEGGED_NMPC_TESTING_SOURCES})
  target_include_directories(legged_nmpc_testing PUBLIC
    ${CMAKE_CURRENT_SOURCE_DIR}/test/support/include)
  target_include_directories(legged_nmpc_testing SYSTEM PRIVATE ${SUITESPARSE_INCLUDE_DIR})
  target_link_libraries(legged_nmpc_testing PUBLIC legged_nmpc_core
    PRIVATE ${SUITESPARSE_LIBRARIES})
endif()

# ---------------------------------------------------------------------------------------------
# Tests: test/<area>/<name>_test.cpp -> one gtest executable each, cases registered with ctest.
if(LEGGED_NMPC_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  file(GLOB_RECURSE LEGGED_NMPC_TEST_SOURCES CONFIGURE_DEPENDS
    ${CMAKE_CURRENT_SOURCE_DIR}/test/*_test.cpp)
  list(FILTER LEGGED_NMPC_TEST_SOURCES EXCLUDE REGEX "/test/support/")
  list(FILTER LEGGED_NMPC_TEST_SOURCES EXCLUDE REGEX "/test/consumer/")
  list(FILTER LEGGED_NMPC_TEST_SOURCES EXCLUDE REGEX "/test/ros/")
  foreach(_src ${LEGGED_NMPC_TEST_SOURCES})
    # test/ocp/gait/gait_test.cpp -> target test_ocp_gait_gait_test, ctest names ocp/gait/...
    get_filename_component(_name ${_src} NAME_WE)
    get_filename_component(_dir ${_src} DIRECTORY)
    file(RELATIVE_PATH _area ${CMAKE_CURRENT_SOURCE_DIR}/test ${_dir})
    string(REPLACE "/" "_" _area_id ${_area})
    set(_target test_${_area_id}_${_name})
    add_executable(${_target} ${_src})
    target_include_directories(${_target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/test
      ${urdfdom_INCLUDE_DIRS})
    target_link_libraries(${_target} PRIVATE legged_nmpc_testing legged_nmpc_sim
      GTest::gtest_main ${urdfdom_LIBRARIES} yaml-cpp)
    target_compile_definitions(${_target} PRIVATE
      LEGGED_NMPC_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
      LEGGED_NMPC_BINARY_DIR="${CMAKE_CURRENT_BINARY_DIR}")
    gtest_discover_tests(${_target} TEST_PREFIX "${_area}/" DISCOVERY_MODE PRE_TEST
      WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR} PROPERTIES TIMEOUT 600)
    # One precompiled header (Eigen, gtest, yaml-cpp, the standard library) shared by every
    # suite with the same flags: each of the ~75 test TUs would otherwise parse them again. The
    # viewer test has its own definitions, so it compiles without.
    if(NOT _name STREQUAL "viewer_test")
      if(NOT _legged_nmpc_test_pch_host)
        target_precompile_headers(${_target} PRIVATE ${LEGGED_NMPC_PCH_HEADERS}
          <gtest/gtest.h> <yaml-cpp/yaml.h> <functional> <random>)
        set(_legged_nmpc_test_pch_host ${_target})
      else()
        target_precompile_headers(${_target} REUSE_FROM ${_legged_nmpc_test_pch_host})
      endif()
    endif()
  endforeach()

  # The viewer test (test/apps/viewer_test.cpp) runs legged_nmpc_run --viewer under xvfb-run.
  if(TARGET test_apps_viewer_test)
    add_dependencies(test_apps_viewer_test legged_nmpc_run)
    # The tool's own path: under catkin/colcon executables go to devel/lib/<package>/, not to
    # the build directory.
    target_compile_definitions(test_apps_viewer_test PRIVATE
      LEGGED_NMPC_RUN_TOOL="$<TARGET_FILE:legged_nmpc_run>")
    if(LEGGED_NMPC_HAVE_RECORD)
      target_compile_definitions(test_apps_viewer_test PRIVATE LEGGED_NMPC_HAVE_VIEWER=1)
    endif()
  endif()

  # A downstream project that only does find_package(legged_nmpc): install this build into a
  # private prefix, configure test/consumer against it, build and run it.
  add_test(NAME consumer/find_package_and_link
    COMMAND ${CMAKE_COMMAND}
      -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}
      -DBINARY_DIR=${CMAKE_CURRENT_BINARY_DIR}
      -DCMAKE_COMMAND=${CMAKE_COMMAND}
      -DBUILD_TYPE=${CMAKE_BUILD_TYPE}
      -P ${CMAKE_CURRENT_SOURCE_DIR}/test/consumer/run_consumer_test.cmake)
  set_tests_properties(consumer/find_package_and_link PROPERTIES TIMEOUT 600 RUN_SERIAL ON)
endif()

# ---------------------------------------------------------------------------------------------
# Benchmarks: every bench/*.cpp goes into one Google Benchmark binary (scripts/bench.sh).
if(LEGGED_NMPC_BUILD_BENCHMARKS)
  find_package(benchmark QUIET)
  file(GLOB LEGGED_NMPC_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*.cpp)
  if(benchmark_FOUND AND LEGGED_NMPC_BENCH_SOURCES)
    add_executable(legged_nmpc_bench ${LEGGED_NMPC_BENCH_SOURCES})
    target_include_directories(legged_nmpc_bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/bench
      ${urdfdom_INCLUDE_DIRS})
    target_link_libraries(legged_nmpc_bench PRIVATE legged_nmpc_testing
      benchmark::benchmark_main ${urdfdom_LIBRARIES} yaml-cpp)
    if(LEGGED_NMPC_HAVE_SIM)
      target_link_libraries(legged_nmpc_bench PRIVATE legged_nmpc_sim)
    endif()
    target_compile_definitions(legged_nmpc_bench PRIVATE
      LEGGED_NMPC_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
    target_precompile_headers(legged_nmpc_bench PRIVATE ${LEGGED_NMPC_PCH_HEADERS}
      <benchmark/benchmark.h>)
  endif()
endif()
