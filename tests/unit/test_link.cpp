// Scenario links (core/io link.hpp): the forms the page writes, each block type of raw
// DEFLATE, and the ways a link can be broken, with the messages the page shows. zlib's own
// output for every preset, level, strategy and window is checked by tests/web/link_oracle.py.
#include <string>

#include <gtest/gtest.h>

#include "magcone/io/link.hpp"
#include "magcone/io/scenario_io.hpp"

namespace {

using namespace magcone;

bool starts(const std::string& s, const std::string& p) { return s.rfind(p, 0) == 0; }

// Raw DEFLATE written by hand: a bit writer (fields LSB first, Huffman codes MSB first).
class Bits {
 public:
  void put(unsigned value, int n) {
    for (int i = 0; i < n; ++i) bit((value >> i) & 1u);
  }
  void code(unsigned code, int n) {
    for (int i = n - 1; i >= 0; --i) bit((code >> i) & 1u);
  }
  std::string bytes() const { return out_ + (count_ ? std::string(1, static_cast<char>(acc_)) : std::string()); }

 private:
  void bit(unsigned b) {
    acc_ |= b << count_;
    if (++count_ == 8) {
      out_.push_back(static_cast<char>(acc_));
      acc_ = 0;
      count_ = 0;
    }
  }
  std::string out_;
  unsigned acc_ = 0;
  int count_ = 0;
};

std::string b64url(const std::string& bytes) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789-_";
  std::string out;
  unsigned acc = 0;
  int bits = 0;
  for (unsigned char c : bytes) {
    acc = (acc << 8) | c;
    bits += 8;
    while (bits >= 6) {
      bits -= 6;
      out.push_back(k[(acc >> bits) & 63u]);
    }
  }
  if (bits > 0) out.push_back(k[(acc << (6 - bits)) & 63u]);
  return out;
}

// A fixed-Huffman block: the literal 'a', then `copies` copies of 258 bytes at distance 1.
std::string fixed_run(int copies, bool final_block = true) {
  Bits b;
  b.put(final_block ? 1 : 0, 1);
  b.put(1, 2);              // fixed Huffman
  b.code(0x30 + 'a', 8);    // literal 'a'
  for (int k = 0; k < copies; ++k) {
    b.code(0xC0 + 5, 8);    // length symbol 285: 258
    b.code(0, 5);           // distance symbol 0: 1
  }
  b.code(0, 7);             // end of block
  return b.bytes();
}

TEST(Link, NoLinkAndUnknownForms) {
  for (const char* none : {"", "#"}) {
    const io::LinkContent l = io::decode_link(none);
    EXPECT_TRUE(l.json.empty() && l.error.empty()) << none;
  }
  for (const char* bad : {"#scenario=abc", "#z", "#x=abc", "#Z=abc", "z:abc"})
    EXPECT_TRUE(starts(io::decode_link(bad).error, "This link carries no scenario the lab understands")) << bad;
  for (const char* bad : {"#z=%%%%", "#j=abc=", "#z=a", "#j=ab cd", "#j=abcde"})
    EXPECT_TRUE(starts(io::decode_link(bad).error, "This link's scenario is damaged: it is not valid base64url")) << bad;
}

TEST(Link, EachBlockTypeDecodes) {
  // Written by Python's zlib (raw DEFLATE, wbits -15): level 0 (stored), Z_FIXED, and the
  // default strategy on a longer scenario (a dynamic block).
  const io::LinkContent stored = io::decode_link("#z=ASYA2f97Im5hbWUiOiAibGluay10ZXN0IiwgImR1cmF0aW9uX3MiOiA1fQ");
  EXPECT_EQ(stored.json, R"({"name": "link-test", "duration_s": 5})") << stored.error;
  const io::LinkContent fixed = io::decode_link("z=q1bKS8xNVbJSUMrJzMvWLUktLlHSUVBKKS1KLMnMz4svBkqZ1gIA");
  EXPECT_EQ(fixed.json, stored.json) << fixed.error;
  const io::LinkContent dynamic = io::decode_link(
      "#z=jZBNjgIhEIX3fYoKazVtO27mBB7AnTEdhGokNkWHn4Ux3n0AGe1M0smsoN7jfY_UowFgxA2yb2Dynm5arC-jFTe2ypZEL5yegraUX3DwAok7bWG0pADJRnWFwTrgUONwiMNgOMEMY2wlPNKUZo_KIAWflFNRoDrFDfep_MdPmkq-6jI6njl9zm3bmZN07CWq4uzaajxXy-wQzWXERXq3SP_663Rvq9v_o9iH1CIWi9-Icp6bCmOGK8JgDQZ0nz1euZO9dikbj7Ndbve_-PVnTfV359fMyGqPr1i72eWe5vkD");
  ASSERT_TRUE(dynamic.error.empty()) << dynamic.error;
  const Scenario s = io::parse_scenario(dynamic.json, "link");
  EXPECT_EQ(s.name, "dynamic-block");
  EXPECT_EQ(s.motion.segments.size(), 3u);
  EXPECT_EQ(s.motion.segments[1].type, SegmentType::kTumble);
  const io::LinkContent plain = io::decode_link("#j=" + b64url(stored.json));
  EXPECT_EQ(plain.json, stored.json);
  // Hand-written: long copies at distance 1, two blocks.
  std::string out;
  EXPECT_EQ(io::inflate_raw(fixed_run(3), 10000, out), "");
  EXPECT_EQ(out, std::string(1 + 3 * 258, 'a'));
}

TEST(Link, BrokenStreamsAreReportedNeverReadPast) {
  const std::string dynamic_b64 =
      "jZBNjgIhEIX3fYoKazVtO27mBB7AnTEdhGokNkWHn4Ux3n0AGe1M0smsoN7jfY_UowFgxA2yb2Dynm5arC-jFTe2ypZEL5yegraUX3DwAok7bWG0pADJRn";
  const std::string truncated = io::decode_link("#z=" + dynamic_b64).error;
  EXPECT_TRUE(starts(truncated, "This link's scenario is truncated or damaged (it does not decompress)")) << truncated;
  std::string out;
  EXPECT_EQ(io::inflate_raw("", 100, out), "the compressed stream ends early");
  EXPECT_EQ(io::inflate_raw(std::string(1, '\x07'), 100, out), "a block of the reserved type 3");
  EXPECT_EQ(io::inflate_raw(std::string("\x01\x05\x00\xfb\xff", 5), 100, out), "a stored block's length does not match its complement");
  EXPECT_EQ(io::inflate_raw(fixed_run(1, false), 10000, out), "the compressed stream ends early");  // no final block
  EXPECT_EQ(io::inflate_raw(fixed_run(1) + "x", 10000, out), "data after the end of the compressed stream");
  EXPECT_TRUE(out.empty());
  // A distance back past the start: 'a' then a copy at distance 2.
  Bits b;
  b.put(1, 1);
  b.put(1, 2);
  b.code(0x30 + 'a', 8);
  b.code(0xC0 + 5, 8);
  b.code(1, 5);  // distance symbol 1: 2
  b.code(0, 7);
  EXPECT_EQ(io::inflate_raw(b.bytes(), 10000, out), "a distance back past the start of the data");
}

TEST(Link, ABombIsStoppedAtTheLimit) {
  // 5000 copies of 258 bytes (1.29 MB) from 8 kB of link.
  const io::LinkContent l = io::decode_link("#z=" + b64url(fixed_run(5000)));
  EXPECT_TRUE(starts(l.error, "This link's scenario is larger than 1 MiB once decompressed")) << l.error;
  EXPECT_TRUE(l.json.empty());
  const io::LinkContent big = io::decode_link("#j=" + b64url(std::string(io::kMaxLinkJsonBytes + 1, ' ')));
  EXPECT_TRUE(starts(big.error, "This link's scenario is larger than 1 MiB")) << big.error;
}

TEST(Link, TextMustBeUtf8) {
  EXPECT_TRUE(starts(io::decode_link("#j=" + b64url("{\"name\": \"\xff\"}")).error,
                     "This link's scenario is damaged: it is not UTF-8 text"));
  // A byte order mark is dropped, as the page's TextDecoder did.
  EXPECT_EQ(io::decode_link("#j=" + b64url("\xEF\xBB\xBF{}")).json, "{}");
}

}  // namespace
