// Chi-square 95 % bands (chi_square.hpp).
#include "magcone/lab/chi_square.hpp"

#include <algorithm>
#include <cmath>

namespace magcone::lab {

namespace {

constexpr double kZ975 = 1.959963984540054;  // standard normal 97.5 % quantile

// 2.5 % and 97.5 % quantiles for dof 1 to 10.
constexpr double kTable[10][2] = {{0.000982069, 5.023886}, {0.0506356, 7.377759}, {0.2157953, 9.348404},
                                  {0.4844186, 11.143287}, {0.8312116, 12.832502}, {1.2373442, 14.449375},
                                  {1.6898692, 16.012764}, {2.1797307, 17.534546}, {2.7003895, 19.022768},
                                  {3.2469728, 20.483177}};

double wilson_hilferty(double k, double z) {
  const double a = 2.0 / (9.0 * k);
  return k * std::pow(std::max(0.0, 1.0 - a + z * std::sqrt(a)), 3);
}

}  // namespace

Band95 chi_square_band95(double dof) {
  const double k = std::max(1.0, dof);
  if (k <= 10.0 && k == std::floor(k)) {
    const auto i = static_cast<int>(k) - 1;
    return {kTable[i][0], kTable[i][1]};
  }
  return {wilson_hilferty(k, -kZ975), wilson_hilferty(k, kZ975)};
}

Band95 chi_square_mean_band95(double dof, std::size_t n) {
  const double m = static_cast<double>(std::max<std::size_t>(1, n));
  const Band95 b = chi_square_band95(dof * m);
  return {b.lo / m, b.hi / m};
}

}  // namespace magcone::lab
