# SPDX-License-Identifier: MIT
add_executable(material_point main.cpp)
target_link_libraries(material_point PRIVATE shatter::cases shatter_build_info CLI11::CLI11)
if(SHATTER_BUILD_TESTS)
  add_test(NAME example_material_point_list COMMAND material_point --preset list)
  add_test(NAME example_material_point_run
           COMMAND material_point --preset sic-jh1 --path uniaxial-strain --strain-max 0.05
                   --unload --strain-rate 1e3 --steps 200 --out ${CMAKE_CURRENT_BINARY_DIR}/out)
  add_test(NAME example_material_point_bad_value
           COMMAND material_point --preset sic-jh1 --path uniaxial-strain --strain-max -1
                   --strain-rate 1e3 --steps 200 --out ${CMAKE_CURRENT_BINARY_DIR}/bad)
  set_tests_properties(example_material_point_bad_value PROPERTIES WILL_FAIL TRUE)
  set_tests_properties(example_material_point_list example_material_point_run
                       example_material_point_bad_value PROPERTIES LABELS example)
endif()
# The output folder's run.json read back.
shatter_output_test(material_point record ARGS --preset sic-jh1 --strain-max 0.05 --steps 100)
