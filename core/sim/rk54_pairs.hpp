// The coefficients of the explicit Runge-Kutta 5(4) pairs of Rk54Integrator
// (rk54_integrator.hpp), apart so that tests/core/sim/rk54_integrator_test.cpp
// can check their order conditions on the very numbers the integrator uses.
#pragma once

namespace stepsynth::rk54 {

// The two pairs' coefficients: stage nodes c, stage weights a, the 5th-order
// solution's weights (the last stage row, FSAL) and e, the difference of the
// 5th- and 4th-order weights (the local error estimate). Dormand-Prince's
// zero weights a72 and e2 are left out of its sums.
struct DormandPrince {
  static constexpr double c2 = 1.0 / 5, c3 = 3.0 / 10, c4 = 4.0 / 5, c5 = 8.0 / 9;
  static constexpr double a21 = 1.0 / 5;
  static constexpr double a31 = 3.0 / 40, a32 = 9.0 / 40;
  static constexpr double a41 = 44.0 / 45, a42 = -56.0 / 15, a43 = 32.0 / 9;
  static constexpr double a51 = 19372.0 / 6561, a52 = -25360.0 / 2187, a53 = 64448.0 / 6561, a54 = -212.0 / 729;
  static constexpr double a61 = 9017.0 / 3168, a62 = -355.0 / 33, a63 = 46732.0 / 5247, a64 = 49.0 / 176,
                          a65 = -5103.0 / 18656;
  static constexpr double a71 = 35.0 / 384, a72 = 0.0, a73 = 500.0 / 1113, a74 = 125.0 / 192,
                          a75 = -2187.0 / 6784, a76 = 11.0 / 84;
  static constexpr double e1 = 71.0 / 57600, e2 = 0.0, e3 = -71.0 / 16695, e4 = 71.0 / 1920,
                          e5 = -17253.0 / 339200, e6 = 22.0 / 525, e7 = -1.0 / 40;
};
// Dormand-Prince's six stages as arrays, for integrations that take a step
// of their own alongside a run's (the sensitivities' replay and variational
// segments, core/sensitivity/): nodes c, stage weights a (row i: the weights
// of stages 0..i-1) and the 5th-order solution's weights b.
struct DormandPrinceStages {
  static constexpr double c[6] = {0.0, DormandPrince::c2, DormandPrince::c3, DormandPrince::c4, DormandPrince::c5, 1.0};
  static constexpr double a[6][5] = {
      {},
      {DormandPrince::a21},
      {DormandPrince::a31, DormandPrince::a32},
      {DormandPrince::a41, DormandPrince::a42, DormandPrince::a43},
      {DormandPrince::a51, DormandPrince::a52, DormandPrince::a53, DormandPrince::a54},
      {DormandPrince::a61, DormandPrince::a62, DormandPrince::a63, DormandPrince::a64, DormandPrince::a65}};
  static constexpr double b[6] = {DormandPrince::a71, DormandPrince::a72, DormandPrince::a73,
                                  DormandPrince::a74, DormandPrince::a75, DormandPrince::a76};
};
// Dormand-Prince's continuous extension (Hairer's CONTD5 form).
namespace contd5 {
constexpr double d1 = -12715105075.0 / 11282082432.0, d3 = 87487479700.0 / 32700410799.0,
                 d4 = -10690763975.0 / 1880347072.0, d5 = 701980252875.0 / 199316789632.0,
                 d6 = -1453857185.0 / 822651844.0, d7 = 69997945.0 / 29380423.0;
}  // namespace contd5

// Tsitouras's pair (2011), to 16 digits. tests/core/sim/rk54_integrator_test.cpp
// checks its order conditions: 5 for the solution, 4 for the embedded
// solution and for the interpolant.
struct Tsitouras {
  static constexpr double c2 = 0.161, c3 = 0.327, c4 = 0.9, c5 = 0.9800255409045097;
  static constexpr double a21 = 0.161;
  static constexpr double a31 = -0.008480655492356989, a32 = 0.335480655492357;
  static constexpr double a41 = 2.897153057105493, a42 = -6.359448489975075, a43 = 4.3622954328695815;
  static constexpr double a51 = 5.325864828439257, a52 = -11.748883564062828, a53 = 7.4955393428898365,
                          a54 = -0.09249506636175525;
  static constexpr double a61 = 5.86145544294642, a62 = -12.92096931784711, a63 = 8.159367898576159,
                          a64 = -0.071584973281401, a65 = -0.028269050394068383;
  static constexpr double a71 = 0.09646076681806523, a72 = 0.01, a73 = 0.4798896504144996,
                          a74 = 1.379008574103742, a75 = -3.290069515436081, a76 = 2.324710524099774;
  static constexpr double e1 = -0.00178001105222577714, e2 = -0.0008164344596567469, e3 = 0.007880878010261995,
                          e4 = -0.1447110071732629, e5 = 0.5823571654525552, e6 = -0.45808210592918697,
                          e7 = 1.0 / 66;
};
// Tsitouras's interpolant: y(t0 + s h) = y0 + h sum_i b_i(s) k_i with
// b_i(s) = sum_j kTsitourasDense[i - 1][j - 1] s^j, j = 1..4 (b_i(1) = a7i).
constexpr double kTsitourasDense[7][4] = {
    {1.0, -2.763706197274826, 2.9132554618219126, -1.0530884977290216},
    {0.0, 0.13169999999999998, -0.2234, 0.1017},
    {0.0, 3.930296236894751, -5.941033872131505, 2.490627285651253},
    {0.0, -12.411077166933676, 30.338188630282318, -16.548102889244902},
    {0.0, 37.50931341651104, -88.1789048947664, 47.37952196281928},
    {0.0, -27.896526289197286, 65.09189467479368, -34.87065786149661},
    {0.0, 1.5, -4.0, 2.5},
};

}  // namespace stepsynth::rk54
