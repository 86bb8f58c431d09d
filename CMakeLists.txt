# SPDX-License-Identifier: MIT
cmake_minimum_required(VERSION 3.25)
project(shatter VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Header-only pseudo-spring SPH for impact damage in brittle and layered armour")

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(fmt REQUIRED)

add_library(shatter INTERFACE)
add_library(shatter::shatter ALIAS shatter)
target_compile_features(shatter INTERFACE cxx_std_20)
target_include_directories(shatter INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(shatter INTERFACE Eigen3::Eigen fmt::fmt)

# Installation: headers, exported target, config and version files.
install(TARGETS shatter EXPORT shatterTargets)
install(DIRECTORY include/shatter DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
# The presets as material files (materials/README.md), for the examples' --material options.
install(DIRECTORY materials/ DESTINATION ${CMAKE_INSTALL_DATADIR}/shatter/materials
        FILES_MATCHING PATTERN "*.json" PATTERN "README.md")
install(EXPORT shatterTargets NAMESPACE shatter:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/shatter)
configure_package_config_file(cmake/shatterConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/shatterConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/shatter)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/shatterConfigVersion.cmake
  COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/shatterConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/shatterConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/shatter)

if(PROJECT_IS_TOP_LEVEL)
  option(SHATTER_BUILD_TESTS "Build the test suite" ON)
  option(SHATTER_BUILD_EXAMPLES "Build the example programs" ON)
  option(SHATTER_BUILD_BENCH "Build the benchmarks" ON)
  option(SHATTER_NATIVE "Build tests, examples and benchmarks for this machine's CPU (-march=native; the binaries may not run elsewhere)" OFF)
  if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
  endif()
  find_program(SHATTER_CCACHE ccache)
  if(SHATTER_CCACHE)
    # Paths under the source tree are hashed relative to it, so a clone in another folder (CI)
    # reuses the objects of this one. CCACHE_NOHASHDIR: ccache otherwise hashes the working
    # folder into every unit built with -g (the sanitizer build's -g1), so no clone reused
    # another's objects there (the clean-clone CI compiled that whole build anew each time,
    # 2026-12-25). The cost: such an object's debug information names the folder it was first
    # compiled in (its DW_AT_comp_dir); a sanitizer report still gives each frame's function and
    # its file and line relative to the build folder.
    set(CMAKE_CXX_COMPILER_LAUNCHER ${CMAKE_COMMAND} -E env CCACHE_BASEDIR=${PROJECT_SOURCE_DIR}
                                    CCACHE_NOHASHDIR=1 ${SHATTER_CCACHE})
  endif()
  find_package(OpenMP)
  # The MPI communication policy (include/shatter/solver/mpi.hpp): off by default, so the default
  # build and the header-only core need no MPI. On: target shatter::mpi (the headers and
  # MPI::MPI_CXX), the examples built on it, and the MPI tests run under mpirun.
  option(SHATTER_MPI "Build the examples and the MPI tests with the MPI communication policy" OFF)
  if(SHATTER_MPI)
    find_package(MPI 3.1 REQUIRED COMPONENTS CXX)
    add_library(shatter_mpi INTERFACE)
    add_library(shatter::mpi ALIAS shatter_mpi)
    target_link_libraries(shatter_mpi INTERFACE shatter::shatter MPI::MPI_CXX)
    target_compile_definitions(shatter_mpi INTERFACE SHATTER_WITH_MPI=1)
  endif()
  # Targets inside this project: warnings and OpenMP.
  add_library(shatter_dev INTERFACE)
  target_link_libraries(shatter_dev INTERFACE shatter::shatter)
  target_compile_options(shatter_dev INTERFACE -Wall -Wextra -Wpedantic)
  if(SHATTER_NATIVE)
    target_compile_options(shatter_dev INTERFACE -march=native)
  endif()
  if(OpenMP_CXX_FOUND)
    target_link_libraries(shatter_dev INTERFACE OpenMP::OpenMP_CXX)
  endif()
  # The test cases (examples/<case>/case.hpp: scene builder + case analysis) for the examples,
  # tests and benchmarks. Not installed: nothing about a particular case is library.
  add_library(shatter_cases INTERFACE)
  add_library(shatter::cases ALIAS shatter_cases)
  target_include_directories(shatter_cases INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/examples)
  target_link_libraries(shatter_cases INTERFACE shatter_dev)
  # Scene and material files (examples/common/scene_file.hpp, material_file.hpp) are JSON, read
  # with Debian's nlohmann-json3: a dependency of the examples' layer, never of the core headers.
  find_package(nlohmann_json 3.11 REQUIRED)
  target_link_libraries(shatter_cases INTERFACE nlohmann_json::nlohmann_json)
  if(SHATTER_BUILD_EXAMPLES OR SHATTER_BUILD_BENCH)
    find_package(CLI11 REQUIRED)
  endif()
  if(SHATTER_BUILD_TESTS)
    enable_testing()
  endif()
  if(SHATTER_BUILD_EXAMPLES)
    add_subdirectory(examples)
  endif()
  if(SHATTER_BUILD_BENCH)
    add_subdirectory(bench)
  endif()
  if(SHATTER_BUILD_TESTS)
    add_subdirectory(tests)
  endif()
  # What scripts/mpi-test.sh runs, as one target: `cmake --build --target a b c` builds its
  # targets one after the other (the Makefile generator's top level is not parallel), so five
  # one-file programs built on one core of two; one target builds them side by side.
  if(SHATTER_MPI AND SHATTER_BUILD_TESTS AND SHATTER_BUILD_EXAMPLES)
    add_custom_target(shatter_mpi_checks)
    add_dependencies(shatter_mpi_checks mpi_flyer_plate flyer_plate deep_target taylor_bar conoid)
  endif()
endif()
