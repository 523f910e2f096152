// io/suggest.hpp: the edit distance and the "did you mean" guesses of unknown keys.
#include "io/suggest.hpp"

#include <gtest/gtest.h>

namespace stepsynth {
namespace {

TEST(EditDistance, CountsInsertionsDeletionsSubstitutionsAndSwaps) {
  EXPECT_EQ(EditDistance("", ""), 0u);
  EXPECT_EQ(EditDistance("mass", "mass"), 0u);
  EXPECT_EQ(EditDistance("", "mass"), 4u);
  EXPECT_EQ(EditDistance("stifness", "stiffness"), 1u);   // an insertion
  EXPECT_EQ(EditDistance("stiffnesss", "stiffness"), 1u); // a deletion
  EXPECT_EQ(EditDistance("rest", "nest"), 1u);            // a substitution
  EXPECT_EQ(EditDistance("hieght", "height"), 1u);        // a swap of neighbours
  EXPECT_EQ(EditDistance("kitten", "sitting"), 3u);
  EXPECT_EQ(EditDistance("abc", "cba"), 2u);
}

TEST(Nearest, TyreIsTireAndCaseAndDashesDoNotCount) {
  const std::vector<std::string_view> keys = {"mass", "wheelbase", "tire_friction", "traction"};
  EXPECT_EQ(Nearest("tyre_friction", keys), "tire_friction");
  EXPECT_EQ(Nearest("Tyre-Friction", keys), "tire_friction");
  EXPECT_EQ(Nearest("tire_fricton", keys), "tire_friction");
  EXPECT_EQ(Nearest("WheelBase", keys), "wheelbase");
}

TEST(Nearest, OnlyCloseNamesAndTheFirstOfTies) {
  const std::vector<std::string_view> keys = {"rest", "rail", "height"};
  EXPECT_EQ(Nearest("colour", keys), "");
  EXPECT_EQ(Nearest("x", keys), "");           // one letter: at most one edit, and none is that near
  EXPECT_EQ(Nearest("res", keys), "rest");
  EXPECT_EQ(Nearest("ra", {"rb", "rc"}), "rb");  // a tie: the first
  EXPECT_EQ(Nearest("", keys), "");
  EXPECT_EQ(Nearest(std::string(100, 'r'), keys), "");
  // Three edits at most, even for a long name.
  EXPECT_EQ(Nearest("rail_frictionxxx", {"rail_friction"}), "rail_friction");
  EXPECT_EQ(Nearest("rail_frictionxxxx", {"rail_friction"}), "");
}

TEST(DidYouMean, NamesTheGuessWithItsPrefix) {
  EXPECT_EQ(DidYouMean("stifness", {"mass", "stiffness"}, "slider."), " (did you mean `slider.stiffness`?)");
  EXPECT_EQ(DidYouMean("zzz", {"mass"}), "");
}

}  // namespace
}  // namespace stepsynth
