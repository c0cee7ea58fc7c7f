// WMM2025 field synthesis (wmm.hpp): geodetic -> geocentric, P_n^m = cos^m(phi') Q_n^m(sin phi')
// by the Schmidt recursion in n, the sums for B and dB/dt in one pass, rotation to geodetic NED.
#include "magcone/wmm.hpp"

#include <sstream>
#include <stdexcept>
#include <string>

namespace magcone {

namespace {

constexpr int N = kWmmMaxDegree;
constexpr double kReferenceRadius_km = 6371.2;           // a
constexpr double kWgs84SemiMajor_km = 6378.137;          // A
constexpr double kWgs84Flattening = 1.0 / 298.257223563;
constexpr double kWgs84E2 = kWgs84Flattening * (2.0 - kWgs84Flattening);

// Coefficients as dense [n][m] arrays and the recursion constants, built once from the table.
struct Model {
  double g[N + 1][N + 1] = {}, h[N + 1][N + 1] = {};
  double dg[N + 1][N + 1] = {}, dh[N + 1][N + 1] = {};
  // Q_n^m = ((2n - 1) x Q_{n-1}^m - k[n][m] Q_{n-2}^m) / l[n][m]  (Schmidt semi-normalised)
  double k[N + 1][N + 1] = {}, inv_l[N + 1][N + 1] = {};
  double q_mm[N + 1] = {};  // Q_m^m: 1, 1, then Q_{m-1}^{m-1} sqrt((2m - 1) / (2m))
};

Model build_model() {
  Model md;
  const WmmCoefficientTable& t = wmm2025_coefficients();
  for (int i = 0; i < t.count; ++i) {
    const WmmCoefficient& c = t.rows[i];
    md.g[c.n][c.m] = c.g_nT;
    md.h[c.n][c.m] = c.h_nT;
    md.dg[c.n][c.m] = c.g_rate_nT_per_yr;
    md.dh[c.n][c.m] = c.h_rate_nT_per_yr;
  }
  md.q_mm[0] = 1.0;
  md.q_mm[1] = 1.0;
  for (int m = 2; m <= N; ++m) md.q_mm[m] = md.q_mm[m - 1] * std::sqrt((2.0 * m - 1.0) / (2.0 * m));
  for (int m = 0; m <= N; ++m)
    for (int n = m + 1; n <= N; ++n) {
      md.k[n][m] = std::sqrt(double((n - 1) * (n - 1) - m * m));
      md.inv_l[n][m] = 1.0 / std::sqrt(double(n * n - m * m));
    }
  return md;
}

const Model& model() {
  static const Model md = build_model();  // thread-safe one-time initialisation
  return md;
}

std::string number(double v) {
  std::ostringstream s;
  s.precision(15);
  s << v;
  return s.str();
}

void check_range(const char* name, double value, double lo, double hi, const char* unit) {
  if (!(std::isfinite(value) && value >= lo && value <= hi))
    throw std::invalid_argument(std::string("wmm2025: ") + name + " must be in [" + number(lo) + ", " +
                                number(hi) + "]" + unit + ", got " + number(value));
}

}  // namespace

GeomagneticField wmm2025(double latitude_deg, double longitude_deg, double altitude_m, double decimal_year) {
  check_range("latitude_deg", latitude_deg, -90.0, 90.0, " deg");
  check_range("longitude_deg", longitude_deg, -180.0, 360.0, " deg");
  check_range("altitude_m", altitude_m, kWmmMinAltitude_m, kWmmMaxAltitude_m, " m");
  check_range("decimal_year", decimal_year, kWmm2025Epoch_yr, kWmm2025ValidUntil_yr, "");
  const Model& md = model();

  // Geodetic -> geocentric, cos(phi') = p / r and sin(phi') = z / r. At a pole p is ~4e-13 km,
  // not 0 (cos(rad(90)) = 6e-17); nothing below divides by it either way.
  const double phi = rad(latitude_deg), lambda = rad(longitude_deg), h_km = altitude_m / 1000.0;
  const double sin_phi = std::sin(phi), cos_phi = std::cos(phi);
  const double Rc_km = kWgs84SemiMajor_km / std::sqrt(1.0 - kWgs84E2 * sin_phi * sin_phi);
  const double p_km = (Rc_km + h_km) * cos_phi;
  const double z_km = (Rc_km * (1.0 - kWgs84E2) + h_km) * sin_phi;
  const double r_km = std::hypot(p_km, z_km);
  const double x = z_km / r_km;  // sin(phi')
  const double c = p_km / r_km;  // cos(phi') >= 0

  double cos_ml[N + 1], sin_ml[N + 1];
  cos_ml[0] = 1.0;
  sin_ml[0] = 0.0;
  const double cl = std::cos(lambda), sl = std::sin(lambda);
  for (int m = 1; m <= N; ++m) {
    cos_ml[m] = cos_ml[m - 1] * cl - sin_ml[m - 1] * sl;
    sin_ml[m] = sin_ml[m - 1] * cl + cos_ml[m - 1] * sl;
  }
  double ratio_pow[N + 1];  // (a/r)^(n+2)
  const double ratio = kReferenceRadius_km / r_km;
  ratio_pow[0] = ratio * ratio;
  for (int n = 1; n <= N; ++n) ratio_pow[n] = ratio_pow[n - 1] * ratio;

  // Geocentric components of B (main) and dB/dt (rate), nT and nT/yr.
  double Xp = 0.0, Yp = 0.0, Zp = 0.0, Xp_rate = 0.0, Yp_rate = 0.0, Zp_rate = 0.0;
  double c_pow = 1.0, c_pow_minus1 = 0.0;  // cos^m(phi'), cos^(m-1)(phi') (used for m >= 1)
  for (int m = 0; m <= N; ++m) {
    if (m > 0) {
      c_pow_minus1 = c_pow;
      c_pow *= c;
    }
    // Q_n^m and dQ_n^m/dx for n = m..N by the recursion; Q_{m-1}^m = 0.
    double q_prev = 0.0, dq_prev = 0.0, q = md.q_mm[m], dq = 0.0;
    for (int n = m; n <= N; ++n) {
      if (n > m) {
        const double q_next = ((2.0 * n - 1.0) * x * q - md.k[n][m] * q_prev) * md.inv_l[n][m];
        const double dq_next = ((2.0 * n - 1.0) * (q + x * dq) - md.k[n][m] * dq_prev) * md.inv_l[n][m];
        q_prev = q;
        dq_prev = dq;
        q = q_next;
        dq = dq_next;
      }
      if (n == 0) continue;
      const double P = c_pow * q;  // P_n^m(sin phi')
      // dP/dphi' = cos^(m-1)(phi') (cos^2(phi') Q' - m sin(phi') Q), and c Q' for m = 0.
      const double dP = m == 0 ? c * dq : c_pow_minus1 * (c * c * dq - m * x * q);
      const double P_over_c = c_pow_minus1 * q;  // P_n^m / cos(phi'), used with m >= 1 only
      const double w = ratio_pow[n];
      const double a_main = md.g[n][m] * cos_ml[m] + md.h[n][m] * sin_ml[m];
      const double b_main = md.g[n][m] * sin_ml[m] - md.h[n][m] * cos_ml[m];
      const double a_rate = md.dg[n][m] * cos_ml[m] + md.dh[n][m] * sin_ml[m];
      const double b_rate = md.dg[n][m] * sin_ml[m] - md.dh[n][m] * cos_ml[m];
      Xp -= w * a_main * dP;
      Zp -= w * (n + 1) * a_main * P;
      Xp_rate -= w * a_rate * dP;
      Zp_rate -= w * (n + 1) * a_rate * P;
      if (m > 0) {
        Yp += w * m * b_main * P_over_c;
        Yp_rate += w * m * b_rate * P_over_c;
      }
    }
  }

  // Time-adjusted coefficients g(t) = g + (t - t0) dg: B(t) = B_main + (t - t0) B_rate.
  const double dt_yr = decimal_year - kWmm2025Epoch_yr;
  Xp += dt_yr * Xp_rate;
  Yp += dt_yr * Yp_rate;
  Zp += dt_yr * Zp_rate;

  // Rotate by phi' - phi about the east axis into geodetic north, east, down.
  const double psi = std::atan2(z_km, p_km) - phi;
  const double cpsi = std::cos(psi), spsi = std::sin(psi);
  const Vec3 B_nT(Xp * cpsi - Zp * spsi, Yp, Xp * spsi + Zp * cpsi);
  const Vec3 B_rate_nT(Xp_rate * cpsi - Zp_rate * spsi, Yp_rate, Xp_rate * spsi + Zp_rate * cpsi);

  GeomagneticField f;
  f.field_ned_uT = B_nT / 1000.0;
  f.field_rate_ned_uT_per_yr = B_rate_nT / 1000.0;
  const Vec3& B = f.field_ned_uT;
  const Vec3& Bd = f.field_rate_ned_uT_per_yr;
  f.horizontal_uT = std::hypot(B.x(), B.y());
  f.magnitude_uT = std::hypot(f.horizontal_uT, B.z());
  f.inclination_deg = deg(std::atan2(B.z(), f.horizontal_uT));
  f.declination_deg = deg(std::atan2(B.y(), B.x()));
  // The Earth's field never vanishes (F > 20 uT everywhere in WMM's domain), so F > 0; H is
  // zero only exactly at a dip pole, where the rates of H and D are undefined.
  const double H = f.horizontal_uT, F = f.magnitude_uT;
  f.magnitude_rate_uT_per_yr = B.dot(Bd) / F;
  if (H > 0.0) {
    f.horizontal_rate_uT_per_yr = (B.x() * Bd.x() + B.y() * Bd.y()) / H;
    f.declination_rate_deg_per_yr = deg((B.x() * Bd.y() - B.y() * Bd.x()) / (H * H));
  }
  f.inclination_rate_deg_per_yr = deg((H * Bd.z() - B.z() * f.horizontal_rate_uT_per_yr) / (F * F));
  return f;
}

double decimal_year(int year, int month, int day) {
  const bool leap = (year % 4 == 0 && year % 100 != 0) || year % 400 == 0;
  static const int kDaysInMonth[12] = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  if (month < 1 || month > 12)
    throw std::invalid_argument("decimal_year: month must be in [1, 12], got " + std::to_string(month));
  const int month_days = kDaysInMonth[month - 1] + (month == 2 && leap ? 1 : 0);
  if (day < 1 || day > month_days)
    throw std::invalid_argument("decimal_year: day must be in [1, " + std::to_string(month_days) + "] for " +
                                std::to_string(year) + "-" + std::to_string(month) + ", got " +
                                std::to_string(day));
  int day_of_year = day;
  for (int i = 1; i < month; ++i) day_of_year += kDaysInMonth[i - 1] + (i == 2 && leap ? 1 : 0);
  return year + (day_of_year - 1) / (leap ? 366.0 : 365.0);
}

}  // namespace magcone
