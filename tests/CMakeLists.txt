find_package(GTest REQUIRED)
include(GoogleTest)
# Every tests/<layer>/test_*.cpp is its own executable, linked to its layer's library, so a
# module's tests build without the layers after it.
file(GLOB_RECURSE REARRANGE_TEST_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*/test_*.cpp")
# The executables every test of which builds the SDA10F roadmap (Arm*, SolveValidateCli, CmdRobot)
# or runs the whole CLI under wall-clock limits (label cli): minutes each when sanitized, so the
# sanitized stage of scripts/test.sh excludes their tests and, with REARRANGE_SKIP_ARM_TESTS,
# does not build them either. Keep in step with the -E/-LE filters there.
set(REARRANGE_ARM_TEST_TARGETS
  bench_test_arm_benchmark_environment bench_test_arm_move_queries arm_test_arm_labels arm_test_arm_roadmap robot_test_cmd_robot
  arm_test_arm_space validate_test_solve_validate_cli)
foreach(source IN LISTS REARRANGE_TEST_SOURCES)
  get_filename_component(name ${source} NAME_WE)
  get_filename_component(dir ${source} DIRECTORY)
  get_filename_component(layer ${dir} NAME)
  set(target ${layer}_${name})
  if(REARRANGE_SKIP_ARM_TESTS AND (layer STREQUAL "cli" OR target IN_LIST REARRANGE_ARM_TEST_TARGETS))
    continue()
  endif()
  add_executable(${target} ${source})
  if(layer IN_LIST REARRANGE_LAYERS)
    target_link_libraries(${target} PRIVATE rearrange_${layer})
  else()
    target_link_libraries(${target} PRIVATE rearrange)
  endif()
  target_link_libraries(${target} PRIVATE GTest::gtest GTest::gtest_main)
  target_compile_options(${target} PRIVATE ${REARRANGE_WARNINGS})
  # Tests of internal headers (src/<layer>/*.hpp) include them as "<layer>/<name>.hpp".
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${target} PRIVATE
    REARRANGE_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
    REARRANGE_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
    REARRANGE_CLI="$<TARGET_FILE:rearrange_cli>")
  # Tests that run the CLI need it built first.
  file(READ ${source} _text)
  if(_text MATCHES "REARRANGE_CLI|cli_run\\.hpp")
    add_dependencies(${target} rearrange_cli)
  endif()
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${layer})
endforeach()

# The installed package works for a downstream project (find_package(rearrange)), and the
# installed Python module imports from the prefix.
add_test(NAME install.consumer
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install/run_consumer_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
          ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR}
          "$<$<BOOL:${REARRANGE_BUILD_PYTHON}>:${REARRANGE_PYTHON_EXECUTABLE}>")
set_tests_properties(install.consumer PROPERTIES LABELS install TIMEOUT 600)

# The public headers document every class (Doxyfile, warnings as errors); skipped without doxygen.
add_test(NAME docs.doxygen
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/docs/run_doxygen.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/doxygen)
set_tests_properties(docs.doxygen PROPERTIES LABELS docs SKIP_RETURN_CODE 77 TIMEOUT 300)

# The OMPL logs of a small planar benchmark load into Planner Arena's SQLite database (one
# experiment per (environment, k)); skipped without ompl_benchmark_statistics (ompl-demos).
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME bench.ompl_statistics
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/bench/ompl_statistics_test.py
            $<TARGET_FILE:rearrange_cli>)
  set_tests_properties(bench.ompl_statistics PROPERTIES LABELS "bench;cli" SKIP_RETURN_CODE 77 TIMEOUT 300)
  # The layer targets link what their files include, and the generic branch builds without the
  # arm's third-party libraries (tests/build/check_layers.py).
  add_test(NAME build.layers
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/build/check_layers.py
            ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/rearrange_layers.json)
  set_tests_properties(build.layers PROPERTIES LABELS build TIMEOUT 60)
  # scripts/plot_bench.py draws PNG and PDF figures of a synthetic runs.csv, and its Wilson
  # intervals are right; skipped without matplotlib (python3-matplotlib).
  add_test(NAME bench.plots
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/bench/plot_bench_test.py)
  set_tests_properties(bench.plots PROPERTIES LABELS "bench;cli" SKIP_RETURN_CODE 77 TIMEOUT 120)
endif()

# Shards of a sweep run by GNU parallel and merged hold the runs of the unsharded sweep; skipped
# without parallel.
add_test(NAME bench.shard_parallel
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bench/shard_parallel_test.sh $<TARGET_FILE:rearrange_cli>)
set_tests_properties(bench.shard_parallel PROPERTIES LABELS "bench;cli" SKIP_RETURN_CODE 77 TIMEOUT 300)

# The Python module (python/): its pytest suite, against the module in the build tree. Not in
# the sanitized stage of scripts/test.sh, which builds no module (a sanitized extension would
# need the sanitizer runtime preloaded into the interpreter).
if(REARRANGE_BUILD_PYTHON)
  add_test(NAME python.pytest
    COMMAND ${REARRANGE_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python.pytest PROPERTIES LABELS python TIMEOUT 300
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;REARRANGE_CLI=$<TARGET_FILE:rearrange_cli>;PYTHONDONTWRITEBYTECODE=1")
endif()
