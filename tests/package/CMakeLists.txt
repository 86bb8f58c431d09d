# SPDX-License-Identifier: MIT
# Package tests (label "package"): the downstream project in consumer/ is configured, built and
# run the two ways a user takes shatter in, and a version it does not provide must be refused.
#   package_install               cmake --install of this build into prefix/ under the build dir
#   package_find_package          consumer: find_package(shatter 0.1 REQUIRED) from that prefix
#   package_wrong_version         consumer: find_package(shatter 0.2) must be refused (version file)
#   package_add_subdirectory      consumer: add_subdirectory(<shatter source> shatter)
#   package_readme_example        the README's code block is consumer/main.cpp, verbatim

# version.hpp says it is kept in step with the CMake project version: hold it to that.
file(READ ${PROJECT_SOURCE_DIR}/include/shatter/version.hpp version_hpp)
foreach(part major minor patch)
  string(TOUPPER ${part} PART)
  string(REGEX MATCH "version_${part} = ([0-9]+)" _ "${version_hpp}")
  if(NOT "${CMAKE_MATCH_1}" STREQUAL "${PROJECT_VERSION_${PART}}")
    message(FATAL_ERROR "include/shatter/version.hpp: version_${part} = '${CMAKE_MATCH_1}', but "
                        "the CMake project version is ${PROJECT_VERSION}")
  endif()
endforeach()

set(prefix ${CMAKE_CURRENT_BINARY_DIR}/prefix)

add_test(NAME package_install
         COMMAND ${CMAKE_COMMAND} --install ${PROJECT_BINARY_DIR} --prefix ${prefix})
set_tests_properties(package_install PROPERTIES FIXTURES_SETUP shatter_prefix)

foreach(mode find_package wrong_version add_subdirectory)
  add_test(NAME package_${mode}
           COMMAND ${CMAKE_COMMAND} -DMODE=${mode}
                   -DCONSUMER=${CMAKE_CURRENT_SOURCE_DIR}/consumer
                   -DBIN=${CMAKE_CURRENT_BINARY_DIR}/consumer_${mode}
                   -DPREFIX=${prefix} -DSOURCE=${PROJECT_SOURCE_DIR}
                   "-DGENERATOR=${CMAKE_GENERATOR}" -DCXX=${CMAKE_CXX_COMPILER}
                   "-DLAUNCHER=${SHATTER_CCACHE}"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/run_consumer.cmake)
endforeach()
set_tests_properties(package_find_package package_wrong_version
                     PROPERTIES FIXTURES_REQUIRED shatter_prefix)

add_test(NAME package_readme_example
         COMMAND ${CMAKE_COMMAND} -DREADME=${PROJECT_SOURCE_DIR}/README.md
                 -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}/consumer/main.cpp
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_readme_example.cmake)

set_tests_properties(package_install package_find_package package_wrong_version
                     package_add_subdirectory package_readme_example PROPERTIES LABELS package)
