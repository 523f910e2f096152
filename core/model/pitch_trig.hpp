// cos and sin of the pitch, the last angle's kept per thread. One point of
// the sensitivities evaluates the right-hand side of up to 16 runs (the
// nominal and the moved ones, core/sensitivity/trajectory_sensitivity.cpp) at
// the same pitch, and a step's guards see its last stage's state: each run's
// own cache (SolveWorkspace::CosSin) misses where the angle last seen by
// another run hits. The angle is compared bit for bit, so a hit returns
// exactly what sincos would (the sign of a zero included).
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>

namespace stepsynth {

/// c = cos(theta), s = sin(theta), as glibc's sincos gives them.
inline void PitchCosSin(double theta, double& c, double& s) {
  struct Last {
    std::uint64_t bits = 0x7ff8000000000000ull;  // a NaN: no angle seen (a NaN angle is never a hit below)
    double c = 1.0, s = 0.0;
  };
  static thread_local Last last;
  std::uint64_t bits;
  std::memcpy(&bits, &theta, sizeof bits);
  if (bits != last.bits || theta != theta) {
    ::sincos(theta, &last.s, &last.c);
    last.bits = bits;
  }
  c = last.c, s = last.s;
}

}  // namespace stepsynth
