// Recording files (recording_io.hpp): each format's axis, sign and unit mapping into the
// core's convention (FRD body, NED nav, rad/s, m/s^2 specific force, uT), the held
// magnetometer rule, and every bad-input path with a message naming the file, the line and
// the column (or the missing column). Every file is a tiny synthetic one written into a
// per-test temporary folder.
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "magcone/conventions.hpp"
#include "magcone/io/recording_io.hpp"

namespace fs = std::filesystem;

namespace magcone {
namespace {

using io::load_recording;
using io::RecordingError;
using io::RecordingFormat;
using io::RecordingLoadOptions;

constexpr double kG = kStandardGravity_m_s2;

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

void expect_vec(const Vec3& got, const Vec3& want, double tol, const std::string& what) {
  EXPECT_LE((got - want).cwiseAbs().maxCoeff(), tol) << what << ": got " << got.transpose() << ", want " << want.transpose();
}

void expect_mat(const Mat3& got, const Mat3& want, double tol, const std::string& what) {
  EXPECT_LE((got - want).cwiseAbs().maxCoeff(), tol) << what << ":\ngot\n" << got << "\nwant\n" << want;
}

const std::string kBroadHeader =
    "t_s,gyr_x_rad_s,gyr_y_rad_s,gyr_z_rad_s,acc_x_m_s2,acc_y_m_s2,acc_z_m_s2,mag_x_uT,mag_y_uT,mag_z_uT,q_w,q_x,q_y,q_z,"
    "movement\n";
const std::string kXioHeader =
    "Time (s),Gyroscope X (deg/s),Gyroscope Y (deg/s),Gyroscope Z (deg/s),Accelerometer X (g),Accelerometer Y (g),"
    "Accelerometer Z (g),Magnetometer X (uT),Magnetometer Y (uT),Magnetometer Z (uT)\n";
const std::string kImuHeader = "t_s,acc_x_g,acc_y_g,acc_z_g,gyr_x_deg_s,gyr_y_deg_s,gyr_z_deg_s\n";
const std::string kMagHeader = "t_s,mag_x_gauss,mag_y_gauss,mag_z_gauss\n";
const std::string kGenericHeader = "t_s,gyr_x_rad_s,gyr_y_rad_s,gyr_z_rad_s,acc_x_m_s2,acc_y_m_s2,acc_z_m_s2,mag_x_uT,mag_y_uT,mag_z_uT\n";

class RecordingIo : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("magcone-rec-" + std::string(info->test_suite_name()) + "-" + info->name() + "-" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }

  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  std::string write(const std::string& name, const std::string& text) const {
    const fs::path p = dir_ / name;
    fs::create_directories(p.parent_path());
    std::ofstream(p, std::ios::binary) << text;
    return p.string();
  }

  // The message of the RecordingError that loading throws ("" and a failure otherwise).
  static std::string error_of(const std::string& p, RecordingFormat f, const RecordingLoadOptions& o = {}) {
    try {
      load_recording(p, f, o);
    } catch (const RecordingError& e) {
      return e.what();
    } catch (const std::exception& e) {
      ADD_FAILURE() << "not a RecordingError: " << e.what();
      return "";
    }
    ADD_FAILURE() << p << " loaded without an error";
    return "";
  }

  // Asserts that the error names the file, "file:LINE: column COL (NAME)" and a reason.
  void expect_error_at(const std::string& p, RecordingFormat f, int line, int col, const std::string& name,
                       const std::string& reason) const {
    expect_error_at(p, p, f, line, col, name, reason);
  }
  // The same when the file named (shown) is not the path loaded (sunsided: a folder).
  void expect_error_at(const std::string& p, const std::string& shown, RecordingFormat f, int line, int col,
                       const std::string& name, const std::string& reason) const {
    const std::string msg = error_of(p, f);
    const std::string at = shown + ":" + std::to_string(line) + ": column " + std::to_string(col) + " (" + name + ")";
    EXPECT_TRUE(contains(msg, at)) << "message: " << msg << "\nexpected it to contain: " << at;
    EXPECT_TRUE(contains(msg, reason)) << "message: " << msg << "\nexpected it to contain: " << reason;
  }

  fs::path dir_;
};

// ---------------------------------------------------------------------------------------
// broad: sensor z up when level (x, y, z) -> FRD (x, -y, -z); q rotates sensor -> ENU.

// A unit quaternion (w, x, y, z) of angle_deg about a unit axis, as CSV cells.
std::string q_cells(double angle_deg, const Vec3& axis) {
  const Eigen::Quaterniond q(Eigen::AngleAxisd(rad(angle_deg), axis.normalized()));
  char buf[160];
  std::snprintf(buf, sizeof buf, "%.17g,%.17g,%.17g,%.17g", q.w(), q.x(), q.y(), q.z());
  return buf;
}

TEST_F(RecordingIo, BroadMapsSensorAxesToFrdAndTheQuaternionToCNavBody) {
  // Rows: level with sensor x east (q = identity in ENU); turned 90 deg about up (x north);
  // rolled 30 deg about the sensor x (east) axis; reference lost (NaN q).
  // At rest rolled 30 deg the specific force (up) has a +y (left) part in sensor axes.
  char rolled_acc[80];
  std::snprintf(rolled_acc, sizeof rolled_acc, "0,%.17g,%.17g", 9.81 * std::sin(rad(30)), 9.81 * std::cos(rad(30)));
  const std::string text = kBroadHeader +
                           "0.00,0.1,0.2,0.3,0,0,9.81,20,5,-40,1,0,0,0,0\n"
                           "0.01,0.1,0.2,0.3,0,0,9.81,21,5,-40," + q_cells(90, Vec3::UnitZ()) + ",1\n"
                           "0.02,0,0,0," + rolled_acc + ",22,5,-40," + q_cells(30, Vec3::UnitX()) + ",1\n"
                           "0.03,0,0,0,0.5,-0.25,9.81,23,5,-40,nan,nan,nan,NaN,1\n";
  const Recording rec = load_recording(write("broad.csv", text), RecordingFormat::kBroad);
  EXPECT_EQ(rec.format, "broad");
  EXPECT_EQ(rec.source, path("broad.csv"));
  EXPECT_TRUE(rec.has_movement);
  EXPECT_FALSE(rec.truth[0].movement);
  EXPECT_TRUE(rec.truth[1].movement);
  ASSERT_EQ(rec.imu.size(), 4u);
  ASSERT_EQ(rec.mag.size(), 4u);
  ASSERT_EQ(rec.truth.size(), 4u);
  EXPECT_EQ(rec.mag_repeats_dropped, 0u);
  EXPECT_DOUBLE_EQ(rec.imu[1].t_s, 0.01);
  EXPECT_DOUBLE_EQ(rec.mag[3].t_s, 0.03);
  expect_vec(rec.imu[0].gyro_body_rad_s, Vec3(0.1, -0.2, -0.3), 1e-15, "gyro");
  expect_vec(rec.imu[3].accel_body_m_s2, Vec3(0.5, 0.25, -9.81), 1e-15, "accel");
  expect_vec(rec.mag[0].mag_body_uT, Vec3(20, -5, 40), 1e-15, "mag");
  expect_vec(rec.mag[3].mag_body_uT, Vec3(23, -5, 40), 1e-15, "mag");

  // At rest level the accelerometer reads -g along FRD z (specific force = -G_body) ...
  expect_vec(rec.imu[0].accel_body_m_s2, Vec3(0, 0, -9.81), 1e-15, "level specific force");
  // ... and gravity (-f) in nav points down, whatever the heading.
  for (int r = 0; r < 3; ++r)
    expect_vec(rec.truth[static_cast<std::size_t>(r)].C_nav_body * -rec.imu[static_cast<std::size_t>(r)].accel_body_m_s2,
               Vec3(0, 0, 9.81), 1e-12, "gravity in nav, row " + std::to_string(r));

  // q = identity: sensor x east, y north, z up -> nose east, right wing south: yaw 90 deg.
  ASSERT_TRUE(rec.truth[0].valid);
  Mat3 yaw90;
  yaw90 << 0, -1, 0, 1, 0, 0, 0, 0, 1;
  expect_mat(rec.truth[0].C_nav_body, yaw90, 1e-15, "identity q");
  expect_vec(rec.truth[0].C_nav_body * Vec3::UnitX(), Vec3(0, 1, 0), 1e-15, "nose points east");
  EXPECT_NEAR(deg(euler_from_C_nav_body(rec.truth[0].C_nav_body).yaw_rad), 90.0, 1e-12);

  // 90 deg about up (counter-clockwise seen from above): the sensor x points north: yaw 0.
  ASSERT_TRUE(rec.truth[1].valid);
  expect_mat(rec.truth[1].C_nav_body, Mat3::Identity(), 1e-12, "nose north");

  // 30 deg about the sensor x (east): the sensor's left side (y, north) goes up, so the
  // right wing goes down: roll +30 deg, heading still east.
  ASSERT_TRUE(rec.truth[2].valid);
  const EulerZYX e = euler_from_C_nav_body(rec.truth[2].C_nav_body);
  EXPECT_NEAR(deg(e.yaw_rad), 90.0, 1e-9);
  EXPECT_NEAR(deg(e.pitch_rad), 0.0, 1e-9);
  EXPECT_NEAR(deg(e.roll_rad), 30.0, 1e-9);
  expect_mat(rec.truth[2].C_nav_body, C_nav_body_from_euler({rad(90), 0.0, rad(30)}), 1e-12, "rolled");
  EXPECT_NEAR((rec.truth[2].C_nav_body.transpose() * rec.truth[2].C_nav_body - Mat3::Identity()).norm(), 0.0, 1e-12);

  // A lost reference: the row stays (imu, mag), the truth is marked invalid.
  EXPECT_FALSE(rec.truth[3].valid);
  EXPECT_DOUBLE_EQ(rec.truth[3].t_s, 0.03);
}

TEST_F(RecordingIo, BroadGeneralQuaternionMatchesRNedEnuTimesRqTimesRFrdTransposed) {
  const Vec3 axis(0.3, -0.5, 0.8);
  const std::string text = kBroadHeader + "0,0,0,0,0,0,9.8,1,2,3," + q_cells(73, axis) + ",0\n" +
                           "0.5,0,0,0,0,0,9.8,1,2,4," + q_cells(-140, Vec3(1, 1, 0)) + ",0\n";
  const Recording rec = load_recording(write("b.csv", text), RecordingFormat::kBroad);
  ASSERT_EQ(rec.truth.size(), 2u);
  Mat3 ned_enu;
  ned_enu << 0, 1, 0, 1, 0, 0, 0, 0, -1;
  const Mat3 frd_sensor = Vec3(1, -1, -1).asDiagonal();
  const Mat3 want0 = ned_enu * Eigen::AngleAxisd(rad(73), axis.normalized()).toRotationMatrix() * frd_sensor.transpose();
  const Mat3 want1 = ned_enu * Eigen::AngleAxisd(rad(-140), Vec3(1, 1, 0).normalized()).toRotationMatrix() * frd_sensor.transpose();
  expect_mat(rec.truth[0].C_nav_body, want0, 1e-12, "row 0");
  expect_mat(rec.truth[1].C_nav_body, want1, 1e-12, "row 1");
  EXPECT_NEAR(rec.truth[0].C_nav_body.determinant(), 1.0, 1e-12);  // a proper rotation, not a reflection
}

TEST_F(RecordingIo, BroadDropsHeldMagnetometerValuesUnlessKept) {
  // The magnetometer repeats its value on rows 2, 3 and 5; A A A B B A: 3 held, A after B is new.
  const std::string text = kBroadHeader +
                           "0.00,0,0,0,0,0,9.8,10,20,30,1,0,0,0,0\n"
                           "0.01,0,0,0,0,0,9.8,10,20,30,1,0,0,0,0\n"
                           "0.02,0,0,0,0,0,9.8,10,20,30,1,0,0,0,0\n"
                           "0.03,0,0,0,0,0,9.8,11,20,30,1,0,0,0,0\n"
                           "0.04,0,0,0,0,0,9.8,11,20,30,1,0,0,0,0\n"
                           "0.05,0,0,0,0,0,9.8,10,20,30,1,0,0,0,0\n";
  const std::string p = write("held.csv", text);
  const Recording dropped = load_recording(p, RecordingFormat::kBroad);
  EXPECT_EQ(dropped.imu.size(), 6u);
  EXPECT_EQ(dropped.truth.size(), 6u);
  ASSERT_EQ(dropped.mag.size(), 3u);
  EXPECT_EQ(dropped.mag_repeats_dropped, 3u);
  EXPECT_DOUBLE_EQ(dropped.mag[0].t_s, 0.00);
  EXPECT_DOUBLE_EQ(dropped.mag[1].t_s, 0.03);
  EXPECT_DOUBLE_EQ(dropped.mag[2].t_s, 0.05);
  RecordingLoadOptions keep;
  keep.drop_held_mag = false;
  const Recording kept = load_recording(p, RecordingFormat::kBroad, keep);
  EXPECT_EQ(kept.mag.size(), 6u);
  EXPECT_EQ(kept.mag_repeats_dropped, 0u);
}

// ---------------------------------------------------------------------------------------
// sunsided: FLU body, gyro (-gx, -gy, gz), accelerometer gives gravity (f = -acc), gauss.

TEST_F(RecordingIo, SunsidedMapsSignsUnitsAndKeepsTheTwoStreamsApart) {
  write("rec/imu_raw.csv", kImuHeader +
                               "0.000,0,0,-1,10,20,30\n"
                               "0.010,0.5,-0.25,-1,0,0,0\n"
                               "0.021,0,0,-1,0,0,0\n");
  write("rec/mag_raw.csv", kMagHeader +
                               "0.004,0.2,0.05,-0.4\n"
                               "0.017,0.2,0.05,-0.4\n");
  const Recording rec = load_recording(path("rec"), RecordingFormat::kSunsided);
  EXPECT_EQ(rec.format, "sunsided");
  EXPECT_TRUE(contains(rec.source, "rec"));
  ASSERT_EQ(rec.imu.size(), 3u);
  ASSERT_EQ(rec.mag.size(), 2u);  // held values are kept for sunsided by default
  EXPECT_EQ(rec.mag_repeats_dropped, 0u);
  EXPECT_TRUE(rec.truth.empty());
  // Asynchronous: each stream keeps its own time stamps.
  EXPECT_DOUBLE_EQ(rec.imu[2].t_s, 0.021);
  EXPECT_DOUBLE_EQ(rec.mag[0].t_s, 0.004);
  EXPECT_DOUBLE_EQ(rec.mag[1].t_s, 0.017);
  // Gyro (10, 20, 30) deg/s -> FLU (-10, -20, 30) -> FRD (-10, 20, -30), in rad/s.
  expect_vec(rec.imu[0].gyro_body_rad_s, Vec3(rad(-10), rad(20), rad(-30)), 1e-15, "gyro");
  // Level: gravity reads -1 g on z (up); specific force is +1 g up = -g along FRD z.
  expect_vec(rec.imu[0].accel_body_m_s2, Vec3(0, 0, -kG), 1e-12, "level specific force");
  // (0.5, -0.25, -1) g of gravity -> f_FLU = (-0.5, 0.25, 1) g -> FRD (-0.5, -0.25, -1) g.
  expect_vec(rec.imu[1].accel_body_m_s2, Vec3(-0.5 * kG, -0.25 * kG, -kG), 1e-12, "accel");
  // 1 gauss = 100 uT; (0.2, 0.05, -0.4) G -> FRD (20, -5, 40) uT.
  expect_vec(rec.mag[0].mag_body_uT, Vec3(20, -5, 40), 1e-12, "mag");

  // The imu file's path works as well as the folder; held values go with drop_held_mag.
  RecordingLoadOptions drop;
  drop.drop_held_mag = true;
  const Recording via_file = load_recording(path("rec/imu_raw.csv"), RecordingFormat::kSunsided, drop);
  EXPECT_EQ(via_file.imu.size(), 3u);
  EXPECT_EQ(via_file.mag.size(), 1u);
  EXPECT_EQ(via_file.mag_repeats_dropped, 1u);
}

TEST_F(RecordingIo, SunsidedPhysicalRotationAboutUpIsANegativeFrdZRate) {
  // A counter-clockwise turn seen from above is +z in FLU (z up); the sensor reports it as
  // gz > 0 (z is not flipped). In FRD (z down) that rate is negative: the heading, counted
  // from north towards east, decreases. The sensor's x is flipped: gx = +12 is a rate of
  // -12 deg/s about forward in FLU, and FLU and FRD share x, so -12 deg/s in FRD too (the
  // right wing rising).
  write("imu_raw.csv", kImuHeader + "0,0,0,-1,0,0,45\n0.01,0,0,-1,12,0,0\n");
  write("mag_raw.csv", kMagHeader + "0,0.2,0,0.4\n0.01,0.2,0,0.4\n");
  const Recording rec = load_recording(dir_.string(), RecordingFormat::kSunsided);
  ASSERT_EQ(rec.imu.size(), 2u);
  expect_vec(rec.imu[0].gyro_body_rad_s, Vec3(0, 0, rad(-45)), 1e-15, "turn left about up");
  // gx = 12 -> rate_FLU x = -12 (rolling right about forward) -> FRD x = -12.
  expect_vec(rec.imu[1].gyro_body_rad_s, Vec3(rad(-12), 0, 0), 1e-15, "x flipped once, kept by FRD");
}

// ---------------------------------------------------------------------------------------
// xio: deg/s, g (specific force), uT; z up.

TEST_F(RecordingIo, XioMapsUnitsAxesAndDropsHeldMagnetometerValues) {
  const std::string text = kXioHeader +
                           "0.00,10,20,30,0,0,1,20,5,-40\n"
                           "0.01,0,0,0,0.5,0,1,20,5,-40\n"
                           "0.02,0,0,0,0,0,1,20,5,-40\n"
                           "0.03,0,0,0,0,0,1,21,5,-40\n"
                           "0.04,0,0,0,0,0,1,21,5,-40\n";
  const std::string p = write("sensor_data.csv", text);
  const Recording rec = load_recording(p, RecordingFormat::kXio);
  EXPECT_EQ(rec.format, "xio");
  EXPECT_TRUE(rec.truth.empty());
  ASSERT_EQ(rec.imu.size(), 5u);
  expect_vec(rec.imu[0].gyro_body_rad_s, Vec3(rad(10), rad(-20), rad(-30)), 1e-15, "gyro");
  expect_vec(rec.imu[0].accel_body_m_s2, Vec3(0, 0, -kG), 1e-12, "level specific force");
  expect_vec(rec.imu[1].accel_body_m_s2, Vec3(0.5 * kG, 0, -kG), 1e-12, "accel");
  ASSERT_EQ(rec.mag.size(), 2u);
  EXPECT_EQ(rec.mag_repeats_dropped, 3u);
  EXPECT_DOUBLE_EQ(rec.mag[0].t_s, 0.00);
  EXPECT_DOUBLE_EQ(rec.mag[1].t_s, 0.03);
  expect_vec(rec.mag[0].mag_body_uT, Vec3(20, -5, 40), 1e-15, "mag");
  expect_vec(rec.mag[1].mag_body_uT, Vec3(21, -5, 40), 1e-15, "mag");

  RecordingLoadOptions keep;  // --keep-held-mag
  keep.drop_held_mag = false;
  const Recording kept = load_recording(p, RecordingFormat::kXio, keep);
  EXPECT_EQ(kept.mag.size(), 5u);
  EXPECT_EQ(kept.mag_repeats_dropped, 0u);
  EXPECT_DOUBLE_EQ(kept.mag[2].t_s, 0.02);
}

// ---------------------------------------------------------------------------------------
// generic: the core's convention, units in the column names.

TEST_F(RecordingIo, GenericConvertsEveryUnitSuffix) {
  struct Case {
    std::string gyr, acc, mag;
    double gyr_scale, acc_scale, mag_scale;
  };
  const std::vector<Case> cases{{"rad_s", "m_s2", "uT", 1.0, 1.0, 1.0},
                                {"deg_s", "g", "nT", kRadPerDeg, kG, 1e-3},
                                {"rad_s", "g", "gauss", 1.0, kG, 100.0},
                                {"deg_s", "m_s2", "mG", kRadPerDeg, 1.0, 0.1}};
  for (const Case& c : cases) {
    std::string h = "t_s";
    for (const char* ax : {"x", "y", "z"}) h += std::string(",gyr_") + ax + "_" + c.gyr;
    for (const char* ax : {"x", "y", "z"}) h += std::string(",acc_") + ax + "_" + c.acc;
    for (const char* ax : {"x", "y", "z"}) h += std::string(",mag_") + ax + "_" + c.mag;
    const std::string p = write("g_" + c.gyr + c.acc + c.mag + ".csv", h + "\n0,1,-2,3,0.5,-0.25,-1,400,-500,600\n0.01,0,0,0,0,0,-1,1,2,3\n");
    const Recording rec = load_recording(p, RecordingFormat::kGeneric);
    const std::string what = c.gyr + "/" + c.acc + "/" + c.mag;
    EXPECT_EQ(rec.format, "generic");
    ASSERT_EQ(rec.imu.size(), 2u) << what;
    ASSERT_EQ(rec.mag.size(), 2u) << what;
    EXPECT_TRUE(rec.truth.empty()) << what;
    // No axis change: the file is in the core's convention already.
    expect_vec(rec.imu[0].gyro_body_rad_s, Vec3(1, -2, 3) * c.gyr_scale, 1e-14, what + " gyro");
    expect_vec(rec.imu[0].accel_body_m_s2, Vec3(0.5, -0.25, -1) * c.acc_scale, 1e-13, what + " accel");
    expect_vec(rec.mag[0].mag_body_uT, Vec3(400, -500, 600) * c.mag_scale, 1e-12, what + " mag");
  }
  // Spot values, independent of the table above.
  const std::string p = write("spot.csv",
                              "t_s,gyr_x_deg_s,gyr_y_deg_s,gyr_z_deg_s,acc_x_g,acc_y_g,acc_z_g,mag_x_nT,mag_y_nT,mag_z_nT\n"
                              "0,180,0,0,0,0,-1,20000,0,45000\n0.01,0,0,0,0,0,-1,20000,0,45000\n");
  const Recording rec = load_recording(p, RecordingFormat::kGeneric);
  EXPECT_NEAR(rec.imu[0].gyro_body_rad_s.x(), kPi, 1e-15);
  EXPECT_NEAR(rec.imu[0].accel_body_m_s2.z(), -9.80665, 1e-15);
  expect_vec(rec.mag[0].mag_body_uT, Vec3(20, 0, 45), 1e-12, "nT");
  EXPECT_EQ(rec.mag.size(), 2u);  // generic keeps held values by default
  EXPECT_EQ(rec.mag_repeats_dropped, 0u);
}

TEST_F(RecordingIo, GenericEmptyGroupsAreAsynchronousStreamsAndQIsCNavBody) {
  const std::string h = "t_s,gyr_x_rad_s,gyr_y_rad_s,gyr_z_rad_s,acc_x_m_s2,acc_y_m_s2,acc_z_m_s2,mag_x_uT,mag_y_uT,mag_z_uT,"
                        "q_w,q_x,q_y,q_z\n";
  const std::string text = h +
                           "0.000,0.1,0.2,0.3,0,0,-9.8,,,," + q_cells(90, Vec3::UnitZ()) + "\n"  // imu only
                           "0.004,,,,,,,20,0,45,,,,\n"                                            // mag only
                           "0.010,0,0,0,0,0,-9.8,21,0,45,nan,nan,nan,nan\n"                       // both, truth lost
                           "0.013,nan,nan,nan,nan,nan,nan,22,0,45,,,,\n"                          // mag only (nan)
                           "0.020,0,0,0,0,0,-9.8,,,," + q_cells(20, Vec3::UnitY()) + "\n";
  const Recording rec = load_recording(write("gen.csv", text), RecordingFormat::kGeneric);
  ASSERT_EQ(rec.imu.size(), 3u);
  ASSERT_EQ(rec.mag.size(), 3u);
  ASSERT_EQ(rec.truth.size(), 3u);  // one per gyro row
  EXPECT_DOUBLE_EQ(rec.imu[0].t_s, 0.000);
  EXPECT_DOUBLE_EQ(rec.imu[1].t_s, 0.010);
  EXPECT_DOUBLE_EQ(rec.imu[2].t_s, 0.020);
  EXPECT_DOUBLE_EQ(rec.mag[0].t_s, 0.004);
  EXPECT_DOUBLE_EQ(rec.mag[1].t_s, 0.010);
  EXPECT_DOUBLE_EQ(rec.mag[2].t_s, 0.013);
  expect_vec(rec.mag[2].mag_body_uT, Vec3(22, 0, 45), 0.0, "mag");
  expect_vec(rec.imu[0].gyro_body_rad_s, Vec3(0.1, 0.2, 0.3), 0.0, "gyro");
  // q is C_nav_body itself (NED, FRD, scalar first): 90 deg about down = yaw 90 deg.
  ASSERT_TRUE(rec.truth[0].valid);
  EXPECT_DOUBLE_EQ(rec.truth[0].t_s, 0.0);
  expect_mat(rec.truth[0].C_nav_body, C_nav_body_from_euler({rad(90), 0, 0}), 1e-12, "yaw 90");
  EXPECT_FALSE(rec.truth[1].valid);
  ASSERT_TRUE(rec.truth[2].valid);
  expect_mat(rec.truth[2].C_nav_body, C_nav_body_from_euler({0, rad(20), 0}), 1e-12, "pitch 20");
  EXPECT_NEAR(deg(euler_from_C_nav_body(rec.truth[2].C_nav_body).pitch_rad), 20.0, 1e-9);  // nose up
}

// ---------------------------------------------------------------------------------------
// Bad input, case by case.

TEST(RecordingFormatName, ParsesTheFourNamesAndListsThemOtherwise) {
  EXPECT_EQ(io::parse_recording_format("broad"), RecordingFormat::kBroad);
  EXPECT_EQ(io::parse_recording_format("sunsided"), RecordingFormat::kSunsided);
  EXPECT_EQ(io::parse_recording_format("xio"), RecordingFormat::kXio);
  EXPECT_EQ(io::parse_recording_format("generic"), RecordingFormat::kGeneric);
  for (RecordingFormat f : {RecordingFormat::kBroad, RecordingFormat::kSunsided, RecordingFormat::kXio, RecordingFormat::kGeneric})
    EXPECT_EQ(io::parse_recording_format(io::recording_format_name(f)), f);
  for (const std::string bad : {"BROAD", "csv", "", "x-io"}) {
    try {
      io::parse_recording_format(bad);
      ADD_FAILURE() << "'" << bad << "' parsed";
    } catch (const RecordingError& e) {
      const std::string msg = e.what();
      EXPECT_TRUE(contains(msg, "'" + bad + "'")) << msg;
      for (const char* n : {"broad", "sunsided", "xio", "generic"}) EXPECT_TRUE(contains(msg, n)) << msg;
    }
  }
}

TEST_F(RecordingIo, ErrorMissingFileNamesIt) {
  for (RecordingFormat f : {RecordingFormat::kBroad, RecordingFormat::kSunsided, RecordingFormat::kXio, RecordingFormat::kGeneric}) {
    const std::string p = path("nope.csv");
    const std::string msg = error_of(p, f);
    EXPECT_TRUE(contains(msg, p)) << msg;
    EXPECT_TRUE(contains(msg, "no such file")) << msg;
  }
  // sunsided: the folder exists but one of its two files does not.
  write("half/imu_raw.csv", kImuHeader + "0,0,0,-1,0,0,0\n0.01,0,0,-1,0,0,0\n");
  const std::string msg = error_of(path("half"), RecordingFormat::kSunsided);
  EXPECT_TRUE(contains(msg, (dir_ / "half" / "mag_raw.csv").string())) << msg;
  EXPECT_TRUE(contains(msg, "no such file")) << msg;
}

TEST_F(RecordingIo, ErrorAFolderForAOneFileFormat) {
  fs::create_directories(dir_ / "folder");
  for (RecordingFormat f : {RecordingFormat::kBroad, RecordingFormat::kXio, RecordingFormat::kGeneric}) {
    const std::string msg = error_of(path("folder"), f);
    EXPECT_TRUE(contains(msg, path("folder"))) << msg;
    EXPECT_TRUE(contains(msg, "is a folder")) << msg;
    EXPECT_TRUE(contains(msg, io::recording_format_name(f))) << msg;
  }
}

TEST_F(RecordingIo, ErrorEmptyFileAndHeaderOnly) {
  const std::string empty = write("empty.csv", "");
  const std::string blank = write("blank.csv", "\n  \n");
  const std::string b_header = write("bh.csv", kBroadHeader);
  const std::string x_header = write("xh.csv", kXioHeader);
  const std::string g_header = write("gh.csv", kGenericHeader + "\n");
  for (RecordingFormat f : {RecordingFormat::kBroad, RecordingFormat::kXio, RecordingFormat::kGeneric}) {
    for (const std::string& p : {empty, blank}) {
      const std::string msg = error_of(p, f);
      EXPECT_TRUE(contains(msg, p + ": empty file")) << msg;
    }
  }
  for (const auto& [p, f] : std::vector<std::pair<std::string, RecordingFormat>>{
           {b_header, RecordingFormat::kBroad}, {x_header, RecordingFormat::kXio}, {g_header, RecordingFormat::kGeneric}}) {
    const std::string msg = error_of(p, f);
    EXPECT_TRUE(contains(msg, p + ": no data rows")) << msg;
  }
  write("s1/imu_raw.csv", "");
  write("s1/mag_raw.csv", kMagHeader + "0,0.2,0,0.4\n");
  EXPECT_TRUE(contains(error_of(path("s1"), RecordingFormat::kSunsided), path("s1/imu_raw.csv") + ": empty file"));
  write("s2/imu_raw.csv", kImuHeader + "0,0,0,-1,0,0,0\n");
  write("s2/mag_raw.csv", kMagHeader);
  EXPECT_TRUE(contains(error_of(path("s2"), RecordingFormat::kSunsided), path("s2/mag_raw.csv") + ": no data rows"));
}

TEST_F(RecordingIo, ErrorMissingColumnOfEachFormatNamesTheColumn) {
  auto expect_missing = [&](const std::string& p, RecordingFormat f, const std::string& column) {
    const std::string msg = error_of(p, f);
    EXPECT_TRUE(contains(msg, p + ": missing column")) << msg;
    EXPECT_TRUE(contains(msg, column)) << msg;
  };
  // broad: drop q_z (and its cells).
  {
    std::string h = kBroadHeader;
    h.replace(h.find(",q_z"), 4, "");
    expect_missing(write("b.csv", h + "0,0,0,0,0,0,9.8,1,2,3,1,0,0,0\n"), RecordingFormat::kBroad, "'q_z'");
    std::string h2 = kBroadHeader;
    h2.replace(h2.find("gyr_y_rad_s"), 11, "gyr_y");
    expect_missing(write("b2.csv", h2 + "0,0,0,0,0,0,9.8,1,2,3,1,0,0,0,0\n"), RecordingFormat::kBroad, "'gyr_y_rad_s'");
  }
  // xio: a renamed magnetometer column.
  {
    std::string h = kXioHeader;
    h.replace(h.find("Magnetometer Z (uT)"), 19, "Magnetometer Z (G)");
    expect_missing(write("x.csv", h + "0,0,0,0,0,0,1,1,2,3\n"), RecordingFormat::kXio, "'Magnetometer Z (uT)'");
    std::string h2 = kXioHeader;
    h2.replace(h2.find("Time (s)"), 8, "Time");
    expect_missing(write("x2.csv", h2 + "0,0,0,0,0,0,1,1,2,3\n"), RecordingFormat::kXio, "'Time (s)'");
  }
  // sunsided: each file.
  {
    write("s/imu_raw.csv", "t_s,acc_x_g,acc_y_g,acc_z_g,gyr_x_deg_s,gyr_y_deg_s\n0,0,0,-1,0,0\n");
    write("s/mag_raw.csv", kMagHeader + "0,0.2,0,0.4\n");
    expect_missing(path("s/imu_raw.csv"), RecordingFormat::kSunsided, "'gyr_z_deg_s'");
    write("s2/imu_raw.csv", kImuHeader + "0,0,0,-1,0,0,0\n");
    write("s2/mag_raw.csv", "t_s,mag_x_uT,mag_y_uT,mag_z_uT\n0,20,0,40\n");
    const std::string msg = error_of(path("s2"), RecordingFormat::kSunsided);
    EXPECT_TRUE(contains(msg, path("s2/mag_raw.csv") + ": missing column 'mag_x_gauss'")) << msg;
  }
  // generic: t_s, a whole group, one axis of a group, one of the q columns.
  {
    std::string h = kGenericHeader;
    h.replace(0, 3, "time");
    expect_missing(write("g1.csv", h + "0,0,0,0,0,0,-9.8,1,2,3\n"), RecordingFormat::kGeneric, "'t_s'");
    expect_missing(write("g2.csv", "t_s,gyr_x_rad_s,gyr_y_rad_s,gyr_z_rad_s,acc_x_m_s2,acc_y_m_s2,acc_z_m_s2\n0,0,0,0,0,0,-9.8\n"),
                   RecordingFormat::kGeneric, "mag_x_uT or mag_x_nT or mag_x_gauss or mag_x_mG");
    expect_missing(write("g3.csv", "t_s,gyr_x_rad_s,gyr_y_rad_s,gyr_z_rad_s,mag_x_uT,mag_y_uT,mag_z_uT\n0,0,0,0,1,2,3\n"),
                   RecordingFormat::kGeneric, "acc_x_m_s2 or acc_x_g");
    expect_missing(write("g4.csv", "t_s,gyr_x_deg_s,gyr_z_deg_s,acc_x_m_s2,acc_y_m_s2,acc_z_m_s2,mag_x_uT,mag_y_uT,mag_z_uT\n"
                                   "0,0,0,0,0,-9.8,1,2,3\n"),
                   RecordingFormat::kGeneric, "'gyr_y_deg_s'");
    expect_missing(write("g5.csv", "t_s,acc_x_m_s2,acc_y_m_s2,acc_z_m_s2,mag_x_uT,mag_y_uT,mag_z_uT\n0,0,0,-9.8,1,2,3\n"),
                   RecordingFormat::kGeneric, "gyr_x_rad_s or gyr_x_deg_s");
    expect_missing(write("g6.csv", "t_s,gyr_x_rad_s,gyr_y_rad_s,gyr_z_rad_s,acc_x_m_s2,acc_y_m_s2,acc_z_m_s2,mag_x_uT,mag_y_uT,mag_z_uT,"
                                   "q_w,q_x,q_y\n0,0,0,0,0,0,-9.8,1,2,3,1,0,0\n"),
                   RecordingFormat::kGeneric, "'q_z'");
  }
}

TEST_F(RecordingIo, BroadMovementColumnIsOptionalAndMustBeZeroOrOne) {
  const std::string header_without =
      "t_s,gyr_x_rad_s,gyr_y_rad_s,gyr_z_rad_s,acc_x_m_s2,acc_y_m_s2,acc_z_m_s2,mag_x_uT,mag_y_uT,mag_z_uT,q_w,q_x,q_y,q_z\n";
  const Recording rec = load_recording(write("nomove.csv", header_without + "0,0,0,0,0,0,9.8,1,2,3,1,0,0,0\n"
                                                                         "0.01,0,0,0,0,0,9.8,1,2,3,1,0,0,0\n"),
                                       RecordingFormat::kBroad);
  EXPECT_FALSE(rec.has_movement);
  ASSERT_EQ(rec.truth.size(), 2u);
  EXPECT_FALSE(rec.truth[1].movement);
  expect_error_at(write("m.csv", kBroadHeader + "0,0,0,0,0,0,9.8,1,2,3,1,0,0,0,0\n0.01,0,0,0,0,0,9.8,1,2,3,1,0,0,0,2\n"),
                  RecordingFormat::kBroad, 3, 15, "movement", "movement must be 0 or 1, got 2");
}

TEST_F(RecordingIo, ErrorUnparseableNumberNamesLineAndColumn) {
  // Line numbers are the file's own: the blank line 3 counts.
  expect_error_at(write("b.csv", kBroadHeader + "0,0,0,0,0,0,9.8,1,2,3,1,0,0,0,0\n\n0.01,0,0,0,0,0,9.8,1,2,3x,1,0,0,0,0\n"),
                  RecordingFormat::kBroad, 4, 10, "mag_z_uT", "cannot parse '3x' as a number");
  expect_error_at(write("x.csv", kXioHeader + "0,0,0,0,0,0,1,1,2,3\n0.01,0,abc,0,0,0,1,1,2,3\n"), RecordingFormat::kXio, 3, 3,
                  "Gyroscope Y (deg/s)", "cannot parse 'abc'");
  expect_error_at(write("g.csv", kGenericHeader + "0,0,0,0,0,0,-9.8,1,2,3\n0.01,0,0,0,0,0,-9.8,1,2,3\n0.02,0,0,0,1.2.3,0,-9.8,1,2,3\n"),
                  RecordingFormat::kGeneric, 4, 5, "acc_x_m_s2", "cannot parse '1.2.3'");
  write("s/imu_raw.csv", kImuHeader + "0,0,0,-1,0,0,0\n0.01,0,0,-1,0,0,--1\n");
  write("s/mag_raw.csv", kMagHeader + "0,0.2,0,0.4\n");
  expect_error_at(path("s/imu_raw.csv"), RecordingFormat::kSunsided, 3, 7, "gyr_z_deg_s", "cannot parse '--1'");
}

TEST_F(RecordingIo, ErrorNaNInASensorColumnButNotInBroadsQuaternion) {
  // broad: NaN (or an empty cell) in a sensor column is an error; NaN q is a lost reference.
  expect_error_at(write("b1.csv", kBroadHeader + "0,0,0,0,0,0,9.8,1,2,3,1,0,0,0,0\n0.01,0,nan,0,0,0,9.8,1,2,3,1,0,0,0,0\n"),
                  RecordingFormat::kBroad, 3, 3, "gyr_y_rad_s", "NaN");
  expect_error_at(write("b2.csv", kBroadHeader + "0,0,0,0,0,0,,1,2,3,1,0,0,0,0\n"), RecordingFormat::kBroad, 2, 7, "acc_z_m_s2",
                  "NaN");
  expect_error_at(write("b3.csv", kBroadHeader + "0,0,0,0,0,0,9.8,1,2,3,1,0,0,0,0\nNaN,0,0,0,0,0,9.8,1,2,3,1,0,0,0,0\n"),
                  RecordingFormat::kBroad, 3, 1, "t_s", "NaN");
  const Recording ok = load_recording(
      write("b4.csv", kBroadHeader + "0,0,0,0,0,0,9.8,1,2,3,nan,nan,nan,nan,0\n0.01,0,0,0,0,0,9.8,1,2,4,,,,,0\n"),
      RecordingFormat::kBroad);
  ASSERT_EQ(ok.truth.size(), 2u);
  EXPECT_FALSE(ok.truth[0].valid);
  EXPECT_FALSE(ok.truth[1].valid);
  // xio and sunsided: no NaN anywhere.
  expect_error_at(write("x.csv", kXioHeader + "0,0,0,0,0,0,1,1,2,3\n0.01,0,0,0,0,0,1,NaN,2,3\n"), RecordingFormat::kXio, 3, 8,
                  "Magnetometer X (uT)", "NaN value");
  write("s/imu_raw.csv", kImuHeader + "0,0,0,-1,0,0,0\n");
  write("s/mag_raw.csv", kMagHeader + "0,0.2,nan,0.4\n");
  expect_error_at(path("s"), path("s/mag_raw.csv"), RecordingFormat::kSunsided, 2, 3, "mag_y_gauss", "NaN value");
  // generic: NaN time stamp.
  expect_error_at(write("g.csv", kGenericHeader + "nan,0,0,0,0,0,-9.8,1,2,3\n"), RecordingFormat::kGeneric, 2, 1, "t_s", "NaN");
}

TEST_F(RecordingIo, ErrorInfiniteValues) {
  for (const std::string inf : {"inf", "-inf", "1e999", "-1e999"}) {
    expect_error_at(write("b.csv", kBroadHeader + "0,0,0,0,0,0,9.8,1,2,3,1,0,0,0,0\n0.01,0,0,0,0,0,9.8," + inf + ",2,3,1,0,0,0,0\n"),
                    RecordingFormat::kBroad, 3, 8, "mag_x_uT", "'" + inf + "' is not finite");
    expect_error_at(write("x.csv", kXioHeader + "0," + inf + ",0,0,0,0,1,1,2,3\n"), RecordingFormat::kXio, 2, 2,
                    "Gyroscope X (deg/s)", "is not finite");
    expect_error_at(write("g.csv", kGenericHeader + "0,0,0,0,0,0,-9.8,1,2,3\n" + inf + ",0,0,0,0,0,-9.8,1,2,3\n"),
                    RecordingFormat::kGeneric, 3, 1, "t_s", "is not finite");
    // Broad's q columns take NaN, not infinity.
    expect_error_at(write("bq.csv", kBroadHeader + "0,0,0,0,0,0,9.8,1,2,3,1,0,0," + inf + ",0\n"), RecordingFormat::kBroad, 2, 14,
                    "q_z", "is not finite");
  }
}

TEST_F(RecordingIo, NumbersAtTheEdgesOfDouble) {
  // An underflow is a number (0, as strtod rounds it), not "not finite"; a denormal and a
  // leading '+' are numbers; "+-1" is not one.
  const Recording rec = load_recording(write("edge.csv", kGenericHeader + "0,1e-400,-1e-400,4e-320,0,0,-9.8,+2.5,+0,-1e-330\n"
                                                                          "0.01,0,0,0,0,0,-9.8,1,2,3\n"),
                                       RecordingFormat::kGeneric);
  ASSERT_EQ(rec.imu.size(), 2u);
  EXPECT_EQ(rec.imu[0].gyro_body_rad_s.x(), 0.0);
  EXPECT_EQ(rec.imu[0].gyro_body_rad_s.y(), 0.0);
  EXPECT_NEAR(rec.imu[0].gyro_body_rad_s.z(), 4e-320, 1e-322);
  expect_vec(rec.mag[0].mag_body_uT, Vec3(2.5, 0, 0), 0.0, "mag");
  expect_error_at(write("pm.csv", kGenericHeader + "0,0,0,0,0,0,-9.8,+-1,2,3\n"), RecordingFormat::kGeneric, 2, 8, "mag_x_uT",
                  "cannot parse '+-1'");
}

TEST_F(RecordingIo, ErrorDuplicateAndDecreasingTimeStamps) {
  expect_error_at(write("b.csv", kBroadHeader + "0,0,0,0,0,0,9.8,1,2,3,1,0,0,0,0\n0.01,0,0,0,0,0,9.8,1,2,3,1,0,0,0,0\n"
                                                "0.01,0,0,0,0,0,9.8,1,2,3,1,0,0,0,0\n"),
                  RecordingFormat::kBroad, 4, 1, "t_s", "duplicate time stamp 0.01");
  expect_error_at(write("x.csv", kXioHeader + "0.5,0,0,0,0,0,1,1,2,3\n0.25,0,0,0,0,0,1,1,2,3\n"), RecordingFormat::kXio, 3, 1,
                  "Time (s)", "time stamp 0.25 is before the previous one (0.5)");
  expect_error_at(write("g.csv", kGenericHeader + "0,0,0,0,0,0,-9.8,1,2,3\n0,,,,,,,1,2,3\n"), RecordingFormat::kGeneric, 3, 1, "t_s",
                  "duplicate time stamp 0");
  write("s/imu_raw.csv", kImuHeader + "0,0,0,-1,0,0,0\n0.01,0,0,-1,0,0,0\n0.005,0,0,-1,0,0,0\n");
  write("s/mag_raw.csv", kMagHeader + "0,0.2,0,0.4\n");
  expect_error_at(path("s"), path("s/imu_raw.csv"), RecordingFormat::kSunsided, 4, 1, "t_s", "is before the previous one");
  write("s2/imu_raw.csv", kImuHeader + "0,0,0,-1,0,0,0\n0.01,0,0,-1,0,0,0\n");
  write("s2/mag_raw.csv", kMagHeader + "0,0.2,0,0.4\n0.02,0.2,0,0.4\n0.02,0.2,0,0.4\n");
  const std::string msg = error_of(path("s2"), RecordingFormat::kSunsided);
  EXPECT_TRUE(contains(msg, path("s2/mag_raw.csv") + ":4: column 1 (t_s): duplicate time stamp 0.02")) << msg;
}

TEST_F(RecordingIo, ErrorRaggedRow) {
  auto expect_ragged = [&](const std::string& p, RecordingFormat f, int line, int want, int found) {
    const std::string msg = error_of(p, f);
    const std::string at = p + ":" + std::to_string(line) + ": expected " + std::to_string(want) + " columns, found " + std::to_string(found);
    EXPECT_TRUE(contains(msg, at)) << msg << "\nwanted: " << at;
  };
  expect_ragged(write("b.csv", kBroadHeader + "0,0,0,0,0,0,9.8,1,2,3,1,0,0,0,0\n0.01,0,0,0,0,0,9.8,1,2,3,1,0,0,0\n"),
                RecordingFormat::kBroad, 3, 15, 14);
  expect_ragged(write("x.csv", kXioHeader + "0,0,0,0,0,0,1,1,2,3,4\n"), RecordingFormat::kXio, 2, 10, 11);
  expect_ragged(write("g.csv", kGenericHeader + "0,0,0,0,0,0,-9.8,1,2,3\n\n0.01,0,0,0\n"), RecordingFormat::kGeneric, 4, 10, 4);
  write("s/imu_raw.csv", kImuHeader + "0,0,0,-1,0,0,0\n");
  write("s/mag_raw.csv", kMagHeader + "0,0.2,0\n");
  expect_ragged(path("s/mag_raw.csv"), RecordingFormat::kSunsided, 2, 4, 3);
}

TEST_F(RecordingIo, ErrorGenericPartialGroupAndGyroWithoutAccelerometer) {
  // One axis of the magnetometer empty while the others have numbers.
  expect_error_at(write("p1.csv", kGenericHeader + "0,0,0,0,0,0,-9.8,1,2,3\n0.01,0,0,0,0,0,-9.8,1,,3\n"), RecordingFormat::kGeneric,
                  3, 9, "mag_y_uT", "NaN or empty value while the other axes have numbers");
  expect_error_at(write("p2.csv", kGenericHeader + "0,0,0,nan,0,0,-9.8,1,2,3\n"), RecordingFormat::kGeneric, 2, 4, "gyr_z_rad_s",
                  "while the other axes have numbers");
  // Gyro without accelerometer, and the reverse: the message points at the missing group.
  expect_error_at(write("p3.csv", kGenericHeader + "0,0,0,0,0,0,-9.8,1,2,3\n0.01,0.1,0.2,0.3,,,,1,2,3\n"), RecordingFormat::kGeneric,
                  3, 5, "acc_x_m_s2", "gyro and accelerometer must be given together");
  expect_error_at(write("p4.csv", kGenericHeader + "0,,,,0,0,-9.8,1,2,3\n"), RecordingFormat::kGeneric, 2, 2, "gyr_x_rad_s",
                  "gyro and accelerometer must be given together");
  // Rows without any gyro, or without any magnetometer, leave that stream empty: an error.
  const std::string none_imu = write("p5.csv", kGenericHeader + "0,,,,,,,1,2,3\n0.01,,,,,,,1,2,3\n");
  EXPECT_TRUE(contains(error_of(none_imu, RecordingFormat::kGeneric), none_imu + ": no gyro/accelerometer samples"));
  const std::string none_mag = write("p6.csv", kGenericHeader + "0,0,0,0,0,0,-9.8,,,\n");
  EXPECT_TRUE(contains(error_of(none_mag, RecordingFormat::kGeneric), none_mag + ": no magnetometer samples"));
}

TEST_F(RecordingIo, ErrorQuaternionNormNotOne) {
  expect_error_at(write("b.csv", kBroadHeader + "0,0,0,0,0,0,9.8,1,2,3,1,0,0,0,0\n0.01,0,0,0,0,0,9.8,1,2,3,1,0.1,0,0,0\n"),
                  RecordingFormat::kBroad, 3, 11, "q_w", "quaternion norm 1.00498756211 is not 1");
  expect_error_at(write("b0.csv", kBroadHeader + "0,0,0,0,0,0,9.8,1,2,3,0,0,0,0,0\n"), RecordingFormat::kBroad, 2, 11, "q_w",
                  "quaternion norm 0 is not 1");
  const std::string h = kGenericHeader.substr(0, kGenericHeader.size() - 1) + ",q_w,q_x,q_y,q_z\n";
  expect_error_at(write("g.csv", h + "0,0,0,0,0,0,-9.8,1,2,3,0.5,0.5,0.5,0.5\n0.01,0,0,0,0,0,-9.8,1,2,3,2,0,0,0\n"),
                  RecordingFormat::kGeneric, 3, 11, "q_w", "quaternion norm 2 is not 1");
  // Within 1e-3 of 1 is a unit quaternion written with a few digits.
  const Recording ok = load_recording(write("ok.csv", h + "0,0,0,0,0,0,-9.8,1,2,3,0.7071,0,0,0.7071\n"), RecordingFormat::kGeneric);
  ASSERT_EQ(ok.truth.size(), 1u);
  EXPECT_TRUE(ok.truth[0].valid);
  EXPECT_NEAR(deg(euler_from_C_nav_body(ok.truth[0].C_nav_body).yaw_rad), 90.0, 1e-9);
}

}  // namespace
}  // namespace magcone
