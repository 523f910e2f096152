// A 64-bit FNV-1a digest of bytes, as 16 lower-case hex digits: what the
// robustness shards carry to tell one run from another and a record set from
// an edited one (robust/shards.hpp). An integrity check against mix-ups and
// edits, not a signature: whoever can edit a file can recompute it.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace stepsynth {

/// Digest of `bytes`, continuing from `state` (the FNV offset basis by default).
std::uint64_t Fnv1a64(std::string_view bytes, std::uint64_t state = 0xcbf29ce484222325ULL);
/// Fnv1a64 as 16 hex digits.
std::string DigestHex(std::uint64_t digest);

}  // namespace stepsynth
