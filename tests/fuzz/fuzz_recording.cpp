// Fuzz target: one recording format (MAGCONE_FUZZ_FORMAT: broad, sunsided, xio or generic).
// The input is written as the format's file (sunsided: imu_raw.csv, then after a line
// "====" mag_raw.csv), loaded (io::load_recording), replayed to its end and summarised; a
// recording that loads and replays must give a finite hard-iron estimate, and its summary
// must write as JSON.
#include <cmath>

#include "fuzz_support.hpp"
#include "magcone/io/recording_io.hpp"
#include "magcone/io/replay_io.hpp"
#include "magcone/replay.hpp"

using namespace magcone;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const io::RecordingFormat format = io::parse_recording_format(MAGCONE_FUZZ_FORMAT);
  const std::string input = fuzz::text(data, size);
  std::string path;
  if (format == io::RecordingFormat::kSunsided) {
    const auto parts = fuzz::split(input, "\n====\n", 2);
    std::filesystem::create_directories(fuzz::scratch() / "sunsided");
    fuzz::write_file("sunsided/imu_raw.csv", parts[0]);
    fuzz::write_file("sunsided/mag_raw.csv", parts.size() > 1 ? parts[1] : "");
    path = (fuzz::scratch() / "sunsided").string();
  } else {
    path = fuzz::write_file("recording.csv", input);
  }
  Recording rec;
  try {
    rec = io::load_recording(path, format);
  } catch (const io::RecordingError&) {
    return 0;
  }
  try {
    Replay replay(rec, ReplaySettings{});
    replay.run();
    const ReplaySummary sum = replay.summary();
    fuzz::require(sum.hard_iron_est_uT.allFinite() && sum.hard_iron_3sigma_uT.allFinite(), "a non-finite hard iron");
    fuzz::require(std::isfinite(sum.field_magnitude_est_uT) && std::isfinite(sum.r_uT_used), "a non-finite field or R");
    (void)io::replay_summary_to_json(sum).dump();
  } catch (const std::invalid_argument&) {
    // The replay's own refusals: too few samples in the window, impossible rates, ...
  }
  return 0;
}
