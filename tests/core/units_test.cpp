// Quantities in scenario files: a number is SI, a string carries its unit, and
// the key's dimension decides which units are allowed.
#include "core/units.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

namespace stepsynth {
namespace {

constexpr double kPi = 3.14159265358979323846;

/// The message of the std::invalid_argument thrown by ParseQuantity.
std::string ErrorOf(std::string_view text, Dimension dim, std::string_view key = "robot.x") {
  try {
    ParseQuantity(text, dim, key);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  ADD_FAILURE() << "no error for \"" << text << "\"";
  return "";
}

TEST(Units, LengthsConvertToMetres) {
  EXPECT_DOUBLE_EQ(ParseQuantity("6.75 in", Dimension::kLength, "k"), 6.75 * 0.0254);
  EXPECT_DOUBLE_EQ(ParseQuantity("2 cm", Dimension::kLength, "k"), 0.02);
  EXPECT_DOUBLE_EQ(ParseQuantity("0.6 m", Dimension::kLength, "k"), 0.6);
  EXPECT_DOUBLE_EQ(ParseQuantity("5 mm", Dimension::kLength, "k"), 0.005);
  EXPECT_DOUBLE_EQ(ParseQuantity("1 ft", Dimension::kLength, "k"), 0.3048);
  EXPECT_DOUBLE_EQ(ParseQuantity("-3 in", Dimension::kLength, "k"), -3 * 0.0254);
}

TEST(Units, InchesGiveTheSameDoubleAsWritingTheFactorInCode) {
  // The struct defaults are written as 6.75 * 0.0254; a file saying "6.75 in" matches exactly.
  EXPECT_EQ(ParseQuantity("6.75 in", Dimension::kLength, "k"), 6.75 * 0.0254);
}

TEST(Units, MassesConvertToKilograms) {
  EXPECT_DOUBLE_EQ(ParseQuantity("1.69 lb", Dimension::kMass, "k"), 1.69 * 0.45359237);
  EXPECT_DOUBLE_EQ(ParseQuantity("2 kg", Dimension::kMass, "k"), 2.0);
  EXPECT_DOUBLE_EQ(ParseQuantity("500 g", Dimension::kMass, "k"), 0.5);
  EXPECT_DOUBLE_EQ(ParseQuantity("3 oz", Dimension::kMass, "k"), 3 * 0.45359237 / 16);
}

TEST(Units, AnglesConvertToRadians) {
  EXPECT_DOUBLE_EQ(ParseQuantity("5 deg", Dimension::kAngle, "k"), 5 * kPi / 180);
  EXPECT_DOUBLE_EQ(ParseQuantity("0.1 rad", Dimension::kAngle, "k"), 0.1);
}

TEST(Units, GIsAnAccelerationForAccelerationKeysAndGramsForMassKeys) {
  EXPECT_DOUBLE_EQ(ParseQuantity("0.5 g", Dimension::kAcceleration, "k"), 0.5 * 9.80665);
  EXPECT_DOUBLE_EQ(ParseQuantity("0.5 g", Dimension::kMass, "k"), 0.0005);
  EXPECT_DOUBLE_EQ(ParseQuantity("3.65 m/s^2", Dimension::kAcceleration, "k"), 3.65);
}

TEST(Units, CompoundUnits) {
  EXPECT_DOUBLE_EQ(ParseQuantity("25 N/m", Dimension::kStiffness, "k"), 25.0);
  EXPECT_DOUBLE_EQ(ParseQuantity("1 N s/m", Dimension::kDamping, "k"), 1.0);
  EXPECT_DOUBLE_EQ(ParseQuantity("1 N*s/m", Dimension::kDamping, "k"), 1.0);
  EXPECT_DOUBLE_EQ(ParseQuantity("1 Ns/m", Dimension::kDamping, "k"), 1.0);
  EXPECT_DOUBLE_EQ(ParseQuantity("0.2 m/s", Dimension::kSpeed, "k"), 0.2);
  EXPECT_DOUBLE_EQ(ParseQuantity("0.63 s", Dimension::kTime, "k"), 0.63);
  EXPECT_DOUBLE_EQ(ParseQuantity("1 ms", Dimension::kTime, "k"), 0.001);
  EXPECT_DOUBLE_EQ(ParseQuantity("0.0032 kg m^2", Dimension::kInertia, "k"), 0.0032);
  EXPECT_DOUBLE_EQ(ParseQuantity("0.0032 kg*m^2", Dimension::kInertia, "k"), 0.0032);
  EXPECT_DOUBLE_EQ(ParseQuantity("180 deg/s", Dimension::kAngularSpeed, "k"), kPi);
}

TEST(Units, SpacingIsFree) {
  EXPECT_DOUBLE_EQ(ParseQuantity("6.75in", Dimension::kLength, "k"), 6.75 * 0.0254);
  EXPECT_DOUBLE_EQ(ParseQuantity("  2   cm ", Dimension::kLength, "k"), 0.02);
  EXPECT_DOUBLE_EQ(ParseQuantity("+1e-3 m", Dimension::kLength, "k"), 0.001);
}

TEST(Units, DimensionlessTakesABareNumberInAString) {
  EXPECT_DOUBLE_EQ(ParseQuantity("0.8", Dimension::kDimensionless, "k"), 0.8);
}

TEST(Units, WrongUnitNamesTheKeyAndListsTheAllowedUnits) {
  const std::string msg = ErrorOf("5 kg", Dimension::kLength, "robot.wheelbase");
  EXPECT_NE(msg.find("robot.wheelbase"), std::string::npos) << msg;
  EXPECT_NE(msg.find("\"kg\" is not a unit of length"), std::string::npos) << msg;
  EXPECT_NE(msg.find("m, cm, mm, in, ft"), std::string::npos) << msg;
}

TEST(Units, UnknownUnitIsAnError) {
  const std::string msg = ErrorOf("5 furlongs", Dimension::kLength, "step.gap");
  EXPECT_NE(msg.find("step.gap"), std::string::npos) << msg;
  EXPECT_NE(msg.find("unknown unit \"furlongs\""), std::string::npos) << msg;
}

TEST(Units, MissingUnitIsAnErrorForDimensionedKeys) {
  const std::string msg = ErrorOf("6.75", Dimension::kLength, "robot.wheelbase");
  EXPECT_NE(msg.find("missing unit"), std::string::npos) << msg;
}

TEST(Units, GarbageIsAnError) {
  for (const char* text : {"", "in", "six inches", "abc m", "--1 m"}) {
    const std::string msg = ErrorOf(text, Dimension::kLength, "slider.rest");
    EXPECT_NE(msg.find("slider.rest"), std::string::npos) << msg;
    EXPECT_NE(msg.find("not a number"), std::string::npos) << msg;
  }
}

TEST(Units, NonFiniteStringsAreErrors) {
  for (const char* text : {"nan m", "inf m", "-inf in", "nan", "infinity ft"}) {
    const std::string msg = ErrorOf(text, Dimension::kLength, "step.height");
    EXPECT_NE(msg.find("step.height"), std::string::npos) << msg;
    EXPECT_NE(msg.find("finite"), std::string::npos) << msg;
  }
  EXPECT_NE(ErrorOf("1e999 m", Dimension::kLength).find("out of range"), std::string::npos);
}

TEST(Units, NonFiniteNumbersAreErrors) {
  EXPECT_DOUBLE_EQ(CheckFinite(1.5, "k"), 1.5);
  EXPECT_THROW(CheckFinite(std::numeric_limits<double>::quiet_NaN(), "k"), std::invalid_argument);
  try {
    CheckFinite(std::numeric_limits<double>::infinity(), "slider.mass");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("slider.mass"), std::string::npos);
  }
}

TEST(Units, EveryDimensionListsItsSiUnitFirst) {
  EXPECT_EQ(AllowedUnits(Dimension::kLength).front(), "m");
  EXPECT_EQ(AllowedUnits(Dimension::kMass).front(), "kg");
  EXPECT_EQ(AllowedUnits(Dimension::kDamping).front(), "N s/m");
  EXPECT_EQ(AllowedUnits(Dimension::kAcceleration).front(), "m/s^2");
  EXPECT_EQ(AllowedUnits(Dimension::kInertia).front(), "kg m^2");
  EXPECT_TRUE(AllowedUnits(Dimension::kDimensionless).empty());
}

}  // namespace
}  // namespace stepsynth

namespace stepsynth {
namespace {

// Issue 14: a unit is one token; spaces inside it are not stripped.
TEST(Units, AUnitIsOneToken) {
  EXPECT_THROW(ParseQuantity("5 m m", Dimension::kLength, "x"), std::invalid_argument);
  EXPECT_THROW(ParseQuantity("6.75 i n", Dimension::kLength, "x"), std::invalid_argument);
  try {
    ParseQuantity("5 m m", Dimension::kLength, "step.height");
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("one token"), std::string::npos) << e.what();
  }
  EXPECT_DOUBLE_EQ(ParseQuantity("5 mm", Dimension::kLength, "x"), 0.005);
  EXPECT_DOUBLE_EQ(ParseQuantity("5mm", Dimension::kLength, "x"), 0.005);
  EXPECT_DOUBLE_EQ(ParseQuantity("2 N s/m", Dimension::kDamping, "x"), 2.0);
  EXPECT_DOUBLE_EQ(ParseQuantity("2 N*s/m", Dimension::kDamping, "x"), 2.0);
  EXPECT_DOUBLE_EQ(ParseQuantity("2 Ns/m", Dimension::kDamping, "x"), 2.0);
  EXPECT_DOUBLE_EQ(ParseQuantity("1 kg m^2", Dimension::kInertia, "x"), 1.0);
  EXPECT_THROW(ParseQuantity("2 N s / m", Dimension::kDamping, "x"), std::invalid_argument);
}

}  // namespace
}  // namespace stepsynth
