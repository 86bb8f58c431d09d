# SPDX-License-Identifier: MIT
add_executable(deep_target main.cpp)
target_link_libraries(deep_target PRIVATE shatter::cases CLI11::CLI11)
