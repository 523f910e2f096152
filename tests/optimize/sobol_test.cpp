// The scrambled Sobol sequence: every 2^k-point block stratifies each
// coordinate and the first two coordinates jointly (a (0, k, 2)-net), with
// and without scrambling; seeded; bad dimensions are rejected.
#include "optimize/sobol.hpp"

#include <set>
#include <stdexcept>

#include <gtest/gtest.h>

namespace stepsynth::optimize {
namespace {

TEST(ScrambledSobol, EachCoordinateOfThe2kFirstPointsFillsEveryInterval) {
  for (unsigned seed : {0u, 1u, 7u}) {
    ScrambledSobol s(ScrambledSobol::kMaxDimensions, seed);
    constexpr int k = 8, n = 1 << k;
    std::vector<std::set<int>> cells(ScrambledSobol::kMaxDimensions);
    for (int i = 0; i < n; ++i) {
      const auto u = s.Next();
      for (std::size_t j = 0; j < u.size(); ++j) {
        ASSERT_GE(u[j], 0.0);
        ASSERT_LT(u[j], 1.0);
        cells[j].insert(static_cast<int>(u[j] * n));
      }
    }
    for (std::size_t j = 0; j < cells.size(); ++j) EXPECT_EQ(cells[j].size(), static_cast<std::size_t>(n)) << "dim " << j << " seed " << seed;
  }
}

TEST(ScrambledSobol, TheFirstTwoCoordinatesFormANet) {
  ScrambledSobol s(2, 3);
  constexpr int k = 6, n = 1 << k;
  std::vector<std::vector<double>> pts;
  for (int i = 0; i < n; ++i) pts.push_back(s.Next());
  for (int a = 0; a <= k; ++a) {  // boxes of 2^-a by 2^-(k-a): one point each
    std::set<std::pair<int, int>> boxes;
    for (const auto& p : pts) boxes.insert({static_cast<int>(p[0] * (1 << a)), static_cast<int>(p[1] * (1 << (k - a)))});
    EXPECT_EQ(boxes.size(), static_cast<std::size_t>(n)) << "a = " << a;
  }
}

TEST(ScrambledSobol, SeededAndScrambled) {
  ScrambledSobol a(5, 11), b(5, 11), c(5, 12), plain(5, 0);
  a.Next(), b.Next(), c.Next();
  EXPECT_EQ(plain.Next(), std::vector<double>(5, 0.0));  // the unscrambled sequence starts at the origin
  const auto pa = a.Next(), pb = b.Next(), pc = c.Next();
  EXPECT_EQ(pa, pb);
  EXPECT_NE(pa, pc);
  EXPECT_THROW(ScrambledSobol(0, 1), std::invalid_argument);
  EXPECT_THROW(ScrambledSobol(ScrambledSobol::kMaxDimensions + 1, 1), std::invalid_argument);
}

}  // namespace
}  // namespace stepsynth::optimize
