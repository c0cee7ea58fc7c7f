// The 95 % bands the consistency plots draw. A consistent filter's NEES (6 states) and NIS
// (3 axes) are chi-square with k = 6 and k = 3 degrees of freedom; the mean of N
// independent such samples is chi-square(N k) / N. Quantiles: exact (tabulated) for
// k <= 10, the Wilson-Hilferty cube-root approximation above (within 0.6 % at k = 11, 0.1 %
// at k = 30: the mean of N samples has k = 3N or 6N), x_p = k (1 - 2/(9k) + z_p sqrt(2/(9k)))^3.
#pragma once

#include <cstddef>

namespace magcone::lab {

struct Band95 {
  double lo = 0.0, hi = 0.0;  // 2.5 % and 97.5 % quantiles
};

// The band holding 95 % of chi-square(dof) samples; dof >= 1.
Band95 chi_square_band95(double dof);
// The band holding 95 % of means of n independent chi-square(dof) samples (n >= 1).
Band95 chi_square_mean_band95(double dof, std::size_t n);

}  // namespace magcone::lab
