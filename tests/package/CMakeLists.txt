# A downstream project of the installed package (docs/install.md): what a user's own tool writes.
cmake_minimum_required(VERSION 3.25)
project(wheelset_downstream LANGUAGES CXX)
find_package(wheelset 0.1 CONFIG REQUIRED)
add_executable(downstream main.cpp)
target_link_libraries(downstream PRIVATE wheelset::wheelset)
