// Live sources over byte streams, and live sessions as generic recordings (live_source.hpp).
#include "magcone/io/live_source.hpp"

#include <chrono>
#include <cstdio>

namespace magcone::io {

bool PushByteStream::read_available(std::string& out) {
  out += buffer_;
  buffer_.clear();
  return !ended_;
}

bool PushByteStream::write(const std::uint8_t* data, std::size_t n) {
  if (ended_) return false;
  written_.append(reinterpret_cast<const char*>(data), n);
  return true;
}

DecodingSource::DecodingSource(std::unique_ptr<ByteStream> stream, const LineDecoderSettings& settings,
                               std::function<double()> now_s)
    : stream_(std::move(stream)), decoder_(settings), now_s_(std::move(now_s)) {
  if (!now_s_) {
    const auto t0 = std::chrono::steady_clock::now();
    now_s_ = [t0] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  }
}

bool DecodingSource::poll(std::vector<LiveSample>& out) {
  if (ended_) return false;
  chunk_.clear();
  const bool open = stream_->read_available(chunk_);
  if (!chunk_.empty()) decoder_.feed(chunk_.data(), chunk_.size(), now_s_(), out);
  if (!open) {
    ended_ = true;
    decoder_.finish(out);
    end_message_ = stream_->error().empty() ? "the stream ended" : stream_->error();
  }
  return true;  // this call's samples are handed out; the next one reports the end
}

bool DecodingSource::write(const std::uint8_t* data, std::size_t n) { return !ended_ && stream_->write(data, n); }

std::string live_csv_header() {
  return "t_s,gyr_x_rad_s,gyr_y_rad_s,gyr_z_rad_s,acc_x_m_s2,acc_y_m_s2,acc_z_m_s2,mag_x_uT,mag_y_uT,mag_z_uT\n";
}

std::string live_csv_row(const LiveSample& s) {
  char buf[512];
  int n = std::snprintf(buf, sizeof buf, "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g", s.t_s, s.gyro_body_rad_s.x(),
                        s.gyro_body_rad_s.y(), s.gyro_body_rad_s.z(), s.accel_body_m_s2.x(), s.accel_body_m_s2.y(),
                        s.accel_body_m_s2.z());
  if (s.has_mag)
    n += std::snprintf(buf + n, sizeof buf - static_cast<std::size_t>(n), ",%.17g,%.17g,%.17g\n", s.mag_body_uT.x(),
                       s.mag_body_uT.y(), s.mag_body_uT.z());
  else
    n += std::snprintf(buf + n, sizeof buf - static_cast<std::size_t>(n), ",,,\n");
  return std::string(buf, static_cast<std::size_t>(n));
}

LiveRecorder::LiveRecorder(std::ostream& out) : out_(out) { out_ << live_csv_header(); }

void LiveRecorder::write(const LiveSample& s) {
  out_ << live_csv_row(s);
  ++rows_;
}

Recording live_recording(const std::vector<LiveSample>& samples, const std::string& source) {
  Recording rec;
  rec.source = source;
  rec.format = "generic";
  rec.imu.reserve(samples.size());
  for (const LiveSample& s : samples) append_live_sample(rec, s);
  return rec;
}

void append_live_sample(Recording& rec, const LiveSample& s) {
  rec.imu.push_back({s.t_s, s.gyro_body_rad_s, s.accel_body_m_s2});
  if (s.has_mag) rec.mag.push_back({s.t_s, s.mag_body_uT});
}

}  // namespace magcone::io
