// The rigid model's guard table: complete, named, ordered.
#include "core/sim/rigid_guards.hpp"

#include <set>
#include <string>

#include <gtest/gtest.h>

namespace stepsynth {
namespace {

TEST(RigidGuards, EveryGuardHasANameAValueADirectionAndAReset) {
  const auto& table = RigidGuardTable();
  std::set<std::string> names;
  for (int i = 0; i < kGuardCount; ++i) {
    const GuardSpec& g = table[i];
    EXPECT_EQ(static_cast<int>(g.id), i) << "the table is indexed by GuardId";
    ASSERT_NE(g.name, nullptr) << i;
    EXPECT_FALSE(std::string(g.name).empty()) << i;
    EXPECT_TRUE(names.insert(g.name).second) << "duplicate name " << g.name;
    EXPECT_NE(g.value, nullptr) << g.name;
    EXPECT_NE(g.direction, nullptr) << g.name;
    EXPECT_NE(g.reset, nullptr) << g.name;
    EXPECT_GE(g.wheel, -1) << g.name;
    EXPECT_LE(g.wheel, 1) << g.name;
  }
}

TEST(RigidGuards, PrioritiesAreUnique) {
  std::set<int> priorities;
  for (const GuardSpec& g : RigidGuardTable()) EXPECT_TRUE(priorities.insert(g.priority).second) << g.name;
}

TEST(RigidGuards, DirectionsAreOneOfTheThree) {
  Mode m;
  for (Skid skid : {Skid::kNone, Skid::kRear, Skid::kFront}) {
    m.phase.skid = skid;
    for (const GuardSpec& g : RigidGuardTable()) {
      const int d = g.direction(m);
      EXPECT_TRUE(d == -1 || d == 0 || d == 1) << g.name;
    }
  }
  m.phase.skid = Skid::kRear;
  EXPECT_EQ(RigidGuardTable()[static_cast<int>(GuardId::kRearLoad)].direction(m), +1) << "skid end: load rises";
}

}  // namespace
}  // namespace stepsynth
