// magcone-cli serial and calibration (live_commands.hpp).
#include "live_commands.hpp"

#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <thread>

#include "magcone/io/calibration_io.hpp"
#include "magcone/io/live_json.hpp"
#include "magcone/io/live_source.hpp"
#include "magcone/io/phyphox_io.hpp"
#include "magcone/io/recording_io.hpp"
#include "magcone/io/text.hpp"
#ifdef MAGCONE_HAVE_SERIAL
#include "magcone/serial/serial_port.hpp"
#endif

namespace magcone::cli {

namespace {

using io::Json;

struct Usage : std::runtime_error {
  using std::runtime_error::runtime_error;
};
struct Output : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Runs f, turning its errors into this program's messages and exit codes.
int guarded(const std::function<int()>& f) {
  try {
    return f();
  } catch (const Usage& e) {
    std::fprintf(stderr, "magcone-cli: %s\n(see magcone-cli --help)\n", e.what());
    return 2;
  } catch (const Output& e) {
    std::fprintf(stderr, "magcone-cli: %s\n", e.what());
    return 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "magcone-cli: %s\n", e.what());
    return 1;
  }
}

double number(const std::string& flag, const std::string& text, double min, double max) {
  double v = 0.0;
  if (!io::parse_decimal(text, v) || !std::isfinite(v) || v < min || v > max)
    throw Usage(flag + ": '" + io::excerpt(text) + "' is not a number in [" + io::format_number(min) + ", " +
                io::format_number(max) + "]");
  return v;
}

void write_file(const std::string& path, const std::string& bytes) {
  if (path == "-") {
    std::cout << bytes << std::flush;
    return;
  }
  std::ofstream out(path, std::ios::binary);
  if (!out) throw Output(path + ": cannot open for writing");
  out << bytes;
  out.flush();
  if (!out) throw Output(path + ": write error");
}

std::atomic<bool> g_stop{false};
extern "C" void on_stop_signal(int) { g_stop = true; }

#ifdef MAGCONE_HAVE_SERIAL
std::unique_ptr<io::DecodingSource> open_source(const std::string& port, int baud, const io::LineDecoderSettings& s) {
  std::string error;
  std::unique_ptr<serial::SerialPort> p = serial::SerialPort::open(port, baud, error);
  if (!p) throw std::runtime_error(error);
  return std::make_unique<io::DecodingSource>(std::move(p), s);
}

// The serial commands' summary of skipped lines (the Wasm build has no serial commands).
std::string skipped_text(const io::LineStats& s) {
  std::string out;
  for (std::size_t r = 0; r < io::kSkipReasonCount; ++r)
    if (s.skipped[r]) out += std::string(out.empty() ? "" : ", ") + io::skip_reason_name(static_cast<io::SkipReason>(r)) + " " + std::to_string(s.skipped[r]);
  return out.empty() ? "none" : out;
}

#endif

}  // namespace

std::function<int()> add_serial(CLI::App& app) {
  auto* c = app.add_subcommand("serial", "A live board over USB serial: list the ports, or record its lines");
  struct A {
    std::vector<std::string> positional;
    std::string baud = "115200", protocol = "auto", rate, csv, seconds, stats;
    bool json = false, quiet = false;
  };
  auto a = std::make_shared<A>();
  c->add_option("ACTION", a->positional, "list, or record PORT")->type_name("")->expected(0, 3);
  c->add_option("--baud", a->baud, "record: the port's baud rate (default 115200, MotionCal's)")->type_name("N");
  c->add_option("--protocol", a->protocol, "record: auto, raw (MotionCal Raw:), uni (Adafruit Uni:) or generic")->type_name("P");
  c->add_option("--rate", a->rate, "record: the first guess of a Raw:/Uni: sketch's rate in Hz (default 100)")->type_name("HZ");
  c->add_option("--csv", a->csv, "record: write the samples as a generic recording")->type_name("OUT.csv");
  c->add_option("--seconds", a->seconds, "record: stop after S seconds (default: when the board hangs up, or Ctrl+C)")->type_name("S");
  c->add_option("--stats", a->stats, "record: write the counts as JSON (- for stdout)")->type_name("OUT.json");
  c->add_flag("--json", a->json, "list: as JSON");
  c->add_flag("--quiet", a->quiet, "record: no progress, no report");
  c->footer("record reads MotionCal's Raw: lines (and Adafruit's Uni:, or generic CSV rows), skips and counts every line\n"
            "that does not parse, and ends when the board hangs up (unplugged), after --seconds, or on Ctrl+C, keeping\n"
            "what was recorded. The CSV replays with: magcone-cli replay OUT.csv --format generic\n"
            "\nexit codes: 0 ok, 1 the port cannot be opened or no sample arrived, 2 bad command line, 3 cannot write output");
  return [a] {
    return guarded([a]() -> int {
      if (a->positional.empty()) throw Usage("serial: give list or record PORT");
      const std::string action = a->positional[0];
      if (action == "list") {
        if (a->positional.size() > 1) throw Usage("serial list: unexpected argument '" + io::excerpt(a->positional[1]) + "'");
#ifdef MAGCONE_HAVE_SERIAL
        std::string error;
        const auto ports = serial::list_ports(&error);
        if (!error.empty()) throw std::runtime_error("cannot list the serial ports (" + error + ")");
        if (a->json) {
          Json arr = Json::array();
          for (const auto& p : ports)
            arr.push_back({{"path", io::utf8_escaped(p.path)}, {"description", io::utf8_escaped(p.description)},
                           {"transport", p.transport}, {"usb_vid", p.usb_vid}, {"usb_pid", p.usb_pid},
                           {"usb_manufacturer", io::utf8_escaped(p.usb_manufacturer)}, {"usb_product", io::utf8_escaped(p.usb_product)},
                           {"usb_serial", io::utf8_escaped(p.usb_serial)}});
          std::cout << arr.dump(2) << "\n";
          return 0;
        }
        if (ports.empty()) std::printf("no serial ports\n");
        for (const auto& p : ports) {
          char id[32] = "";
          if (p.usb_vid >= 0) std::snprintf(id, sizeof id, "%04x:%04x", p.usb_vid, p.usb_pid);
          std::printf("%-20s %-9s %-9s %s\n", io::utf8_escaped(p.path).c_str(), p.transport.c_str(), id,
                      io::utf8_escaped(p.description).c_str());
        }
        return 0;
#else
        throw std::runtime_error("serial ports need the native build");
#endif
      }
      if (action != "record") throw Usage("serial: unknown action '" + io::excerpt(action) + "' (list, record)");
      if (a->positional.size() != 2) throw Usage("serial record needs one PORT (magcone-cli serial list shows them)");
      io::LineDecoderSettings settings;
      bool known = false;
      for (const auto& [p, name] : io::line_protocol_choices().items)
        if (a->protocol == name) settings.protocol = p, known = true;
      if (!known) throw Usage("--protocol: '" + io::excerpt(a->protocol) + "' is not auto, raw, uni or generic");
      const int baud = static_cast<int>(number("--baud", a->baud, 50, 1e7));
      if (!a->rate.empty()) settings.clock.nominal_rate_hz = number("--rate", a->rate, 1, 10000);
      const double seconds = a->seconds.empty() ? 0.0 : number("--seconds", a->seconds, 0.01, 1e7);
#ifdef MAGCONE_HAVE_SERIAL
      std::ofstream csv;
      std::unique_ptr<io::LiveRecorder> recorder;
      if (!a->csv.empty()) {
        csv.open(a->csv, std::ios::binary);
        if (!csv) throw Output(a->csv + ": cannot open for writing");
        recorder = std::make_unique<io::LiveRecorder>(csv);
      }
      const auto source = open_source(a->positional[1], baud, settings);
      if (!a->quiet) std::fprintf(stderr, "magcone-cli: recording %s (Ctrl+C stops)\n", source->name().c_str());
      g_stop = false;
      auto old_int = std::signal(SIGINT, on_stop_signal);
      auto old_term = std::signal(SIGTERM, on_stop_signal);
      const auto t0 = std::chrono::steady_clock::now();
      auto last_report = t0;
      std::vector<io::LiveSample> batch;
      double first_t = NAN, last_t = NAN;
      std::string why = "stopped";
      while (true) {
        batch.clear();
        const bool open = source->poll(batch);
        for (const io::LiveSample& s : batch) {
          if (recorder) recorder->write(s);
          if (std::isnan(first_t)) first_t = s.t_s;
          last_t = s.t_s;
        }
        if (!open) {
          why = source->end_message();
          break;
        }
        const auto now = std::chrono::steady_clock::now();
        const double elapsed = std::chrono::duration<double>(now - t0).count();
        if (g_stop) break;
        if (seconds > 0.0 && elapsed >= seconds) {
          why = "after " + io::format_number(seconds) + " s";
          break;
        }
        if (!a->quiet && now - last_report >= std::chrono::seconds(1)) {
          last_report = now;
          std::fprintf(stderr, "magcone-cli: %.0f s: %zu samples, %zu lines skipped\n", elapsed, source->stats().samples,
                       source->stats().skipped_total());
        }
        if (batch.empty()) std::this_thread::sleep_for(std::chrono::milliseconds(2));
      }
      std::signal(SIGINT, old_int);
      std::signal(SIGTERM, old_term);
      if (csv.is_open()) {
        csv.flush();
        if (!csv) throw Output(a->csv + ": write error");
      }
      const io::LineStats& st = source->stats();
      const double span = st.samples > 1 ? last_t - first_t : 0.0;
      const char* protocol = io::line_protocol_choices().name_of(source->protocol());
      Json j{{"port", source->name()}, {"protocol", protocol}, {"ended", why}, {"duration_s", span},
             {"rate_hz", span > 0 ? (st.samples - 1) / span : 0.0}, {"stats", io::line_stats_to_json(st)}};
      if (!a->csv.empty()) j["csv"] = a->csv;
      if (!a->stats.empty()) write_file(a->stats, j.dump(2) + "\n");
      if (!a->quiet && a->stats != "-") {
        std::printf("%s: %s lines, ended: %s\n", source->name().c_str(), protocol, why.c_str());
        std::printf("%zu samples over %.2f s (%.1f Hz), %zu gaps; lines skipped: %s; other lines: %zu text, %zu %s, %zu Cal1:/Cal2:\n",
                    st.samples, span, span > 0 ? (st.samples - 1) / span : 0.0, st.gaps, skipped_text(st).c_str(), st.text_lines,
                    st.other_protocol, "of the other protocol", st.calibration_echoes);
        if (recorder) std::printf("recorded to %s (magcone-cli replay %s --format generic)\n", a->csv.c_str(), a->csv.c_str());
      }
      if (st.samples == 0) throw std::runtime_error("no sample arrived from " + source->name() + " (check the baud rate and the sketch)");
      return 0;
#else
      (void)baud;
      (void)seconds;
      throw std::runtime_error("serial ports need the native build");
#endif
    });
  };
}

std::function<int()> add_calibration(CLI::App& app) {
  auto* c = app.add_subcommand("calibration", "A magnetometer calibration (JSON) as JSON, C header, MotionCal's packet, or sent to a board");
  struct A {
    std::vector<std::string> positional;
    std::string json, header, packet, send, baud = "115200", confirm = "3";
    bool quiet = false;
  };
  auto a = std::make_shared<A>();
  c->add_option("CAL", a->positional, "the calibration (magcone-calibration JSON)")->type_name("CAL.json")->expected(0, 2);
  c->add_option("--json", a->json, "write it again as JSON, with the sensor-axes values (- for stdout)")->type_name("OUT.json");
  c->add_option("--header", a->header, "write a C header with the sensor-axes values")->type_name("OUT.h");
  c->add_option("--packet", a->packet, "write MotionCal's 68-byte calibration packet")->type_name("OUT.bin");
  c->add_option("--send", a->send, "send the packet to a board running a MotionCal sketch")->type_name("PORT");
  c->add_option("--baud", a->baud, "--send: the port's baud rate (default 115200)")->type_name("N");
  c->add_option("--confirm", a->confirm, "--send: seconds to wait for the board's Cal1:/Cal2: echo (default 3; 0: do not wait)")->type_name("S");
  c->add_flag("--quiet", a->quiet, "no report");
  c->footer("The calibration's model: m_corrected = soft_iron * (m - hard_iron), in FRD body axes and, through\n"
            "sensor_axes, in the device's own (README \"Your own sensor\"). The sketch echoes what it stored in Cal1:\n"
            "and Cal2: lines; --send compares them with what it sent, as MotionCal does.\n"
            "\nexit codes: 0 ok, 1 bad calibration, port or no confirmation, 2 bad command line, 3 cannot write output");
  return [a] {
    return guarded([a]() -> int {
      if (a->positional.size() != 1) throw Usage("calibration needs one CAL.json");
      const io::MagCalibration cal = io::load_calibration(a->positional[0]);
      io::MotionCalPacketBytes packet;
      try {
        packet = io::encode_motioncal_packet(io::motioncal_calibration(cal));
      } catch (const std::invalid_argument& e) {
        throw std::runtime_error(a->positional[0] + ": " + e.what());
      }
      if (!a->json.empty()) write_file(a->json, io::calibration_to_json(cal).dump(2) + "\n");
      if (!a->header.empty()) write_file(a->header, io::calibration_c_header(cal));
      if (!a->packet.empty()) write_file(a->packet, std::string(packet.begin(), packet.end()));
      if (!a->quiet && a->json != "-" && a->header != "-" && a->packet != "-") {
        const Vec3 b = io::hard_iron_sensor_uT(cal);
        std::printf("%s: hard iron (sensor axes %s) %.3f %.3f %.3f uT, field %.3f uT, CRC-16 0x%02x%02x\n", a->positional[0].c_str(),
                    io::sensor_axes_choices().name_of(cal.sensor_axes), b.x(), b.y(), b.z(), cal.field_uT, packet[67], packet[66]);
      }
      if (a->send.empty()) return 0;
      const int baud = static_cast<int>(number("--baud", a->baud, 50, 1e7));
      const double confirm_s = number("--confirm", a->confirm, 0, 600);
#ifdef MAGCONE_HAVE_SERIAL
      const auto source = open_source(a->send, baud, {});
      if (!source->write(packet.data(), packet.size()))
        throw std::runtime_error(source->name() + ": cannot send the packet (" + source->stream().error() + ")");
      if (!a->quiet) std::printf("sent the 68-byte packet to %s\n", source->name().c_str());
      if (confirm_s == 0.0) return 0;
      const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(confirm_s);
      std::vector<io::LiveSample> ignored;
      const io::MotionCalCalibration sent = io::motioncal_calibration(cal);
      // Echoes printed before the packet arrived hold the old calibration: only a match counts.
      while (std::chrono::steady_clock::now() < until) {
        ignored.clear();
        const bool open = source->poll(ignored);
        if (io::echo_confirms(source->calibration_echo(), sent)) {
          if (!a->quiet) std::printf("the board confirmed the calibration (its Cal1:/Cal2: lines)\n");
          return 0;
        }
        if (!open) throw std::runtime_error(source->name() + ": " + source->end_message() + " before confirming the calibration");
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
      }
      throw std::runtime_error(source->name() + ": no Cal1:/Cal2: echo of the calibration within " + io::format_number(confirm_s) +
                               " s (is a MotionCal sketch running? --confirm 0 does not wait)");
#else
      (void)baud;
      (void)confirm_s;
      throw std::runtime_error("serial ports need the native build");
#endif
    });
  };
}

std::string phyphox_note(const std::string& path) {
  io::PhyphoxNotes notes;
  try {
    io::load_phyphox(path, &notes);
  } catch (const std::exception&) {
    return "";
  }
  std::string out;
  if (notes.magnetometer_calibrated)
    out += "phyphox: the phone calibrated its magnetometer (accuracy not 0): it removed the hard iron itself; record again with the "
           "uncalibrated magnetometer (phyphox's menu)\n";
  if (notes.pauses > 0) out += "phyphox: " + std::to_string(notes.pauses) + " pause(s), replayed as gaps in time (meta/time.csv)\n";
  if (!notes.has_time_reference)
    out += "phyphox: no meta/time.csv (the CSV alone): a pause in the recording would not show as a gap\n";
  return out;
}

}  // namespace magcone::cli
