# SPDX-License-Identifier: MIT
# Compile-only tier.
#  - pass_*.cpp: must compile (concept satisfied, empty-policy sizes checked by static_assert);
#    built as one object library by the test "compile_only_pass".
#  - fail_*.cpp: must NOT compile (a type that does not model a concept, misuse of an API);
#    each is a test that runs the compiler and expects it to fail, plus its positive control.
file(GLOB pass_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/pass_*.cpp)
if(pass_sources)
  add_library(shatter_compile_pass OBJECT EXCLUDE_FROM_ALL ${pass_sources})
  target_link_libraries(shatter_compile_pass PRIVATE shatter_dev)
  add_test(NAME compile_only_pass
           COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target shatter_compile_pass)
  set_tests_properties(compile_only_pass PROPERTIES LABELS compile_only)
endif()

get_target_property(eigen_inc Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
file(GLOB fail_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fail_*.cpp)
# Each fail_ file is also compiled with SHATTER_COMPILE_CONTROL defined, which switches its
# offending line off: that positive control must compile, so the failure can only come from the
# stated reason (Eigen's failtest/ idea).
foreach(src IN LISTS fail_sources)
  get_filename_component(name ${src} NAME_WE)
  set(cmd ${CMAKE_CXX_COMPILER} -std=c++20 -fsyntax-only -I${PROJECT_SOURCE_DIR}/include
          -I${eigen_inc} ${src})
  add_test(NAME compile_only_${name} COMMAND ${cmd})
  set_tests_properties(compile_only_${name} PROPERTIES WILL_FAIL TRUE LABELS compile_only)
  add_test(NAME compile_only_${name}_control COMMAND ${cmd} -DSHATTER_COMPILE_CONTROL)
  set_tests_properties(compile_only_${name}_control PROPERTIES LABELS compile_only)
endforeach()
