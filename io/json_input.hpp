// Reading JSON that a user hands in (result files, report payloads): bounded
// in size and nesting depth, so that a hostile file is a one-line input error
// rather than a stack overflow or an allocation failure.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string_view>

#include <nlohmann/json.hpp>

namespace stepsynth {

/// Deepest nesting of arrays and objects accepted. stepsynth's own payloads
/// nest fewer than 10 levels; nlohmann's recursive copy, dump and compare
/// overflow the stack some 10^5 levels down.
inline constexpr int kMaxJsonDepth = 256;
/// Largest JSON input file read, bytes (1 GiB).
inline constexpr std::uintmax_t kMaxJsonFileBytes = std::uintmax_t{1} << 30;

/// Parses `text`. Throws std::invalid_argument "<source>:<line>:<column>: ..."
/// when it nests deeper than `max_depth` (found by a scan before parsing) or
/// is not JSON.
nlohmann::json ParseJsonInput(std::string_view text, std::string_view source,
                              int max_depth = kMaxJsonDepth);

/// Reads and parses a JSON file. Throws std::invalid_argument naming the path
/// when it is missing, not a regular file (a directory, a device, a FIFO),
/// larger than kMaxJsonFileBytes, unreadable, too deep or not JSON.
nlohmann::json ReadJsonFile(const std::filesystem::path& path);

}  // namespace stepsynth
