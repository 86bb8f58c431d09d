# SPDX-License-Identifier: MIT
add_executable(flyer_plate main.cpp)
target_link_libraries(flyer_plate PRIVATE shatter::cases CLI11::CLI11)
