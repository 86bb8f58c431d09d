# SPDX-License-Identifier: MIT
# cmake -DPROGRAM=<case program> -DSCENE=<shipped scene> -DOUT=<file> -P compare_dump.cmake:
# fails unless `PROGRAM --dump-defaults` prints SCENE byte for byte.
execute_process(COMMAND ${PROGRAM} --dump-defaults OUTPUT_FILE ${OUT} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${PROGRAM} --dump-defaults exited ${rc}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${OUT} ${SCENE} RESULT_VARIABLE diff)
if(NOT diff EQUAL 0)
  get_filename_component(name ${PROGRAM} NAME)
  message(FATAL_ERROR "${SCENE} is not what `${name} --dump-defaults` prints now (${OUT}): "
                      "regenerate it with `${name} --dump-defaults > ${SCENE}` and review the diff")
endif()
message(STATUS "${SCENE} is the program's --dump-defaults")
