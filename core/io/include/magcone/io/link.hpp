// Scenario links: the web lab's address carries the running scenario after '#':
//   #z=<base64url of the scenario JSON compressed as raw DEFLATE (RFC 1951)>
//   #j=<base64url of the plain JSON>   (where the browser has no CompressionStream)
// The page encodes (CompressionStream "deflate-raw"); decoding is here, in C++, so that the
// same code runs in the page and natively (tests, fuzzing). decode_link gives the JSON text
// or the message the page shows for a link that is not one (unknown form, not base64url,
// does not decompress, larger than kMaxLinkJsonBytes once decompressed, not UTF-8); the
// JSON itself is then checked like any scenario (scenario_io.hpp).
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace magcone::io {

// A scenario is a few kilobytes; a link may not decompress to more than this.
constexpr std::size_t kMaxLinkJsonBytes = std::size_t{1} << 20;

struct LinkContent {
  std::string json;   // the scenario JSON, when the link carries one
  std::string error;  // else why not, for the page (both empty: no link at all)
};

// hash: location.hash, with or without its leading '#'.
LinkContent decode_link(std::string_view hash);

// base64url without padding ([A-Za-z0-9_-], length % 4 != 1), as the page writes it.
bool base64url_decode(std::string_view text, std::string& out);

// Raw DEFLATE: stored, fixed and dynamic Huffman blocks up to the final one, nothing after
// it, at most max_out bytes of output. Returns "" on success, else what is wrong.
std::string inflate_raw(std::string_view compressed, std::size_t max_out, std::string& out);

}  // namespace magcone::io
