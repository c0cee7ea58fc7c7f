// Fuzz target: the live line decoder (io::LineDecoder, line_protocol.hpp). The first byte
// picks the protocol and the longest line; the rest is the device's bytes, fed once whole and
// once cut into chunks (sizes and arrival times from a generator seeded by the input) with
// the stream ended at the last one. Invariants: the two feeds give the same samples and the
// same counts (a chunk boundary changes nothing but the times), every line is accounted for
// once, every sample is finite and within the physical ranges, and time stamps strictly
// increase.
#include <cmath>
#include <random>
#include <vector>

#include "fuzz_support.hpp"
#include "magcone/io/line_protocol.hpp"

using namespace magcone;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  io::LineDecoderSettings s;
  s.protocol = static_cast<io::LineProtocol>(data[0] % 4);
  s.max_line_bytes = (data[0] & 4) ? 64 : 512;
  const std::string bytes = fuzz::text(data + 1, size - 1);

  io::LineDecoder whole(s), cut(s);
  std::vector<io::LiveSample> a, b;
  whole.feed(bytes, 0.0, a);
  whole.finish(a);
  std::mt19937 rng(static_cast<unsigned>(size * 2654435761u));
  double t = 0.0;
  for (std::size_t at = 0; at < bytes.size();) {
    const std::size_t n = std::min<std::size_t>(bytes.size() - at, 1 + rng() % 64);
    t += (rng() % 8 == 0) ? 2.0 : 0.001 * (rng() % 30);
    cut.feed(bytes.data() + at, n, t, b);
    at += n;
  }
  cut.finish(b);

  fuzz::require(a.size() == b.size(), "chunking changed the sample count");
  const io::LineStats &sa = whole.stats(), &sb = cut.stats();
  fuzz::require(sa.lines == sb.lines && sa.skipped == sb.skipped && sa.text_lines == sb.text_lines &&
                    sa.other_protocol == sb.other_protocol && sa.headers == sb.headers,
                "chunking changed the counts");
  for (const io::LineStats* st : {&sa, &sb})
    fuzz::require(st->lines == st->samples + st->skipped_total() + st->text_lines + st->other_protocol +
                                   st->calibration_echoes + st->headers,
                  "a line counted twice or not at all");
  fuzz::require(sa.bytes == bytes.size() && sb.bytes == bytes.size(), "bytes miscounted");
  for (std::size_t i = 0; i < a.size(); ++i) {
    fuzz::require(a[i].gyro_body_rad_s == b[i].gyro_body_rad_s && a[i].accel_body_m_s2 == b[i].accel_body_m_s2 &&
                      a[i].has_mag == b[i].has_mag && (!a[i].has_mag || a[i].mag_body_uT == b[i].mag_body_uT),
                  "chunking changed a sample");
    for (const io::LiveSample* x : {&a[i], &b[i]}) {
      fuzz::require(std::isfinite(x->t_s) && x->gyro_body_rad_s.allFinite() && x->accel_body_m_s2.allFinite() &&
                        x->mag_body_uT.allFinite(),
                    "a non-finite sample");
      fuzz::require(x->gyro_body_rad_s.cwiseAbs().maxCoeff() <= 1e5 * kRadPerDeg &&
                        x->accel_body_m_s2.cwiseAbs().maxCoeff() <= 2000.0 && x->mag_body_uT.cwiseAbs().maxCoeff() <= 1e5,
                    "a sample beyond the physical ranges");
    }
    if (i > 0) fuzz::require(b[i].t_s > b[i - 1].t_s, "time stamps do not increase");
  }
  return 0;
}
