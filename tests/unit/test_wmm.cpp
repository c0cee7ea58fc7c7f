// WMM2025 (wmm.hpp): NOAA's published test values, the embedded table against the asset file,
// input validation, decimal years, the field's own consistency, the poles and secular variation.
// The comparison with an independent implementation at many points is tests/wmm (magvar).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "magcone/conventions.hpp"
#include "magcone/rng.hpp"
#include "magcone/wmm.hpp"

namespace magcone {
namespace {

// NOAA/NCEI's WMM2025 test values (WMM2025_TEST_VALUES.txt of WMM2025COF.zip, the same points as
// the WMM2025 technical report's test table): height above the WGS-84 ellipsoid; fields rounded
// to 0.1 nT (nT/yr), angles to 0.01 deg (deg/yr). Copied from the third-party copy in
// github.com/Mayitzin/ahrs, ahrs/utils/WMM2025/WMM2025_TEST_VALUES.txt.
struct NoaaTestValue {
  double year, h_km, lat_deg, lon_deg;
  double X, Y, Z, H, F, I, D;              // nT, deg
  double Xd, Yd, Zd, Hd, Fd, Id, Dd;       // nT/yr, deg/yr
};
const NoaaTestValue kNoaa[] = {
    {2025.0, 0.0, 80.0, 0.0, 6521.6, 145.9, 54791.5, 6523.2, 55178.5, 83.21, 1.28, -8.3, 59.5, 31.1, -7.0, 30.1, 0.01, 0.52},
    {2025.0, 0.0, 0.0, 120.0, 39677.8, -109.6, -10580.2, 39677.9, 41064.3, -14.93, -0.16, 9.5, -23.1, 79.4, 9.6, -11.2, 0.11, -0.03},
    {2025.0, 0.0, -80.0, 240.0, 6117.5, 15751.9, -52022.5, 16898.1, 54698.2, -72.00, 68.78, 33.3, -8.6, 95.5, 4.0, -89.6, 0.03, -0.12},
    {2025.0, 100.0, 80.0, 0.0, 6216.0, 92.4, 52598.8, 6216.7, 52964.9, 83.26, 0.85, -7.7, 56.5, 28.7, -6.9, 27.6, 0.01, 0.52},
    {2025.0, 100.0, 0.0, 120.0, 37688.6, -96.2, -10152.1, 37688.7, 39032.1, -15.08, -0.15, 9.2, -21.0, 72.9, 9.2, -10.0, 0.11, -0.03},
    {2025.0, 100.0, -80.0, 240.0, 5907.6, 14780.3, -49540.7, 15917.1, 52035.0, -72.19, 68.21, 30.6, -8.0, 89.2, 3.9, -83.8, 0.03, -0.11},
    {2027.5, 0.0, 80.0, 0.0, 6500.8, 294.5, 54869.4, 6507.5, 55253.9, 83.24, 2.59, -8.3, 59.5, 31.1, -5.6, 30.3, 0.01, 0.53},
    {2027.5, 0.0, 0.0, 120.0, 39701.6, -167.4, -10381.8, 39702.0, 41036.9, -14.65, -0.24, 9.5, -23.1, 79.4, 9.6, -10.7, 0.11, -0.03},
    {2027.5, 0.0, -80.0, 240.0, 6200.7, 15730.3, -51783.7, 16908.3, 54474.2, -71.92, 68.49, 33.3, -8.6, 95.5, 4.2, -89.5, 0.04, -0.12},
    {2027.5, 100.0, 80.0, 0.0, 6196.7, 233.8, 52670.5, 6201.1, 53034.3, 83.29, 2.16, -7.7, 56.5, 28.7, -5.6, 27.8, 0.01, 0.52},
    {2027.5, 100.0, 0.0, 120.0, 37711.5, -148.7, -9969.8, 37711.8, 39007.4, -14.81, -0.23, 9.2, -21.0, 72.9, 9.3, -9.7, 0.11, -0.03},
    {2027.5, 100.0, -80.0, 240.0, 5984.0, 14760.1, -49317.7, 15927.0, 51825.7, -72.10, 67.93, 30.6, -8.0, 89.2, 4.0, -83.7, 0.03, -0.11},
};

// Half the table's last digit, plus room for round-off: a correct model cannot miss by more.
constexpr double kHalfTenth_nT = 0.05 + 1e-6;
constexpr double kHalfHundredth_deg = 0.005 + 1e-6;

TEST(Wmm, MatchesNoaaPublishedTestValues) {
  for (const NoaaTestValue& t : kNoaa) {
    const GeomagneticField f = wmm2025(t.lat_deg, t.lon_deg, t.h_km * 1000.0, t.year);
    const Vec3 B_nT = 1000.0 * f.field_ned_uT;
    const Vec3 Bd_nT = 1000.0 * f.field_rate_ned_uT_per_yr;
    SCOPED_TRACE(testing::Message() << t.year << " " << t.h_km << " km " << t.lat_deg << " " << t.lon_deg);
    EXPECT_NEAR(B_nT.x(), t.X, kHalfTenth_nT);
    EXPECT_NEAR(B_nT.y(), t.Y, kHalfTenth_nT);
    EXPECT_NEAR(B_nT.z(), t.Z, kHalfTenth_nT);
    EXPECT_NEAR(1000.0 * f.horizontal_uT, t.H, kHalfTenth_nT);
    EXPECT_NEAR(1000.0 * f.magnitude_uT, t.F, kHalfTenth_nT);
    EXPECT_NEAR(f.inclination_deg, t.I, kHalfHundredth_deg);
    EXPECT_NEAR(f.declination_deg, t.D, kHalfHundredth_deg);
    EXPECT_NEAR(Bd_nT.x(), t.Xd, kHalfTenth_nT);
    EXPECT_NEAR(Bd_nT.y(), t.Yd, kHalfTenth_nT);
    EXPECT_NEAR(Bd_nT.z(), t.Zd, kHalfTenth_nT);
    EXPECT_NEAR(1000.0 * f.horizontal_rate_uT_per_yr, t.Hd, kHalfTenth_nT);
    EXPECT_NEAR(1000.0 * f.magnitude_rate_uT_per_yr, t.Fd, kHalfTenth_nT);
    EXPECT_NEAR(f.inclination_rate_deg_per_yr, t.Id, kHalfHundredth_deg);
    EXPECT_NEAR(f.declination_rate_deg_per_yr, t.Dd, kHalfHundredth_deg);
  }
}

TEST(Wmm, EmbeddedTableEqualsTheAssetFile) {
  const WmmCoefficientTable& t = wmm2025_coefficients();
  EXPECT_STREQ(t.model_name, "WMM-2025");
  EXPECT_STREQ(t.release_date, "11/13/2024");
  EXPECT_EQ(t.epoch_yr, kWmm2025Epoch_yr);
  ASSERT_EQ(t.count, kWmmMaxDegree * (kWmmMaxDegree + 3) / 2);

  std::ifstream in(std::string(MAGCONE_ASSETS_DIR) + "/wmm/WMM2025.COF");
  ASSERT_TRUE(in) << "assets/wmm/WMM2025.COF";
  std::string line;
  std::getline(in, line);
  EXPECT_NE(line.find("WMM-2025"), std::string::npos) << line;
  for (int i = 0; i < t.count; ++i) {
    ASSERT_TRUE(std::getline(in, line)) << "row " << i;
    std::istringstream s(line);
    WmmCoefficient c{};
    s >> c.n >> c.m >> c.g_nT >> c.h_nT >> c.g_rate_nT_per_yr >> c.h_rate_nT_per_yr;
    ASSERT_TRUE(s) << line;
    EXPECT_EQ(t.rows[i].n, c.n) << line;
    EXPECT_EQ(t.rows[i].m, c.m) << line;
    EXPECT_EQ(t.rows[i].g_nT, c.g_nT) << line;  // the same decimal text: the same double
    EXPECT_EQ(t.rows[i].h_nT, c.h_nT) << line;
    EXPECT_EQ(t.rows[i].g_rate_nT_per_yr, c.g_rate_nT_per_yr) << line;
    EXPECT_EQ(t.rows[i].h_rate_nT_per_yr, c.h_rate_nT_per_yr) << line;
  }
  ASSERT_TRUE(std::getline(in, line));
  EXPECT_EQ(line.find_first_not_of('9'), std::string::npos) << "terminator: " << line;
  // The dipole, as published.
  EXPECT_EQ(t.rows[0].g_nT, -29351.8);
  EXPECT_EQ(t.rows[1].h_nT, 4545.4);
}

// The message must name the parameter, its value and the range.
void expect_rejected(double lat, double lon, double alt_m, double year, const std::string& name,
                     const std::string& value, const std::string& range) {
  try {
    wmm2025(lat, lon, alt_m, year);
    ADD_FAILURE() << name << " = " << value << " accepted";
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(name), std::string::npos) << msg;
    EXPECT_NE(msg.find(value), std::string::npos) << msg;
    EXPECT_NE(msg.find(range), std::string::npos) << msg;
  }
}

TEST(Wmm, RejectsNonFiniteAndOutOfDomainInputs) {
  const double nan = std::nan(""), inf = INFINITY;
  expect_rejected(90.5, 0, 0, 2026, "latitude_deg", "90.5", "[-90, 90]");
  expect_rejected(-91, 0, 0, 2026, "latitude_deg", "-91", "[-90, 90]");
  expect_rejected(nan, 0, 0, 2026, "latitude_deg", "nan", "[-90, 90]");
  expect_rejected(0, -180.25, 0, 2026, "longitude_deg", "-180.25", "[-180, 360]");
  expect_rejected(0, 360.5, 0, 2026, "longitude_deg", "360.5", "[-180, 360]");
  expect_rejected(0, inf, 0, 2026, "longitude_deg", "inf", "[-180, 360]");
  expect_rejected(0, 0, -1001, 2026, "altitude_m", "-1001", "[-1000, 850000]");
  expect_rejected(0, 0, 850001, 2026, "altitude_m", "850001", "[-1000, 850000]");
  expect_rejected(0, 0, -inf, 2026, "altitude_m", "-inf", "[-1000, 850000]");
  expect_rejected(0, 0, 0, 2024.999, "decimal_year", "2024.999", "[2025, 2030]");
  expect_rejected(0, 0, 0, 2030.0001, "decimal_year", "2030.0001", "[2025, 2030]");
  expect_rejected(0, 0, 0, nan, "decimal_year", "nan", "[2025, 2030]");
  // The edges of the domain are accepted.
  for (double lat : {-90.0, 90.0})
    for (double lon : {-180.0, 360.0})
      for (double alt : {-1000.0, 850000.0})
        for (double year : {2025.0, 2030.0}) EXPECT_NO_THROW(wmm2025(lat, lon, alt, year));
}

TEST(Wmm, DecimalYearCountsLeapYears) {
  EXPECT_EQ(decimal_year(2025, 1, 1), 2025.0);
  EXPECT_DOUBLE_EQ(decimal_year(2025, 12, 31), 2025.0 + 364.0 / 365.0);
  EXPECT_DOUBLE_EQ(decimal_year(2028, 12, 31), 2028.0 + 365.0 / 366.0);  // leap
  EXPECT_DOUBLE_EQ(decimal_year(2028, 3, 1), 2028.0 + 60.0 / 366.0);
  EXPECT_DOUBLE_EQ(decimal_year(2027, 3, 1), 2027.0 + 59.0 / 365.0);
  EXPECT_DOUBLE_EQ(decimal_year(2027, 7, 2), 2027.0 + 182.0 / 365.0);
  EXPECT_DOUBLE_EQ(decimal_year(2000, 3, 1), 2000.0 + 60.0 / 366.0);  // 400-year rule: leap
  EXPECT_DOUBLE_EQ(decimal_year(2100, 3, 1), 2100.0 + 59.0 / 365.0);  // 100-year rule: not
  EXPECT_NO_THROW(decimal_year(2028, 2, 29));
  EXPECT_THROW(decimal_year(2027, 2, 29), std::invalid_argument);
  EXPECT_THROW(decimal_year(2100, 2, 29), std::invalid_argument);
  EXPECT_THROW(decimal_year(2026, 4, 31), std::invalid_argument);
  EXPECT_THROW(decimal_year(2026, 0, 1), std::invalid_argument);
  EXPECT_THROW(decimal_year(2026, 13, 1), std::invalid_argument);
  EXPECT_THROW(decimal_year(2026, 1, 0), std::invalid_argument);
  try {
    decimal_year(2026, 13, 1);
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("month"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("13"), std::string::npos) << e.what();
  }
}

TEST(Wmm, DerivedElementsAgreeWithTheVectorAndTheConventions) {
  Rng rng(2025);
  for (int i = 0; i < 2000; ++i) {
    const double lat = deg(std::asin(rng.uniform(-1.0, 1.0)));
    const double lon = rng.uniform(-180.0, 360.0);
    const double alt = rng.uniform(kWmmMinAltitude_m, kWmmMaxAltitude_m);
    const double year = rng.uniform(2025.0, 2030.0);
    const GeomagneticField f = wmm2025(lat, lon, alt, year);
    const Vec3& B = f.field_ned_uT;
    SCOPED_TRACE(testing::Message() << lat << " " << lon << " " << alt << " " << year);
    EXPECT_NEAR(f.magnitude_uT, B.norm(), 1e-12);
    EXPECT_NEAR(f.horizontal_uT, B.head<2>().norm(), 1e-12);
    EXPECT_NEAR(f.inclination_deg, deg(std::atan2(B.z(), B.head<2>().norm())), 1e-12);
    EXPECT_NEAR(f.declination_deg, deg(std::atan2(B.y(), B.x())), 1e-12);
    // The project's T_nav = B (cos I cos D, cos I sin D, sin I) gives the vector back.
    EXPECT_LT((field_nav_from_angles(f.magnitude_uT, rad(f.inclination_deg), rad(f.declination_deg)) - B).norm(),
              1e-9);
    // WMM's domain: the main field is between about 20 and 70 uT at the surface, weaker above.
    EXPECT_GT(f.magnitude_uT, 5.0);
    EXPECT_LT(f.magnitude_uT, 70.0);
  }
  // Longitude is periodic: 240 and -120 are the same meridian.
  const GeomagneticField a = wmm2025(-33.0, 240.0, 5000.0, 2026.3), b = wmm2025(-33.0, -120.0, 5000.0, 2026.3);
  EXPECT_LT((a.field_ned_uT - b.field_ned_uT).norm(), 1e-9);
}

TEST(Wmm, FieldIsContinuousAtTheGeographicPoles) {
  for (double pole : {90.0, -90.0}) {
    const double s = pole > 0 ? 1.0 : -1.0;
    Vec3 horizontal_ecef_ref = Vec3::Zero();
    for (double lon : {0.0, 37.0, 123.0, -150.0, 300.0}) {
      const GeomagneticField at = wmm2025(pole, lon, 20000.0, 2027.0);
      const GeomagneticField near = wmm2025(pole - s * 1e-7, lon, 20000.0, 2027.0);  // about 1 cm away
      SCOPED_TRACE(testing::Message() << "pole " << pole << " lon " << lon);
      EXPECT_LT((at.field_ned_uT - near.field_ned_uT).norm(), 1e-6);
      EXPECT_TRUE(at.field_ned_uT.allFinite());
      // At the pole "north" and "east" are those of meridian lon; the horizontal field in
      // Earth-fixed axes must not depend on which meridian was used. North along meridian
      // lon points to -s (cos lon, sin lon, 0) there, east to (-sin lon, cos lon, 0).
      const double cl = std::cos(rad(lon)), sl = std::sin(rad(lon));
      const Vec3 north_ecef(-s * cl, -s * sl, 0.0), east_ecef(-sl, cl, 0.0);
      const Vec3 h_ecef = at.field_ned_uT.x() * north_ecef + at.field_ned_uT.y() * east_ecef;
      if (lon == 0.0) horizontal_ecef_ref = h_ecef;
      EXPECT_LT((h_ecef - horizontal_ecef_ref).norm(), 1e-9);
      EXPECT_GT(at.horizontal_uT, 0.5);  // the geographic poles are not dip poles
      EXPECT_NEAR(at.field_ned_uT.z(), wmm2025(pole, 0.0, 20000.0, 2027.0).field_ned_uT.z(), 1e-9);
    }
  }
}

TEST(Wmm, SecularVariationIsLinearInTime) {
  Rng rng(77);
  for (int i = 0; i < 200; ++i) {
    const double lat = rng.uniform(-90.0, 90.0), lon = rng.uniform(-180.0, 180.0), alt = rng.uniform(0.0, 1e5);
    const GeomagneticField f0 = wmm2025(lat, lon, alt, 2025.0);
    const GeomagneticField f5 = wmm2025(lat, lon, alt, 2030.0);
    const GeomagneticField fm = wmm2025(lat, lon, alt, 2026.75);
    SCOPED_TRACE(testing::Message() << lat << " " << lon << " " << alt);
    // The rate is the same at any date and equals the difference over the five years / 5.
    EXPECT_LT((f0.field_rate_ned_uT_per_yr - f5.field_rate_ned_uT_per_yr).norm(), 1e-12);
    EXPECT_LT(((f5.field_ned_uT - f0.field_ned_uT) / 5.0 - f0.field_rate_ned_uT_per_yr).norm(), 1e-11);
    EXPECT_LT((fm.field_ned_uT - (f0.field_ned_uT + 1.75 * f0.field_rate_ned_uT_per_yr)).norm(), 1e-11);
    // The rates of the derived elements are their derivatives (central difference).
    const GeomagneticField a = wmm2025(lat, lon, alt, 2027.0 - 1e-3), b = wmm2025(lat, lon, alt, 2027.0 + 1e-3);
    const GeomagneticField c = wmm2025(lat, lon, alt, 2027.0);
    EXPECT_NEAR((b.magnitude_uT - a.magnitude_uT) / 2e-3, c.magnitude_rate_uT_per_yr, 1e-6);
    EXPECT_NEAR((b.horizontal_uT - a.horizontal_uT) / 2e-3, c.horizontal_rate_uT_per_yr, 1e-6);
    EXPECT_NEAR((b.inclination_deg - a.inclination_deg) / 2e-3, c.inclination_rate_deg_per_yr, 1e-6);
    EXPECT_NEAR(wrap_pi(rad(b.declination_deg - a.declination_deg)) / rad(1.0) / 2e-3, c.declination_rate_deg_per_yr,
                1e-4);
  }
  // The field does change: about 100 nT/yr somewhere, so a dropped dg/dh would be caught.
  EXPECT_GT(wmm2025(-80.0, 240.0, 0.0, 2025.0).field_rate_ned_uT_per_yr.norm(), 0.09);
}

}  // namespace
}  // namespace magcone
