# SPDX-License-Identifier: MIT
# shatter_run SCENE.json: runs a scene file with the example program of its case (the programs
# are found beside it or in this build tree's sibling folders).
add_executable(shatter_run main.cpp)
target_link_libraries(shatter_run PRIVATE shatter::cases)
if(NOT SHATTER_BUILD_TESTS)
  return()
endif()

# Each shipped default scene (scenes/<case>.json) is its program's --dump-defaults, byte for
# byte (regenerate with `<case> --dump-defaults > scenes/<case>.json` after changing an option),
# and runs through shatter_run to the same outputs as the program itself, at a coarse spacing on
# one thread (tests/observe/scene_reproduces.py). Label example.
set(scenes ${PROJECT_SOURCE_DIR}/scenes)
set(out ${CMAKE_CURRENT_BINARY_DIR}/test_out)
set(coarse_flyer_plate --dim 1 --end-time 2e-6)
set(coarse_deep_target --spacing 1e-3 --end-time 1e-6)
set(coarse_conoid --spacing 1e-3 --end-time 1e-6)
set(coarse_taylor_bar --spacing 1e-3 --end-time 2e-6)
set(scene_tests "")
foreach(case flyer_plate deep_target conoid taylor_bar)
  add_test(NAME example_scene_current_${case}
           COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:${case}>
                   -DSCENE=${scenes}/${case}.json -DOUT=${out}/${case}_dump.json
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/compare_dump.cmake)
  add_test(NAME example_scene_reproduces_${case}
           COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/observe/scene_reproduces.py
                   --program $<TARGET_FILE:${case}> --runner $<TARGET_FILE:shatter_run>
                   --scene ${scenes}/${case}.json --out ${out}/${case} --
                   ${coarse_${case}} --threads 1)
  list(APPEND scene_tests example_scene_current_${case} example_scene_reproduces_${case})
endforeach()

# A scene that exists only as a file: B4C on 6061-T6 hit by copper, coarse and short; its outputs
# read back, and its summary names the scene's materials.
add_test(NAME example_scene_b4c
         COMMAND shatter_run ${scenes}/b4c_on_al6061_copper_rod.json --spacing 1e-3 --end-time 2e-6
                 --out ${out}/b4c)
add_test(NAME example_scene_b4c_outputs
         COMMAND /usr/bin/python3 -c "import json, sys
s = json.load(open('${out}/b4c/thick/summary.json'))
p = s['parameters']
assert (p['projectile_material'], p['tile_material'], p['backing_material']) == ('cu-ofhc-jc', 'b4c-jh2', 'al6061-jc'), p
assert abs(p['tile_thickness_m'] - 8e-3) < 1e-12 and abs(p['velocity_m_per_s'] - 600) < 1e-9, p
r = json.load(open('${out}/b4c/thick/run.json'))
assert r['scene_file'].endswith('b4c_on_al6061_copper_rod.json'), r['scene_file']
print('b4c scene ok')")
set_tests_properties(example_scene_b4c PROPERTIES FIXTURES_SETUP scene_b4c)
set_tests_properties(example_scene_b4c_outputs PROPERTIES FIXTURES_REQUIRED scene_b4c)
list(APPEND scene_tests example_scene_b4c example_scene_b4c_outputs)

# Errors: each names the file, the key and what was expected, before any work.
function(scene_error name pass)  # a function: a macro would strip the regex's escapes once more
  add_test(NAME example_scene_error_${name} COMMAND ${ARGN})
  set_tests_properties(example_scene_error_${name} PROPERTIES PASS_REGULAR_EXPRESSION "${pass}"
                       LABELS example TIMEOUT 60)
endfunction()
file(WRITE ${out}/typo.json
     "{ \"format\": \"shatter-scene\", \"version\": 1, \"case\": \"conoid\", \"options\": { \"velocty\": 700 } }")
file(WRITE ${out}/unknown_case.json
     "{ \"format\": \"shatter-scene\", \"version\": 1, \"case\": \"taylor\" }")
scene_error(typo "options.velocty: unknown option \\(did you mean \"velocity\"\\?\\)"
            shatter_run ${out}/typo.json)
scene_error(unknown_case "case: \"taylor\" is not a case; expected one of flyer_plate"
            shatter_run ${out}/unknown_case.json)
scene_error(missing "scene '${out}/none.json': cannot be read" shatter_run ${out}/none.json)
set_tests_properties(${scene_tests} PROPERTIES LABELS example TIMEOUT 120)
