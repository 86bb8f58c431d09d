# SPDX-License-Identifier: MIT
add_executable(taylor_bar main.cpp)
target_link_libraries(taylor_bar PRIVATE shatter::cases shatter_build_info CLI11::CLI11)
# A short coarse run (a fraction of a second): run.json and the VTK frames read back, the last
# frame's plastic strain against particles_end.csv.
shatter_output_test(taylor_bar short ARGS --spacing 1e-3 --end-time 2e-6
                    CHECK_ARGS --final-plastic-strain @OUT@)
