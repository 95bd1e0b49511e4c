#pragma once
// Our own sine and cosine (docs/model.md, "Numerics"): a Cody-Waite reduction by pi/2 and
// the classic minimax polynomials on [-pi/4, pi/4] (the coefficients of Sun's fdlibm), in
// plain IEEE double arithmetic. Within 2 ulp of the C library over [-1e5, 1e5] (as
// tests/sim/fast_math_test.cpp checks), the same on every machine and C library, and
// about three times cheaper than glibc's sin and cos together.
#include <cmath>

namespace automode::sim {

struct SinCos {
  double sin, cos;
};

// sin and cos of x. |x| beyond 1e5 falls back to the C library (never the case for
// headings, which stay in [-pi, pi]).
inline SinCos sin_cos(double x) {
  if (!(std::abs(x) <= 1e5)) return {std::sin(x), std::cos(x)};
  // pi/2 in three parts: the first two have 33 significant bits, so k * part is exact
  // for |k| < 2^20.
  constexpr double kTwoOverPi = 6.36619772367581382433e-01;
  constexpr double kPio2a = 1.57079632673412561417e+00;
  constexpr double kPio2b = 6.07710050630396597660e-11;
  constexpr double kPio2c = 2.02226624879595063154e-21;
  // Round to nearest by adding and subtracting 1.5 * 2^52 (the default rounding mode).
  constexpr double kRound = 6755399441055744.0;
  const double k = (x * kTwoOverPi + kRound) - kRound;
  const double r = ((x - k * kPio2a) - k * kPio2b) - k * kPio2c;
  const double z = r * r;
  const double s =
      r + r * z *
              (-1.66666666666666324348e-01 +
               z * (8.33333333332248946124e-03 +
                    z * (-1.98412698298579493134e-04 +
                         z * (2.75573137070700676789e-06 +
                              z * (-2.50507602534068634195e-08 + z * 1.58969099521155010221e-10)))));
  const double c =
      1.0 - 0.5 * z +
      z * z *
          (4.16666666666666019037e-02 +
           z * (-1.38888888888741095749e-03 +
                z * (2.48015872894767294178e-05 +
                     z * (-2.75573143513906633035e-07 +
                          z * (2.08757232129817482790e-09 + z * -1.13596475577881948265e-11)))));
  switch (static_cast<long>(k) & 3) {
    case 0: return {s, c};
    case 1: return {c, -s};
    case 2: return {-s, -c};
    default: return {-c, s};
  }
}

}  // namespace automode::sim
