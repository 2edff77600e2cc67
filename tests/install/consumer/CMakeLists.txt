# A downstream project that links the installed package, as a user would.
cmake_minimum_required(VERSION 3.16)
project(rearrange_consumer LANGUAGES CXX)
find_package(rearrange REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE rearrange::rearrange)
