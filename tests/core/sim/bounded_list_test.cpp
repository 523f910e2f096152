// Specification of BoundedList (core/sim/bounded_list.hpp): the contact-set
// choice's candidate lists, kept in place: values in the order appended, and
// more than the capacity refused rather than written past the end.
#include "core/sim/bounded_list.hpp"

#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

namespace stepsynth {
namespace {

TEST(BoundedList, KeepsItsValuesInTheOrderTheyCameFromAListAndFromPushBack) {
  BoundedList<int, 4> list{3, 1};
  list.push_back(2);
  EXPECT_EQ(list.size(), 3u);
  EXPECT_FALSE(list.empty());
  EXPECT_EQ(list.front(), 3);
  EXPECT_EQ(list[2], 2);
  EXPECT_EQ(std::vector<int>(list.begin(), list.end()), (std::vector<int>{3, 1, 2}));
  list = {7};  // replaced, as a std::vector is by a braced list
  EXPECT_EQ(std::vector<int>(list.begin(), list.end()), (std::vector<int>{7}));
}

TEST(BoundedList, AnEmptyListHasNoValuesToVisit) {
  const BoundedList<int, 2> list;
  EXPECT_TRUE(list.empty());
  EXPECT_EQ(list.begin(), list.end());
}

TEST(BoundedList, MoreValuesThanItsCapacityAreRefused) {
  BoundedList<int, 2> list{1, 2};
  EXPECT_THROW(list.push_back(3), std::length_error);
  EXPECT_EQ(list.size(), 2u);
  EXPECT_THROW((BoundedList<int, 1>{1, 2}), std::length_error);
}

}  // namespace
}  // namespace stepsynth
