// Scenario links: base64url and raw DEFLATE decoding (link.hpp). The inflater follows
// RFC 1951 section 3.2 with canonical Huffman codes decoded bit by bit (as zlib's puff.c
// does): small, and every malformed stream is an error, never a read past the input.
#include "magcone/io/link.hpp"

#include <array>
#include <cstdint>

#include "magcone/io/text.hpp"

namespace magcone::io {

bool base64url_decode(std::string_view text, std::string& out) {
  out.clear();
  if (text.size() % 4 == 1) return false;
  auto value = [](char c) -> int {
    if (c >= 'A' && c <= 'Z') return c - 'A';
    if (c >= 'a' && c <= 'z') return c - 'a' + 26;
    if (c >= '0' && c <= '9') return c - '0' + 52;
    if (c == '-') return 62;
    if (c == '_') return 63;
    return -1;
  };
  out.reserve(text.size() / 4 * 3 + 2);
  std::uint32_t acc = 0;
  int bits = 0;
  for (char c : text) {
    const int v = value(c);
    if (v < 0) return false;
    acc = (acc << 6) | static_cast<std::uint32_t>(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(static_cast<char>((acc >> bits) & 0xFF));
    }
  }
  return true;
}

namespace {

struct InflateError {
  const char* what;
};

constexpr int kMaxBits = 15;       // longest code
constexpr int kMaxLitLen = 286;    // literal/length symbols that may occur
constexpr int kMaxDist = 30;       // distance symbols that may occur
constexpr int kMaxCodes = kMaxLitLen + kMaxDist;

// A canonical Huffman code: how many codes of each length, and the symbols in code order.
struct Huffman {
  std::array<std::uint16_t, kMaxBits + 1> count{};
  std::array<std::uint16_t, kMaxLitLen + 2> symbol{};
};

// Builds h from the code lengths; returns 0 for a complete code, > 0 for an incomplete one,
// < 0 for an over-subscribed one (which cannot be decoded).
int build(Huffman& h, const std::uint8_t* length, int n) {
  h.count.fill(0);
  for (int s = 0; s < n; ++s) ++h.count[length[s]];
  if (h.count[0] == n) return 0;  // no codes: complete, and any decode fails
  int left = 1;
  for (int len = 1; len <= kMaxBits; ++len) {
    left <<= 1;
    left -= h.count[len];
    if (left < 0) return left;
  }
  std::array<std::uint16_t, kMaxBits + 1> offs{};
  for (int len = 1; len < kMaxBits; ++len) offs[len + 1] = static_cast<std::uint16_t>(offs[len] + h.count[len]);
  for (int s = 0; s < n; ++s)
    if (length[s] != 0) h.symbol[offs[length[s]]++] = static_cast<std::uint16_t>(s);
  return left;
}

class Inflater {
 public:
  Inflater(std::string_view in, std::size_t max_out, std::string& out) : in_(in), max_out_(max_out), out_(out) {}

  void run() {
    bool last = false;
    while (!last) {
      last = bits(1) != 0;
      switch (bits(2)) {
        case 0: stored(); break;
        case 1: fixed(); break;
        case 2: dynamic(); break;
        default: throw InflateError{"a block of the reserved type 3"};
      }
    }
    // The final block ends the stream: only the padding of its last byte may follow.
    if (pos_ != in_.size()) throw InflateError{"data after the end of the compressed stream"};
  }

 private:
  int bits(int need) {
    std::uint32_t val = bitbuf_;
    while (bitcnt_ < need) {
      if (pos_ >= in_.size()) throw InflateError{"the compressed stream ends early"};
      val |= static_cast<std::uint32_t>(static_cast<unsigned char>(in_[pos_++])) << bitcnt_;
      bitcnt_ += 8;
    }
    bitbuf_ = val >> need;
    bitcnt_ -= need;
    return static_cast<int>(val & ((1u << need) - 1u));
  }

  void put(char c) {
    if (out_.size() >= max_out_) throw InflateError{"too large once decompressed"};
    out_.push_back(c);
  }

  void stored() {
    bitbuf_ = 0;  // to the byte boundary
    bitcnt_ = 0;
    if (pos_ + 4 > in_.size()) throw InflateError{"the compressed stream ends early"};
    const auto byte = [&](std::size_t k) { return static_cast<unsigned>(static_cast<unsigned char>(in_[k])); };
    const unsigned len = byte(pos_) | (byte(pos_ + 1) << 8);
    const unsigned nlen = byte(pos_ + 2) | (byte(pos_ + 3) << 8);
    if (len != (~nlen & 0xFFFFu)) throw InflateError{"a stored block's length does not match its complement"};
    pos_ += 4;
    if (pos_ + len > in_.size()) throw InflateError{"the compressed stream ends early"};
    for (unsigned k = 0; k < len; ++k) put(in_[pos_ + k]);
    pos_ += len;
  }

  int decode(const Huffman& h) {
    int code = 0, first = 0, index = 0;
    for (int len = 1; len <= kMaxBits; ++len) {
      code |= bits(1);
      const int count = h.count[len];
      if (code - count < first) return h.symbol[index + (code - first)];
      index += count;
      first += count;
      first <<= 1;
      code <<= 1;
    }
    throw InflateError{"a code that is not in the block's Huffman table"};
  }

  void codes(const Huffman& lencode, const Huffman& distcode) {
    static constexpr std::uint16_t kLenBase[29] = {3,  4,  5,  6,  7,  8,  9,  10, 11,  13,  15,  17,  19,  23, 27,
                                                   31, 35, 43, 51, 59, 67, 83, 99, 115, 131, 163, 195, 227, 258};
    static constexpr std::uint8_t kLenExtra[29] = {0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2,
                                                   2, 3, 3, 3, 3, 4, 4, 4, 4, 5, 5, 5, 5, 0};
    static constexpr std::uint16_t kDistBase[30] = {1,   2,   3,   4,   5,   7,    9,    13,   17,   25,
                                                    33,  49,  65,  97,  129, 193,  257,  385,  513,  769,
                                                    1025, 1537, 2049, 3073, 4097, 6145, 8193, 12289, 16385, 24577};
    static constexpr std::uint8_t kDistExtra[30] = {0, 0, 0, 0, 1, 1, 2, 2, 3, 3, 4, 4, 5, 5, 6,
                                                    6, 7, 7, 8, 8, 9, 9, 10, 10, 11, 11, 12, 12, 13, 13};
    while (true) {
      int symbol = decode(lencode);
      if (symbol < 256) {
        put(static_cast<char>(symbol));
        continue;
      }
      if (symbol == 256) return;
      symbol -= 257;
      if (symbol >= 29) throw InflateError{"an invalid length code"};
      const int len = kLenBase[symbol] + bits(kLenExtra[symbol]);
      symbol = decode(distcode);
      if (symbol >= 30) throw InflateError{"an invalid distance code"};
      const std::size_t dist = kDistBase[symbol] + static_cast<std::size_t>(bits(kDistExtra[symbol]));
      if (dist > out_.size()) throw InflateError{"a distance back past the start of the data"};
      for (int k = 0; k < len; ++k) put(out_[out_.size() - dist]);
    }
  }

  void fixed() {
    static const std::pair<Huffman, Huffman> tables = [] {
      std::uint8_t lengths[288];
      for (int s = 0; s < 144; ++s) lengths[s] = 8;
      for (int s = 144; s < 256; ++s) lengths[s] = 9;
      for (int s = 256; s < 280; ++s) lengths[s] = 7;
      for (int s = 280; s < 288; ++s) lengths[s] = 8;
      std::pair<Huffman, Huffman> t;
      build(t.first, lengths, 288);
      for (int s = 0; s < 30; ++s) lengths[s] = 5;
      build(t.second, lengths, 30);
      return t;
    }();
    codes(tables.first, tables.second);
  }

  void dynamic() {
    static constexpr std::uint8_t kOrder[19] = {16, 17, 18, 0, 8, 7, 9, 6, 10, 5, 11, 4, 12, 3, 13, 2, 14, 1, 15};
    const int nlen = bits(5) + 257, ndist = bits(5) + 1, ncode = bits(4) + 4;
    if (nlen > kMaxLitLen || ndist > kMaxDist) throw InflateError{"too many length or distance codes"};
    std::uint8_t lengths[kMaxCodes] = {};
    for (int k = 0; k < ncode; ++k) lengths[kOrder[k]] = static_cast<std::uint8_t>(bits(3));
    Huffman lencode, distcode;
    if (build(lencode, lengths, 19) != 0) throw InflateError{"an incomplete code-length code"};
    int index = 0;
    while (index < nlen + ndist) {
      int symbol = decode(lencode);
      if (symbol < 16) {
        lengths[index++] = static_cast<std::uint8_t>(symbol);
        continue;
      }
      int repeat = 0;
      std::uint8_t len = 0;
      if (symbol == 16) {
        if (index == 0) throw InflateError{"a repeat with no length before it"};
        len = lengths[index - 1];
        repeat = 3 + bits(2);
      } else if (symbol == 17) {
        repeat = 3 + bits(3);
      } else {
        repeat = 11 + bits(7);
      }
      if (index + repeat > nlen + ndist) throw InflateError{"more code lengths than the block declares"};
      while (repeat-- > 0) lengths[index++] = len;
    }
    if (lengths[256] == 0) throw InflateError{"no end-of-block code"};
    // An incomplete code is allowed only when it is a single code of length 1.
    int err = build(lencode, lengths, nlen);
    if (err < 0 || (err > 0 && nlen - lencode.count[0] != 1)) throw InflateError{"a bad literal/length code"};
    err = build(distcode, lengths + nlen, ndist);
    if (err < 0 || (err > 0 && ndist - distcode.count[0] != 1)) throw InflateError{"a bad distance code"};
    codes(lencode, distcode);
  }

  std::string_view in_;
  std::size_t pos_ = 0;
  std::uint32_t bitbuf_ = 0;
  int bitcnt_ = 0;
  std::size_t max_out_;
  std::string& out_;
};

constexpr const char* kUnknownForm =
    "This link carries no scenario the lab understands (expected #z=… or #j=…); the default scenario is running.";
constexpr const char* kNotBase64 =
    "This link's scenario is damaged: it is not valid base64url. Was the link cut short when it was copied? The running "
    "scenario is unchanged.";
constexpr const char* kNoInflate =
    "This link's scenario is truncated or damaged (it does not decompress). Was the link cut short when it was copied? "
    "The running scenario is unchanged.";
constexpr const char* kTooLarge =
    "This link's scenario is larger than 1 MiB once decompressed: it is not a scenario. The running scenario is unchanged.";
constexpr const char* kNotUtf8 = "This link's scenario is damaged: it is not UTF-8 text. The running scenario is unchanged.";

}  // namespace

std::string inflate_raw(std::string_view compressed, std::size_t max_out, std::string& out) {
  out.clear();
  try {
    Inflater(compressed, max_out, out).run();
  } catch (const InflateError& e) {
    out.clear();
    return e.what;
  }
  return "";
}

LinkContent decode_link(std::string_view hash) {
  LinkContent r;
  if (!hash.empty() && hash.front() == '#') hash.remove_prefix(1);
  if (hash.empty()) return r;
  if (hash.size() < 2 || (hash[0] != 'z' && hash[0] != 'j') || hash[1] != '=') {
    r.error = kUnknownForm;
    return r;
  }
  std::string bytes;
  if (!base64url_decode(hash.substr(2), bytes)) {
    r.error = kNotBase64;
    return r;
  }
  if (hash[0] == 'z') {
    std::string json;
    const std::string problem = inflate_raw(bytes, kMaxLinkJsonBytes, json);
    if (!problem.empty()) {
      r.error = problem == "too large once decompressed" ? kTooLarge : kNoInflate;
      return r;
    }
    bytes = std::move(json);
  } else if (bytes.size() > kMaxLinkJsonBytes) {
    r.error = kTooLarge;
    return r;
  }
  if (!valid_utf8(bytes)) {
    r.error = kNotUtf8;
    return r;
  }
  // As the page's TextDecoder read it: a leading byte order mark is not text.
  if (bytes.compare(0, 3, "\xEF\xBB\xBF") == 0) bytes.erase(0, 3);
  r.json = std::move(bytes);
  return r;
}

}  // namespace magcone::io
