// The Ipopt application every solve shares (optimize/ipopt_application.hpp):
// the defaults initialise; a refused option is an error, not a crash; the
// status names are Ipopt's.
#include "optimize/ipopt_application.hpp"

#include <string>

#include <gtest/gtest.h>

namespace stepsynth::optimize {
namespace {

TEST(IpoptApplication, TheDefaultSettingsInitialise) {
  std::string error;
  EXPECT_TRUE(Ipopt::IsValid(MakeIpoptApplication(IpoptSettings{}, &error))) << error;
  IpoptSettings pushed;
  pushed.bound_push = 1e-6;
  EXPECT_TRUE(Ipopt::IsValid(MakeIpoptApplication(pushed, &error))) << error;
}

TEST(IpoptApplication, ARefusedOptionIsAnError) {
  IpoptSettings bad;
  bad.tol = -1.0;  // Ipopt's tol must be > 0
  std::string error;
  EXPECT_FALSE(Ipopt::IsValid(MakeIpoptApplication(bad, &error)));
  EXPECT_EQ(error, "ipopt: an option was rejected");
}

TEST(IpoptApplication, StatusNamesAreIpopts) {
  EXPECT_STREQ(IpoptStatusName(Ipopt::Solve_Succeeded), "Solve_Succeeded");
  EXPECT_STREQ(IpoptStatusName(Ipopt::User_Requested_Stop), "User_Requested_Stop");
  EXPECT_STREQ(IpoptStatusName(Ipopt::Restoration_Failed), "Restoration_Failed");
  EXPECT_STREQ(IpoptStatusName(12345), "unknown ApplicationReturnStatus");
}

}  // namespace
}  // namespace stepsynth::optimize
