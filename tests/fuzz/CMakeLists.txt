# libFuzzer targets for the loaders of untrusted files: scene, problem and plan JSON (world) and
# URDF (robot). Built only with -DREARRANGE_FUZZ=ON and clang; the top-level CMakeLists.txt then
# instruments every layer with -fsanitize=fuzzer-no-link,address,undefined, and these targets
# link the fuzzer driver. Only the layers they link (core, geometry, world, robot) are built by
# the `fuzz` target.
#
#   cmake -S . -B build-fuzz -DCMAKE_CXX_COMPILER=clang++ -DREARRANGE_FUZZ=ON
#   cmake --build build-fuzz --target fuzz
#   build-fuzz/tests/fuzz/fuzz_scene -max_total_time=600 tests/fuzz/corpus/scene
#
# Each corpus/<target>/ is the seed corpus; an input that once crashed a loader stays in it, and
# is also a regression test in tests/world/ or tests/robot/.

set(REARRANGE_FUZZ_TARGETS scene problem plan urdf)
set(_layer_scene world)
set(_layer_problem world)
set(_layer_plan world)
set(_layer_urdf robot)

add_custom_target(fuzz)
foreach(name IN LISTS REARRANGE_FUZZ_TARGETS)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE rearrange_${_layer_${name}})
  target_compile_options(fuzz_${name} PRIVATE ${REARRANGE_WARNINGS})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(fuzz_${name} PRIVATE REARRANGE_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
  add_dependencies(fuzz fuzz_${name})
endforeach()
