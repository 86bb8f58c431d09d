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
  # A material file, inline JSON, and a file with a typo in a key (refused, naming the key).
  add_test(NAME example_material_point_file
           COMMAND material_point --material ${PROJECT_SOURCE_DIR}/materials/b4c-jh2.json
                   --strain-max 0.05 --steps 100 --out ${CMAKE_CURRENT_BINARY_DIR}/file)
  add_test(NAME example_material_point_inline
           COMMAND material_point --material
                   "{\"format\": \"shatter-material\", \"version\": 1, \"name\": \"al\", \"model\": \"VON_MISES\", \"strength\": {\"G\": 26e9, \"SIGY\": 3e8}, \"eos\": {\"type\": \"LINEAR\", \"RO\": 2700, \"K\": 70e9}}"
                   --path shear --strain-max 0.05 --steps 100 --out ${CMAKE_CURRENT_BINARY_DIR}/inline)
  add_test(NAME example_material_point_bad_key
           COMMAND material_point --material
                   "{\"format\": \"shatter-material\", \"version\": 1, \"name\": \"al\", \"model\": \"VON_MISES\", \"strength\": {\"G\": 26e9, \"SIGYY\": 3e8}, \"eos\": {\"type\": \"LINEAR\", \"RO\": 2700, \"K\": 70e9}}"
                   --out ${CMAKE_CURRENT_BINARY_DIR}/bad_key)
  set_tests_properties(example_material_point_bad_key PROPERTIES PASS_REGULAR_EXPRESSION
                       "inline material: strength.SIGYY \\(= 300000000.0\\) is not a key")
  set_tests_properties(example_material_point_list example_material_point_run
                       example_material_point_bad_value example_material_point_file
                       example_material_point_inline example_material_point_bad_key
                       PROPERTIES LABELS example)
endif()
# The output folder's run.json read back.
shatter_output_test(material_point record ARGS --preset sic-jh1 --strain-max 0.05 --steps 100)
