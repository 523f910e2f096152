// One libFuzzer target; STEPSYNTH_FUZZ_TARGET names its entry point
// (fuzz/entry_points.hpp), fuzz/CMakeLists.txt builds one binary per name.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "fuzz/entry_points.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const stepsynth::fuzz::EntryPoint read =
      stepsynth::fuzz::EntryPointNamed(STEPSYNTH_FUZZ_TARGET);
  if (read == nullptr) std::abort();
  read(std::string_view(reinterpret_cast<const char*>(data), size));
  return 0;
}
