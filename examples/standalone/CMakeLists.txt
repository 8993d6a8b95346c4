# An outside application using the installed flexgait package.
cmake_minimum_required(VERSION 3.20)
project(flexgait_example LANGUAGES C CXX)
find_package(flexgait 0.1 REQUIRED)
add_executable(flexgait_example main.cpp)
target_link_libraries(flexgait_example PRIVATE flexgait::flexgait)
