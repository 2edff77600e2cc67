// Fuzzes the problem loader (Problem::parse, the body of Problem::load), scene included. Every
// input must either load or raise rearrange::Error; any other exception, crash, leak or undefined
// behaviour is a bug. The input is read as a file of data/problems/, so the seeds' scene
// references ("../scenes/tabletop.json") resolve to the project's scenes.

#include <cstddef>
#include <cstdint>
#include <string>

#include "rearrange/core/error.hpp"
#include "rearrange/world/problem.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const rearrange::world::Problem problem =
        rearrange::world::Problem::parse(text, REARRANGE_DATA_DIR "/problems/fuzz_input.json");
    problem.fingerprint();
    rearrange::world::PosePool pool(problem.scene);
    problem.toInstance(pool);
  } catch (const rearrange::Error&) {
  }
  return 0;
}
