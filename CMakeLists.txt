cmake_minimum_required(VERSION 3.16)
project(rearrange VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(REARRANGE_BUILD_TESTS "Build the test suite" ON)
option(REARRANGE_SKIP_ARM_TESTS
  "Leave out the test executables all of whose tests build the SDA10F roadmap or run the whole CLI (the sanitized stage of scripts/test.sh runs none of them)" OFF)
option(REARRANGE_BUILD_BENCHMARKS "Build the Google Benchmark kernels" ON)
option(REARRANGE_BUILD_PYTHON "Build the Python module (python/; needs pybind11 and NumPy)" ON)
option(REARRANGE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(REARRANGE_FUZZ "Build the libFuzzer targets of tests/fuzz (clang only; instruments every layer)" OFF)

include(GNUInstallDirs)

if(REARRANGE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(REARRANGE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "REARRANGE_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  # Coverage for libFuzzer plus ASan and UBSan in every layer; the fuzz targets link the driver.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(fcl REQUIRED)
find_package(assimp REQUIRED)
find_package(urdfdom REQUIRED)
find_package(ompl REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(Boost 1.71 REQUIRED COMPONENTS graph)
find_package(Threads REQUIRED)

include(cmake/rearrangeImportedTargets.cmake)

set(REARRANGE_WARNINGS -Wall -Wextra -Wno-unused-parameter)

# One version: project(VERSION) above, plus the git commit of the tree being built, in the
# generated public header rearrange/core/version.hpp. cmake/git_version.cmake writes it now and,
# through the target below, at every build, so the commit named is the one built (with "-dirty"
# for uncommitted changes), not the one configured.
find_package(Git QUIET)
set(REARRANGE_GENERATED_INCLUDE "${PROJECT_BINARY_DIR}/include")
set(REARRANGE_VERSION_ARGS -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DBINARY_DIR=${PROJECT_BINARY_DIR}
  -DGIT_EXECUTABLE=${GIT_EXECUTABLE} -DPROJECT_VERSION=${PROJECT_VERSION})
execute_process(COMMAND ${CMAKE_COMMAND} ${REARRANGE_VERSION_ARGS}
  -P ${PROJECT_SOURCE_DIR}/cmake/git_version.cmake)
add_custom_target(rearrange_version
  COMMAND ${CMAKE_COMMAND} ${REARRANGE_VERSION_ARGS} -P ${PROJECT_SOURCE_DIR}/cmake/git_version.cmake
  BYPRODUCTS "${REARRANGE_GENERATED_INCLUDE}/rearrange/core/version.hpp" VERBATIM)

# One library per layer of docs/architecture.md, linking the layers its headers and sources
# include and the third-party libraries it uses, nothing more: the include graph is a tree with an
# arm branch (geometry, world, robot, collision, arm) and a generic one (roadmap, mcr, space,
# primitives, planners) that builds without FCL, assimp, urdfdom and OMPL. Layers without
# sources are header-only INTERFACE libraries. PRIVATE libraries stay out of the public headers
# (FCL and assimp behind geometry's sources, urdfdom and yaml-cpp behind robot's, OMPL behind
# the arm's). rearrange_layers.json in the build folder records the declarations;
# tests/build/check_layers.py holds them against the includes.
set(REARRANGE_LAYERS "")
set(REARRANGE_LAYER_TARGETS "")
set(REARRANGE_LAYER_RECORDS "")
function(rearrange_layer layer)
  cmake_parse_arguments(ARG "" "" "LAYERS;PUBLIC;PRIVATE" ${ARGN})
  file(GLOB_RECURSE _sources CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/src/${layer}/*.cpp")
  set(_target rearrange_${layer})
  list(TRANSFORM ARG_LAYERS PREPEND rearrange_ OUTPUT_VARIABLE _layer_targets)
  if(_sources)
    add_library(${_target} STATIC ${_sources})
    set_target_properties(${_target} PROPERTIES POSITION_INDEPENDENT_CODE ON)
    set(_scope PUBLIC)
    # Internal headers (src/<layer>/*.hpp, e.g. the FCL conversion and the JSON reader) are not
    # installed; sources include them as "<layer>/<name>.hpp".
    target_include_directories(${_target} PRIVATE ${PROJECT_SOURCE_DIR}/src)
    target_compile_options(${_target} PRIVATE ${REARRANGE_WARNINGS})
    target_link_libraries(${_target} PUBLIC ${_layer_targets} ${ARG_PUBLIC} PRIVATE ${ARG_PRIVATE})
  else()
    if(ARG_PRIVATE)
      message(FATAL_ERROR "layer ${layer}: a header-only layer has no PRIVATE libraries")
    endif()
    add_library(${_target} INTERFACE)
    set(_scope INTERFACE)
    target_link_libraries(${_target} INTERFACE ${_layer_targets} ${ARG_PUBLIC})
  endif()
  target_include_directories(${_target} ${_scope}
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<BUILD_INTERFACE:${REARRANGE_GENERATED_INCLUDE}>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_compile_features(${_target} ${_scope} cxx_std_17)
  set_target_properties(${_target} PROPERTIES EXPORT_NAME ${layer})
  add_library(rearrange::${layer} ALIAS ${_target})
  foreach(_list LAYERS PUBLIC PRIVATE)
    string(JOIN "\", \"" _json_${_list} ${ARG_${_list}})
    if(ARG_${_list})
      set(_json_${_list} "\"${_json_${_list}}\"")
    endif()
  endforeach()
  set(REARRANGE_LAYERS ${REARRANGE_LAYERS} ${layer} PARENT_SCOPE)
  set(REARRANGE_LAYER_TARGETS ${REARRANGE_LAYER_TARGETS} ${_target} PARENT_SCOPE)
  set(REARRANGE_LAYER_RECORDS ${REARRANGE_LAYER_RECORDS}
    "\"${layer}\": {\"layers\": [${_json_LAYERS}], \"public\": [${_json_PUBLIC}], \"private\": [${_json_PRIVATE}]}"
    PARENT_SCOPE)
endfunction()
rearrange_layer(core PUBLIC Eigen3::Eigen Threads::Threads)
add_dependencies(rearrange_core rearrange_version)  # followed by every target that links core
# tinyxml: the COLLADA check reads the counts assimp indexes by.
rearrange_layer(geometry LAYERS core PRIVATE fcl assimp::assimp rearrange_deps::tinyxml)
rearrange_layer(world LAYERS geometry PUBLIC nlohmann_json::nlohmann_json)
# tinyxml: the robot layer checks the URDF joint tree with the XML parser urdfdom uses; yaml-cpp
# reads MoveIt's joint_limits.yaml.
rearrange_layer(robot LAYERS world PRIVATE urdfdom::urdfdom_model rearrange_deps::tinyxml yaml-cpp)
rearrange_layer(collision LAYERS robot PRIVATE fcl)
# The sphere broad phase's square roots become vector instructions only without errno.
set_source_files_properties(${PROJECT_SOURCE_DIR}/src/collision/sphere_broad_phase.cpp
  PROPERTIES COMPILE_OPTIONS -fno-math-errno)
rearrange_layer(roadmap LAYERS core)
rearrange_layer(mcr LAYERS roadmap)
rearrange_layer(space LAYERS mcr)
rearrange_layer(arm LAYERS world collision space PRIVATE rearrange_deps::ompl)
rearrange_layer(primitives LAYERS space PUBLIC Boost::graph)
rearrange_layer(planners LAYERS primitives)
rearrange_layer(validate LAYERS arm)
rearrange_layer(trajectory LAYERS validate)
rearrange_layer(viz LAYERS trajectory)
rearrange_layer(bench LAYERS planners trajectory)
string(JOIN ",\n  " _records ${REARRANGE_LAYER_RECORDS})
file(WRITE "${PROJECT_BINARY_DIR}/rearrange_layers.json" "{\n  ${_records}\n}\n")

# The viewer's page assets (three.js vendored in third_party/three, the page's own script and
# style in src/viz/page) become a generated header of string literals: pages need no data files.
set(_viz_page ${PROJECT_SOURCE_DIR}/src/viz/page)
set(_viz_assets
  kThreeJs=${PROJECT_SOURCE_DIR}/third_party/three/three.min.js
  kOrbitControlsJs=${PROJECT_SOURCE_DIR}/third_party/three/OrbitControls.js
  kThreeLicense=${PROJECT_SOURCE_DIR}/third_party/three/LICENSE
  kViewerCss=${_viz_page}/viewer.css
  kViewerHtml=${_viz_page}/viewer_body.html
  kViewerErrorJs=${_viz_page}/viewer_error.js
  kViewerJs=${_viz_page}/viewer.js)
set(_viz_files "")
foreach(_pair IN LISTS _viz_assets)
  string(REGEX REPLACE "^[^=]*=" "" _file "${_pair}")
  list(APPEND _viz_files ${_file})
endforeach()
string(REPLACE ";" "," _viz_assets_arg "${_viz_assets}")
set(_viz_header ${PROJECT_BINARY_DIR}/generated/rearrange_viz_assets.hpp)
add_custom_command(OUTPUT ${_viz_header}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${PROJECT_BINARY_DIR}/generated
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${_viz_header} -DASSETS=${_viz_assets_arg}
          -P ${PROJECT_SOURCE_DIR}/cmake/embed_text.cmake
  DEPENDS ${PROJECT_SOURCE_DIR}/cmake/embed_text.cmake ${_viz_files}
  COMMENT "Embedding the viewer page assets" VERBATIM)
target_sources(rearrange_viz PRIVATE ${_viz_header})
target_include_directories(rearrange_viz PRIVATE ${PROJECT_BINARY_DIR}/generated)

add_library(rearrange INTERFACE)
# The whole library: the layers no other layer links.
target_link_libraries(rearrange INTERFACE rearrange_bench rearrange_viz)
add_library(rearrange::rearrange ALIAS rearrange)

# The command-line tool.
file(GLOB_RECURSE REARRANGE_APP_SOURCES CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/apps/rearrange/*.cpp")
find_package(CLI11 REQUIRED)
add_executable(rearrange_cli ${REARRANGE_APP_SOURCES})
set_target_properties(rearrange_cli PROPERTIES OUTPUT_NAME rearrange)
target_link_libraries(rearrange_cli PRIVATE rearrange CLI11::CLI11)
target_compile_options(rearrange_cli PRIVATE ${REARRANGE_WARNINGS})
target_compile_definitions(rearrange_cli PRIVATE REARRANGE_DATA_DIR="${PROJECT_SOURCE_DIR}/data")

# The Python module, on top of the library as the CLI is.
if(REARRANGE_BUILD_PYTHON)
  add_subdirectory(python)
endif()

if(REARRANGE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(REARRANGE_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
if(REARRANGE_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

# Installation: headers, libraries, the CLI, data, and a CMake package exporting rearrange::rearrange.
include(CMakePackageConfigHelpers)
install(DIRECTORY include/rearrange DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES "${REARRANGE_GENERATED_INCLUDE}/rearrange/core/version.hpp"
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/rearrange/core)
install(DIRECTORY data/ DESTINATION ${CMAKE_INSTALL_DATADIR}/rearrange/data)
install(PROGRAMS scripts/plot_bench.py DESTINATION ${CMAKE_INSTALL_DATADIR}/rearrange/scripts)
install(TARGETS ${REARRANGE_LAYER_TARGETS} rearrange EXPORT rearrangeTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS rearrange_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(EXPORT rearrangeTargets NAMESPACE rearrange:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/rearrange)
configure_package_config_file(cmake/rearrangeConfig.cmake.in
  ${PROJECT_BINARY_DIR}/rearrangeConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/rearrange)
# 0.x: a minor release may change the API, so a consumer asking for 0.1 accepts 0.1.y only.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/rearrangeConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/rearrangeConfig.cmake ${PROJECT_BINARY_DIR}/rearrangeConfigVersion.cmake
  cmake/rearrangeImportedTargets.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/rearrange)
