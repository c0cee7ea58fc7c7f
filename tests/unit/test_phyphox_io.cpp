// phyphox exports (phyphox_io.hpp): files written here in phyphox's export layout, as its
// Android app writes them (quoted names, "0.000000000E0" numbers, NaN after a shorter
// column's end, rows as long as the first column) and as its iOS app does (any separator,
// decimal comma, "" cells, rows as long as the longest column); the phone's axes to FRD, the
// accelerometer onto the gyroscope's stamps, pauses from meta/time.csv, and every bad input
// named. The experiment file's export set is the reader's.
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "magcone/io/phyphox_io.hpp"
#include "magcone/io/recording_io.hpp"

namespace fs = std::filesystem;

namespace magcone {
namespace {

// Java's DecimalFormat("0.000000000E0"), phyphox Android's number format.
std::string java_sci(double v) {
  if (v == 0.0) return "0.000000000E0";
  int e = static_cast<int>(std::floor(std::log10(std::abs(v))));
  double m = v / std::pow(10.0, e);
  char b[64];
  std::snprintf(b, sizeof b, "%.9f", m);
  if (std::abs(std::atof(b)) >= 10.0) {
    ++e;
    std::snprintf(b, sizeof b, "%.9f", v / std::pow(10.0, e));
  }
  return std::string(b) + "E" + std::to_string(e);
}

struct Stream {
  std::vector<double> t;
  std::vector<Vec3> v;
};

struct Export {
  Stream gyro, accel, mag;
  std::vector<double> accuracy;  // per magnetometer sample
};

// The phone, rotating at constant rates, sampled by three clocks.
Export sample_export() {
  Export e;
  for (int k = 0; k < 60; ++k) {
    const double t = 0.010 * k + 0.001;
    e.gyro.t.push_back(t);
    e.gyro.v.push_back(Vec3(0.1, -0.2, 0.3 + 0.001 * k));
  }
  for (int k = 0; k < 58; ++k) {
    const double t = 0.010 * k + 0.004;
    e.accel.t.push_back(t);
    e.accel.v.push_back(Vec3(0.05 * k, 0.5, 9.81));
  }
  for (int k = 0; k < 30; ++k) {
    e.mag.t.push_back(0.020 * k + 0.007);
    e.mag.v.push_back(Vec3(-3.0, 20.0 + k, -45.0));
    e.accuracy.push_back(0.0);
  }
  return e;
}

using Cell = std::function<std::string(double)>;

// One CSV of the export set: sep, the number format, the missing cell, and how many rows
// (Android: the first column's count; iOS: the longest).
std::string export_csv(const Export& e, char sep, const Cell& number, const std::string& missing, bool rows_by_first) {
  std::vector<std::vector<double>> cols;
  for (const Stream* s : {&e.gyro, &e.accel, &e.mag}) {
    cols.push_back(s->t);
    for (int k = 0; k < 3; ++k) {
      std::vector<double> c;
      for (const Vec3& v : s->v) c.push_back(v[k]);
      cols.push_back(c);
    }
  }
  cols.push_back(e.accuracy);
  std::string out;
  const auto& names = io::phyphox_export_columns();
  for (std::size_t j = 0; j < names.size(); ++j) out += (j ? std::string(1, sep) : "") + "\"" + names[j] + "\"";
  out += "\n";
  std::size_t rows = cols[0].size();
  if (!rows_by_first)
    for (const auto& c : cols) rows = std::max(rows, c.size());
  for (std::size_t i = 0; i < rows; ++i) {
    for (std::size_t j = 0; j < cols.size(); ++j)
      out += (j ? std::string(1, sep) : "") + (i < cols[j].size() ? number(cols[j][i]) : missing);
    out += "\n";
  }
  return out;
}

std::string android_csv(const Export& e) { return export_csv(e, ',', java_sci, "NaN", true); }

class PhyphoxIo : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("magcone-phyphox-" + std::string(info->name()) + "-" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    fs::create_directories(p.parent_path());
    std::ofstream(p, std::ios::binary) << text;
    return p.string();
  }
  std::string error_of(const std::string& path) {
    try {
      io::load_phyphox(path);
    } catch (const io::RecordingError& e) {
      return e.what();
    }
    return "no error";
  }
  fs::path dir_;
};

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

TEST_F(PhyphoxIo, AndroidExportInFrdWithTheAccelerometerOnTheGyroStamps) {
  const Export e = sample_export();
  io::PhyphoxNotes notes;
  const Recording rec = io::load_phyphox(write("magcone.csv", android_csv(e)), &notes);
  EXPECT_EQ(rec.format, "phyphox");
  EXPECT_FALSE(notes.magnetometer_calibrated);
  EXPECT_FALSE(notes.has_time_reference);
  // Gyro samples within the accelerometer's span (0.004 .. 0.574 s): 0.011 .. 0.571.
  ASSERT_EQ(rec.imu.size(), 57u);
  EXPECT_NEAR(rec.imu.front().t_s, 0.011, 1e-12);
  const ImuRecord& r = rec.imu[9];  // gyro sample 10, t = 0.101 s
  EXPECT_NEAR(r.t_s, 0.101, 1e-12);
  // Phone (x right, y top, z out of the screen) -> FRD = (y, x, -z).
  EXPECT_NEAR((r.gyro_body_rad_s - Vec3(-0.2, 0.1, -0.31)).norm(), 0.0, 1e-9);
  // The accelerometer between its samples at 0.094 and 0.104 s: x = 0.05 * 9.7 in the phone.
  EXPECT_NEAR((r.accel_body_m_s2 - Vec3(0.5, 0.05 * 9.7, -9.81)).norm(), 0.0, 1e-9);
  ASSERT_EQ(rec.mag.size(), 30u);
  EXPECT_NEAR(rec.mag[4].t_s, 0.087, 1e-12);
  EXPECT_NEAR((rec.mag[4].mag_body_uT - Vec3(24.0, -3.0, 45.0)).norm(), 0.0, 1e-9);
}

TEST_F(PhyphoxIo, AndroidRowsEndWithTheFirstColumn) {
  // A longer accelerometer column is cut at the gyroscope's count, as phyphox writes it.
  Export e = sample_export();
  for (int k = 58; k < 90; ++k) {
    e.accel.t.push_back(0.010 * k + 0.004);
    e.accel.v.push_back(Vec3(0, 0, 9.81));
  }
  const Recording rec = io::load_phyphox(write("magcone.csv", android_csv(e)));
  EXPECT_EQ(rec.imu.size(), 59u);  // the gyro's 60, less its first, before the accelerometer
}

TEST_F(PhyphoxIo, IosExportWithTabsDecimalCommasAndEmptyCells) {
  const Export e = sample_export();
  const auto ios = [](double v) {
    char b[64];
    std::snprintf(b, sizeof b, "%.9E", v);
    std::string s = b;
    for (char& c : s)
      if (c == '.') c = ',';
    return s;
  };
  const Recording rec = io::load_phyphox(write("magcone.csv", export_csv(e, '\t', ios, "\"\"", false)));
  const Recording android = io::load_phyphox(write("android.csv", android_csv(e)));
  ASSERT_EQ(rec.imu.size(), android.imu.size());
  ASSERT_EQ(rec.mag.size(), android.mag.size());
  for (std::size_t i = 0; i < rec.imu.size(); ++i)
    EXPECT_NEAR((rec.imu[i].accel_body_m_s2 - android.imu[i].accel_body_m_s2).norm(), 0.0, 1e-7);
  const std::string semicolon = export_csv(e, ';', ios, "NaN", false);
  EXPECT_EQ(io::load_phyphox(write("semi.csv", semicolon)).mag.size(), 30u);
}

TEST_F(PhyphoxIo, PausesBecomeGapsThroughMetaTime) {
  // Paused at experiment time 0.3 s for 2.5 s of system time: what follows is moved by 2.5 s.
  const Export e = sample_export();
  write("export/magcone.csv", android_csv(e));
  write("export/meta/time.csv",
        "\"event\",\"experiment time\",\"system time\",\"system time text\"\n"
        "\"START\",0.000000000E0,1700000000.000,\"2023-11-14 22:13:20.000 UTC+00:00\"\n"
        "\"PAUSE\",3.000000000E-1,1700000000.300,\"2023-11-14 22:13:20.300 UTC+00:00\"\n"
        "\"START\",3.000000000E-1,1700000002.800,\"2023-11-14 22:13:22.800 UTC+00:00\"\n");
  io::PhyphoxNotes notes;
  const Recording rec = io::load_phyphox((dir_ / "export").string(), &notes);
  EXPECT_TRUE(notes.has_time_reference);
  EXPECT_EQ(notes.pauses, 1);
  EXPECT_TRUE(contains(notes.csv, "export/magcone.csv"));
  std::size_t jump = 0;
  for (std::size_t i = 1; i < rec.imu.size(); ++i)
    if (rec.imu[i].t_s - rec.imu[i - 1].t_s > 1.0) jump = i;
  ASSERT_GT(jump, 0u);
  EXPECT_NEAR(rec.imu[jump - 1].t_s, 0.291, 1e-9);
  EXPECT_NEAR(rec.imu[jump].t_s, 0.301 + 2.5, 1e-6);
  EXPECT_NEAR(rec.mag.back().t_s, 0.587 + 2.5, 1e-6);
  write("bad/magcone.csv", android_csv(e));
  write("bad/meta/time.csv", "\"event\",\"experiment time\",\"system time\",\"system time text\"\n\"STOP\",0,1,\"x\"\n");
  EXPECT_TRUE(contains(error_of((dir_ / "bad").string()), "event 'STOP' is not START or PAUSE"));
}

TEST_F(PhyphoxIo, RepeatedZeroStampsAtTheStartKeepTheLast) {
  Export e = sample_export();
  e.mag.t[0] = e.mag.t[1] = e.mag.t[2] = 0.0;  // phyphox's clamp of early negative stamps
  const Recording rec = io::load_phyphox(write("magcone.csv", android_csv(e)));
  ASSERT_EQ(rec.mag.size(), 28u);
  EXPECT_EQ(rec.mag[0].t_s, 0.0);
  EXPECT_NEAR(rec.mag[0].mag_body_uT.x(), 22.0, 1e-9);
}

TEST_F(PhyphoxIo, CalibratedMagnetometerIsNoted) {
  Export e = sample_export();
  e.accuracy.assign(e.accuracy.size(), 3.0);
  io::PhyphoxNotes notes;
  io::load_phyphox(write("magcone.csv", android_csv(e)), &notes);
  EXPECT_TRUE(notes.magnetometer_calibrated);
}

TEST_F(PhyphoxIo, LoadRecordingReadsItAndDropsHeldMagnetometerValues) {
  Export e = sample_export();
  e.mag.v[5] = e.mag.v[4];  // phyphox repeats the last value when no new one came in time
  const std::string p = write("magcone.csv", android_csv(e));
  EXPECT_EQ(io::parse_recording_format("phyphox"), io::RecordingFormat::kPhyphox);
  EXPECT_STREQ(io::recording_format_name(io::RecordingFormat::kPhyphox), "phyphox");
  const Recording rec = io::load_recording(p, io::RecordingFormat::kPhyphox);
  EXPECT_EQ(rec.mag.size(), 29u);
  EXPECT_EQ(rec.mag_repeats_dropped, 1u);
  io::RecordingLoadOptions keep;
  keep.drop_held_mag = false;
  EXPECT_EQ(io::load_recording(p, io::RecordingFormat::kPhyphox, keep).mag.size(), 30u);
  EXPECT_EQ(io::load_recording(dir_.string(), io::RecordingFormat::kPhyphox).mag.size(), 29u);  // the folder
}

TEST_F(PhyphoxIo, EveryBadInputIsNamed) {
  const Export e = sample_export();
  const std::string good = android_csv(e);
  const auto with = [&](const std::string& from, const std::string& to) {
    std::string s = good;
    const std::size_t at = s.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return s.replace(at, from.size(), to);
  };
  std::string msg = error_of(write("a.csv", with("\"Magnetic field y (uT)\"", "\"Magnetic field y (µT)\"")));
  EXPECT_TRUE(contains(msg, "missing column 'Magnetic field y (uT)'") && contains(msg, "magcone.phyphox")) << msg;
  // Row 3 (line 4) of the gyroscope: its time goes back.
  msg = error_of(write("b.csv", with("2.100000000E-2", "1.000000000E-3")));
  EXPECT_TRUE(contains(msg, "b.csv:4: column 1 (Gyroscope time (s)): time stamp 0.001 is before the previous one")) << msg;
  msg = error_of(write("c.csv", with("2.100000000E-2", "NaN")));
  EXPECT_TRUE(contains(msg, "c.csv:4: column 1") && contains(msg, "NaN or empty value while the gyroscope's other columns")) << msg;
  msg = error_of(write("d.csv", with("9.810000000E0", "9.810000000E4")));
  EXPECT_TRUE(contains(msg, "d.csv:2: column 8 (Acceleration z (m/s^2)): 98100 is outside the accelerometer's physical range")) << msg;
  msg = error_of(write("e.csv", with("9.810000000E0", "9.81x")));
  EXPECT_TRUE(contains(msg, "e.csv:2: column 8") && contains(msg, "cannot parse '9.81x' as a number")) << msg;
  msg = error_of(write("f.csv", with("\n1.100000000E-2,", "\n1.100000000E-2,7,")));
  EXPECT_TRUE(contains(msg, "f.csv:3: 14 cells, the header has 13")) << msg;
  EXPECT_TRUE(contains(error_of(write("g.csv", "")), "g.csv: empty file"));
  EXPECT_TRUE(contains(error_of(write("h.csv", "Gyroscope time (s)|x\n1|2\n")), "missing column 'Gyroscope time (s)'"));
  EXPECT_TRUE(contains(error_of(write("h2.csv", "\"Gyroscope time (s)\"|\"x\"\n1|2\n")), "not a phyphox CSV header"));
  EXPECT_TRUE(contains(error_of((dir_ / "none.csv").string()), "none.csv: no such file"));
  write("empty-folder/x.txt", "");
  EXPECT_TRUE(contains(error_of((dir_ / "empty-folder").string()), "no magcone.csv in the folder"));
  // A zip that is not one (native builds read zips; the browser's says to unpack it).
  msg = error_of(write("broken.zip", std::string("PK\x03\x04", 4) + "garbage"));
  EXPECT_TRUE(contains(msg, "broken.zip")) << msg;
}

TEST(PhyphoxExperiment, ExportSetIsWhatTheReaderReads) {
  std::ifstream f(std::string(MAGCONE_ASSETS_DIR) + "/phyphox/magcone.phyphox");
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string xml = ss.str();
  const std::size_t set = xml.find("<set name=\"magcone\">");
  ASSERT_NE(set, std::string::npos) << "the export set is named magcone (magcone.csv in the zip)";
  const std::string body = xml.substr(set, xml.find("</set>", set) - set);
  std::vector<std::string> names;
  const std::regex data("<data name=\"([^\"]+)\">([^<]+)</data>");
  for (auto m = std::sregex_iterator(body.begin(), body.end(), data); m != std::sregex_iterator(); ++m) names.push_back((*m)[1]);
  EXPECT_EQ(names, io::phyphox_export_columns());
  // The three sensors, the magnetometer's accuracy among the outputs.
  for (const char* s : {"<sensor type=\"gyroscope\"", "<sensor type=\"accelerometer\"", "<sensor type=\"magnetic_field\"",
                        "<output component=\"accuracy\">magAccuracy</output>"})
    EXPECT_NE(xml.find(s), std::string::npos) << s;
}

}  // namespace
}  // namespace magcone
