# SPDX-License-Identifier: MIT
# Every bench/<name>.cpp is one benchmark program. Each also runs once at tiny size as a CTest
# smoke test (label "bench"); no test asserts on time.
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src IN LISTS bench_sources)
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE shatter::cases CLI11::CLI11)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  if(SHATTER_BUILD_TESTS)
    add_test(NAME bench_smoke_${name} COMMAND ${name} --smoke)
    set_tests_properties(bench_smoke_${name} PROPERTIES LABELS bench)
  endif()
endforeach()
