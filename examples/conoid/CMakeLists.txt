# SPDX-License-Identifier: MIT
add_executable(conoid main.cpp)
target_link_libraries(conoid PRIVATE shatter::cases shatter_build_info CLI11::CLI11)
# A short coarse run of both backings (a fraction of a second) and the run.json and VTK frames of
# each backing's folder read back.
shatter_output_test(conoid short ARGS --spacing 1e-3 --end-time 1e-6 FOLDERS thick thin)
