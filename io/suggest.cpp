#include "io/suggest.hpp"

#include <algorithm>
#include <cctype>
#include <limits>

#include <fmt/format.h>

namespace stepsynth {

namespace {

/// Lower case, '-' as '_', "tyre" as "tire".
std::string Normalised(std::string_view word) {
  std::string out;
  out.reserve(word.size());
  for (char c : word) out += c == '-' ? '_' : static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  for (std::size_t at = out.find("tyre"); at != std::string::npos; at = out.find("tyre", at + 1)) out[at + 1] = 'i', out[at + 2] = 'r';
  return out;
}

}  // namespace

std::size_t EditDistance(std::string_view a, std::string_view b) {
  // Three rows of the dynamic programme: d[i][j] for prefixes a[0, i), b[0, j).
  std::vector<std::size_t> prev2(b.size() + 1), prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) cur[j] = std::min(cur[j], prev2[j - 2] + 1);
    }
    std::swap(prev2, prev);
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string Nearest(std::string_view word, const std::vector<std::string_view>& candidates) {
  constexpr std::size_t kLongest = 64;  // a longer word is no misspelling of a key
  if (word.empty() || word.size() > kLongest) return "";
  const std::string w = Normalised(word);
  const std::size_t limit = std::max<std::size_t>(1, std::min<std::size_t>(3, w.size() / 3));
  std::size_t best = std::numeric_limits<std::size_t>::max();
  std::string_view chosen;
  for (std::string_view c : candidates) {
    const std::size_t d = EditDistance(w, Normalised(c));
    if (d < best) best = d, chosen = c;
  }
  return best <= limit ? std::string(chosen) : "";
}

std::string DidYouMean(std::string_view word, const std::vector<std::string_view>& candidates,
                       std::string_view prefix) {
  const std::string n = Nearest(word, candidates);
  return n.empty() ? "" : fmt::format(" (did you mean `{}{}`?)", prefix, n);
}

}  // namespace stepsynth
