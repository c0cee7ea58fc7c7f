// World Magnetic Model WMM2025 (NOAA/NCEI and BGS), degree and order N = 12, epoch
// t0 = 2025.0, valid 2025.0-2030.0. Coefficients: assets/wmm/WMM2025.COF, embedded at build
// time (the core reads no files: the same core runs in the browser).
//   V(r, phi', lambda, t) = a sum_{n=1..N} (a/r)^(n+1) sum_{m=0..n}
//                           [g_n^m(t) cos(m lambda) + h_n^m(t) sin(m lambda)] P_n^m(sin phi'),
//   g_n^m(t) = g_n^m + (t - t0) dg_n^m,  h_n^m(t) = h_n^m + (t - t0) dh_n^m,  a = 6371.2 km,
//   P_n^m: Schmidt semi-normalised associated Legendre functions.
// Geodetic (phi, h) to geocentric (phi', r) on WGS-84 (A = 6378.137 km, f = 1/298.257223563,
// e^2 = f (2 - f)):
//   R_c = A / sqrt(1 - e^2 sin^2 phi),  p = (R_c + h) cos phi,  z = (R_c (1 - e^2) + h) sin phi,
//   r = sqrt(p^2 + z^2),  phi' = atan2(z, p).
// B = -grad V in geocentric north, east, down:
//   X' = -(1/r) dV/dphi',  Y' = -1/(r cos phi') dV/dlambda,  Z' = dV/dr;
// rotated into geodetic north, east, down (the nav frame at that point):
//   X = X' cos(phi' - phi) - Z' sin(phi' - phi),  Y = Y',  Z = X' sin(phi' - phi) + Z' cos(phi' - phi);
//   H = sqrt(X^2 + Y^2),  F = sqrt(H^2 + Z^2),  I = atan2(Z, H),  D = atan2(Y, X).
// The field is linear in (g, h), so dB/dt is the same sum over (dg, dh). With
// P_n^m = cos^m(phi') Q_n^m(sin phi'), P_n^m / cos phi' = cos^(m-1)(phi') Q_n^m has no division:
// at the geographic poles only the m = 1 terms of Y' remain, the limit the WMM report's special
// pole summation computes, and X, Y are those of the meridian lambda.
#pragma once

#include "magcone/conventions.hpp"

namespace magcone {

constexpr int kWmmMaxDegree = 12;
constexpr double kWmm2025Epoch_yr = 2025.0;
constexpr double kWmm2025ValidUntil_yr = 2030.0;
constexpr double kWmmMinAltitude_m = -1000.0;    // WMM's stated vertical domain
constexpr double kWmmMaxAltitude_m = 850000.0;

struct GeomagneticField {
  Vec3 field_ned_uT = Vec3::Zero();        // (X, Y, Z): north, east, down at the point
  double magnitude_uT = 0.0;               // F
  double horizontal_uT = 0.0;              // H
  double inclination_deg = 0.0;            // I, positive when the field points down
  double declination_deg = 0.0;            // D, positive east of true north
  // Secular variation (time derivatives from dg, dh):
  Vec3 field_rate_ned_uT_per_yr = Vec3::Zero();
  double magnitude_rate_uT_per_yr = 0.0;   // (X X' + Y Y' + Z Z') / F
  double horizontal_rate_uT_per_yr = 0.0;  // (X X' + Y Y') / H
  double inclination_rate_deg_per_yr = 0.0;  // (H Z' - Z H') / F^2
  double declination_rate_deg_per_yr = 0.0;  // (X Y' - Y X') / H^2
};

// The field at geodetic latitude, longitude, height above the WGS-84 ellipsoid and date.
// Throws std::invalid_argument (naming the parameter, its value and the allowed range) for a
// non-finite value or one outside latitude [-90, 90] deg, longitude [-180, 360] deg,
// altitude [-1000, 850000] m, date [2025.0, 2030.0].
GeomagneticField wmm2025(double latitude_deg, double longitude_deg, double altitude_m, double decimal_year);

// year + (day of year - 1) / (days in year), Gregorian leap years, as NOAA's software counts
// it (0h UTC of that day). Throws std::invalid_argument for a month or day that does not exist.
double decimal_year(int year, int month, int day);

// One line of the coefficient file: degree n, order m, g and h (nT) at the epoch and their
// yearly rates (nT/yr).
struct WmmCoefficient {
  int n, m;
  double g_nT, h_nT, g_rate_nT_per_yr, h_rate_nT_per_yr;
};

struct WmmCoefficientTable {
  const char* model_name;     // header of the file, e.g. "WMM-2025"
  double epoch_yr;
  const char* release_date;   // as in the header, e.g. "11/13/2024"
  const WmmCoefficient* rows; // n = 1..N, m = 0..n, in the file's order
  int count;                  // N (N + 3) / 2 = 90
};

// The table embedded from assets/wmm/WMM2025.COF (defined in the generated source).
const WmmCoefficientTable& wmm2025_coefficients();

}  // namespace magcone
