# SPDX-License-Identifier: MIT
add_executable(deep_target main.cpp)
target_link_libraries(deep_target PRIVATE shatter::cases shatter_build_info CLI11::CLI11)
# A short coarse run (under a second) and its run.json and VTK frames read back.
shatter_output_test(deep_target short ARGS --spacing 1e-3 --end-time 1e-6)
