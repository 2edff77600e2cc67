# A downstream project that links the installed package, as a user would. REARRANGE_VERSION, if
# set, is the version asked of find_package (the test asks for this version and for the next
# minor one, which a 0.x package must refuse).
cmake_minimum_required(VERSION 3.16)
project(rearrange_consumer LANGUAGES CXX)
set(REARRANGE_VERSION "" CACHE STRING "version asked of find_package(rearrange)")
find_package(rearrange ${REARRANGE_VERSION} REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE rearrange::rearrange)
