# SPDX-License-Identifier: MIT
# One test binary per module: tests/<module>/test_<module>.cpp (one translation unit each, to
# keep template-heavy build time sane on 2 cores). New modules need no edit here.
find_package(Catch2 2.13 REQUIRED)
include(Catch)

add_library(shatter_test_main STATIC support/main.cpp)
target_link_libraries(shatter_test_main PUBLIC Catch2::Catch2 shatter::cases)
target_include_directories(shatter_test_main PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)

file(GLOB shatter_module_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/test_*.cpp)
# Modules left out of this build (-DSHATTER_SKIP_TEST_MODULES="stress;taylor"): CI's sanitizer
# build (scripts/sanitize.sh) leaves out the modules whose every test, or all but a few checks
# whose code runs elsewhere there, is a long physics run it does not run.
set(SHATTER_SKIP_TEST_MODULES "" CACHE STRING "Test modules (folder names under tests/) not built")
foreach(m IN LISTS SHATTER_SKIP_TEST_MODULES)
  set(src ${CMAKE_CURRENT_SOURCE_DIR}/${m}/test_${m}.cpp)
  if(NOT src IN_LIST shatter_module_tests)
    message(FATAL_ERROR "SHATTER_SKIP_TEST_MODULES: no test module '${m}' (tests/${m}/test_${m}.cpp)")
  endif()
  list(REMOVE_ITEM shatter_module_tests ${src})
endforeach()
# The slowest modules to compile first (the Makefile generator starts targets in the order they
# are added): in alphabetical order test_solver, test_sph and test_verification, three of the
# four slowest, came last and were compiled on one core while the other waited. Measured in the
# sanitizer build (scripts/sanitize.sh, -Og, CPU seconds, 2026-12-25, beside another build): sph
# 142, verification 91, solver 89, impact 79, observe 65, checkpoint 64, scene 55, bond 45,
# taylor 42, stress 42; Release in nearly the same order (bench/README.md, "Compile time per
# translation unit"). The rest follow alphabetically; a module missing from this list is simply
# compiled later.
set(shatter_slow_modules sph verification solver impact observe checkpoint scene bond taylor
                         stress)
set(first "")
foreach(m IN LISTS shatter_slow_modules)
  set(src ${CMAKE_CURRENT_SOURCE_DIR}/${m}/test_${m}.cpp)
  if(src IN_LIST shatter_module_tests)
    list(APPEND first ${src})
    list(REMOVE_ITEM shatter_module_tests ${src})
  endif()
endforeach()
list(PREPEND shatter_module_tests ${first})
# A ';' in a test name is a list separator to CMake: catch_discover_tests splits the name into
# two CTest tests whose filters match nothing, and they "pass" without running a check.
foreach(src IN LISTS shatter_module_tests)
  file(READ ${src} text)
  string(REGEX MATCH "TEST_CASE\\([ \t\r\n]*\"[^\"]*;[^\"]*\"" bad "${text}")
  if(bad)
    message(FATAL_ERROR "${src}: a test name with ';' (CTest would split it and run nothing): "
                        "${bad}")
  endif()
endforeach()
foreach(src IN LISTS shatter_module_tests)
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE shatter_test_main)
  # Label each test by its folder so tiers can be run alone (ctest -L verification).
  get_filename_component(dir ${src} DIRECTORY)
  get_filename_component(label ${dir} NAME)
  catch_discover_tests(${name} PROPERTIES LABELS ${label})
endforeach()

# The material-file test reads the shipped materials/*.json.
if(TARGET test_materialfile)
  target_compile_definitions(test_materialfile PRIVATE SHATTER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

# Every public header compiles on its own.
file(GLOB_RECURSE shatter_public_headers CONFIGURE_DEPENDS
     RELATIVE ${PROJECT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR}/include/shatter/*.hpp)
# The MPI policy's header needs <mpi.h>: checked only in an MPI build.
if(NOT SHATTER_MPI)
  list(REMOVE_ITEM shatter_public_headers shatter/solver/mpi.hpp)
endif()
set(header_sources "")
foreach(h IN LISTS shatter_public_headers)
  string(MAKE_C_IDENTIFIER ${h} id)
  set(f ${CMAKE_CURRENT_BINARY_DIR}/headers/${id}.cpp)
  file(WRITE ${f}.in "#include <${h}>\n#include <${h}>\n")
  configure_file(${f}.in ${f} COPYONLY)
  list(APPEND header_sources ${f})
endforeach()
add_library(shatter_header_check OBJECT EXCLUDE_FROM_ALL ${header_sources})
target_link_libraries(shatter_header_check PRIVATE shatter_dev)
if(SHATTER_MPI)
  target_link_libraries(shatter_header_check PRIVATE shatter::mpi)
endif()
# -O0: what is checked is that each header parses and compiles alone, which optimisation does
# not change; it saves a tenth of the check's time (parsing Eigen dominates).
target_compile_options(shatter_header_check PRIVATE -Werror -O0)
add_test(NAME headers_self_contained
         COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target shatter_header_check)
# COST: started first. Built cold it compiles its units on one core for minutes (201 s of a
# 324 s ctest in a clean clone, 2026-12-25), and started late, as its number puts it, the suite
# ended on it alone.
set_tests_properties(headers_self_contained PROPERTIES LABELS compile_only COST 200)

# The mutation harness's CI subset (tests/mutants/run.py --subset ci: four mutants, each must be
# caught). It builds its own scratch copy of the repository (a few minutes on 2 cores), so it is
# opt-in: configure with -DSHATTER_MUTANT_TESTS=ON and run ctest -L mutants.
option(SHATTER_MUTANT_TESTS "Add the mutation harness's CI subset as a CTest test (label mutants)"
       OFF)
if(SHATTER_MUTANT_TESTS)
  add_test(NAME mutants_ci COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/mutants/run.py
                                   --subset ci)
  set_tests_properties(mutants_ci PROPERTIES LABELS mutants TIMEOUT 1200)
endif()

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/compile_only/CMakeLists.txt)
  add_subdirectory(compile_only)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/package/CMakeLists.txt)
  add_subdirectory(package)
endif()

# The MPI policy against one process, under mpirun (-DSHATTER_MPI=ON): 2 ranks, and 3, whose
# bisection is uneven. --oversubscribe: more ranks than cores is allowed (CI has 2).
if(SHATTER_MPI)
  add_executable(mpi_flyer_plate mpi/mpi_flyer_plate.cpp)
  target_link_libraries(mpi_flyer_plate PRIVATE Catch2::Catch2 shatter::cases shatter::mpi)
  foreach(np 1 2 3)
    add_test(NAME mpi_flyer_plate_np${np}
             COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${np} --oversubscribe
                     ${MPIEXEC_PREFLAGS} $<TARGET_FILE:mpi_flyer_plate> ${MPIEXEC_POSTFLAGS})
    set_tests_properties(mpi_flyer_plate_np${np} PROPERTIES LABELS mpi
                         ENVIRONMENT
                         "OMP_NUM_THREADS=1;OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
  endforeach()
endif()
