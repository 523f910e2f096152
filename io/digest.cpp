#include "io/digest.hpp"

#include <fmt/format.h>

namespace stepsynth {

std::uint64_t Fnv1a64(std::string_view bytes, std::uint64_t state) {
  for (const char ch : bytes) {
    state ^= static_cast<unsigned char>(ch);
    state *= 0x100000001b3ULL;
  }
  return state;
}

std::string DigestHex(std::uint64_t digest) { return fmt::format("{:016x}", digest); }

}  // namespace stepsynth
