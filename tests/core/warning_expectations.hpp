// A test helper that fails a test on any warning it did not expect
// (Result::warnings): physics tests must not pass on a run that quietly fell
// back to a rule it could not justify.
#pragma once

#include <initializer_list>

#include <gtest/gtest.h>

#include "core/sim/result.hpp"

namespace stepsynth::testing {

/// Adds a failure for every warning of `r` whose kind is not in `allowed`.
inline void ExpectOnlyWarnings(const Result& r, std::initializer_list<WarningKind> allowed = {}) {
  for (const Warning& w : r.warnings) {
    bool ok = false;
    for (WarningKind a : allowed) ok = ok || a == w.kind;
    EXPECT_TRUE(ok) << "unexpected warning " << ToString(w.kind) << " x" << w.count << " (first at t = "
                    << w.first_time_s << " s): " << w.message;
  }
}

/// A fixture whose tests call Check(r) on every result they simulate.
class NoUnexpectedWarnings : public ::testing::Test {
 protected:
  void Check(const Result& r, std::initializer_list<WarningKind> allowed = {}) { ExpectOnlyWarnings(r, allowed); }
};

}  // namespace stepsynth::testing
