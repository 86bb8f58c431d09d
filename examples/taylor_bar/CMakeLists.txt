# SPDX-License-Identifier: MIT
add_executable(taylor_bar main.cpp)
target_link_libraries(taylor_bar PRIVATE shatter::cases CLI11::CLI11)
