#include "optimize/sobol.hpp"

#include <bit>
#include <stdexcept>
#include <string>

namespace stepsynth::optimize {
namespace {

/// Joe and Kuo's new-joe-kuo-6.21201 rows for dimensions 2..21: degree s of
/// the primitive polynomial, its coefficients a, and the initial m_1..m_s.
struct DirectionRow {
  int s;
  unsigned a;
  unsigned m[7];
};
constexpr DirectionRow kRows[] = {
    {1, 0, {1}},
    {2, 1, {1, 3}},
    {3, 1, {1, 3, 1}},
    {3, 2, {1, 1, 1}},
    {4, 1, {1, 1, 3, 3}},
    {4, 4, {1, 3, 5, 13}},
    {5, 2, {1, 1, 5, 5, 17}},
    {5, 4, {1, 1, 5, 5, 5}},
    {5, 7, {1, 1, 7, 11, 19}},
    {5, 11, {1, 1, 5, 1, 1}},
    {5, 13, {1, 1, 1, 3, 11}},
    {5, 14, {1, 3, 5, 5, 31}},
    {6, 1, {1, 3, 3, 9, 7, 49}},
    {6, 13, {1, 1, 1, 15, 21, 21}},
    {6, 16, {1, 3, 1, 13, 27, 49}},
    {6, 19, {1, 1, 1, 15, 7, 5}},
    {6, 22, {1, 3, 1, 15, 13, 25}},
    {6, 25, {1, 1, 5, 5, 19, 61}},
    {7, 1, {1, 3, 7, 11, 23, 15, 103}},
    {7, 4, {1, 3, 7, 13, 13, 15, 69}},
};
static_assert(sizeof(kRows) / sizeof(kRows[0]) == ScrambledSobol::kMaxDimensions - 1);

constexpr int kBits = 32;

std::vector<std::uint32_t> Directions(int dimension) {
  std::vector<std::uint32_t> v(kBits);
  if (dimension == 0) {  // van der Corput
    for (int c = 0; c < kBits; ++c) v[c] = 1u << (kBits - 1 - c);
    return v;
  }
  const DirectionRow& row = kRows[dimension - 1];
  const int s = row.s;
  for (int c = 0; c < s; ++c) v[c] = row.m[c] << (kBits - 1 - c);
  for (int c = s; c < kBits; ++c) {
    std::uint32_t x = v[c - s] ^ (v[c - s] >> s);
    for (int k = 1; k < s; ++k)
      if ((row.a >> (s - 1 - k)) & 1u) x ^= v[c - k];
    v[c] = x;
  }
  return v;
}

/// L v for a random lower-triangular binary matrix L with unit diagonal, the
/// digits ordered from the most significant bit.
std::vector<std::uint32_t> Scramble(const std::vector<std::uint32_t>& v, std::mt19937& rng) {
  std::uint32_t rows[kBits];
  for (int l = 0; l < kBits; ++l) {
    const std::uint32_t above = l == 0 ? 0u : ~((1u << (kBits - l)) - 1u);  // digits 0..l-1
    rows[l] = (static_cast<std::uint32_t>(rng()) & above) | (1u << (kBits - 1 - l));
  }
  std::vector<std::uint32_t> out(v.size());
  for (std::size_t c = 0; c < v.size(); ++c) {
    std::uint32_t y = 0;
    for (int l = 0; l < kBits; ++l)
      if (std::popcount(rows[l] & v[c]) & 1) y |= 1u << (kBits - 1 - l);
    out[c] = y;
  }
  return out;
}

}  // namespace

ScrambledSobol::ScrambledSobol(int dimensions, unsigned seed) {
  if (dimensions < 1 || dimensions > kMaxDimensions)
    throw std::invalid_argument("ScrambledSobol: dimensions must be in [1, " + std::to_string(kMaxDimensions) +
                                "], got " + std::to_string(dimensions));
  std::mt19937 rng(seed);
  for (int j = 0; j < dimensions; ++j) {
    std::vector<std::uint32_t> v = Directions(j);
    direction_.push_back(seed == 0 ? v : Scramble(v, rng));
    state_.push_back(seed == 0 ? 0u : static_cast<std::uint32_t>(rng()));  // the digital shift
  }
}

std::vector<double> ScrambledSobol::Next() {
  std::vector<double> u(state_.size());
  if (index_ > 0) {  // Gray-code order: flip the direction of the lowest zero bit of index - 1
    const int c = std::countr_one(index_ - 1);
    for (std::size_t j = 0; j < state_.size(); ++j) state_[j] ^= direction_[j][static_cast<std::size_t>(c)];
  }
  ++index_;
  for (std::size_t j = 0; j < state_.size(); ++j) u[j] = state_[j] * 0x1p-32;
  return u;
}

}  // namespace stepsynth::optimize
