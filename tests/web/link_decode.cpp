// magcone-link-decode: io::decode_link on each line of stdin (a URL hash), for the oracle
// test tests/web/link_oracle.py. Prints per line "json <base64 of the JSON>" or
// "error <message>" or "none".
#include <iostream>
#include <string>

#include "magcone/io/link.hpp"

namespace {

std::string base64(const std::string& bytes) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = (static_cast<unsigned char>(bytes[i]) << 16) | (static_cast<unsigned char>(bytes[i + 1]) << 8) |
                       static_cast<unsigned char>(bytes[i + 2]);
    for (int s = 18; s >= 0; s -= 6) out.push_back(k[(v >> s) & 63u]);
  }
  if (i + 1 == bytes.size()) {
    const unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
    out += std::string{k[(v >> 18) & 63u], k[(v >> 12) & 63u], '=', '='};
  } else if (i + 2 == bytes.size()) {
    const unsigned v = (static_cast<unsigned char>(bytes[i]) << 16) | (static_cast<unsigned char>(bytes[i + 1]) << 8);
    out += std::string{k[(v >> 18) & 63u], k[(v >> 12) & 63u], k[(v >> 6) & 63u], '='};
  }
  return out;
}

}  // namespace

int main() {
  std::string line;
  while (std::getline(std::cin, line)) {
    const magcone::io::LinkContent l = magcone::io::decode_link(line);
    if (!l.error.empty())
      std::cout << "error " << l.error << "\n";
    else if (!l.json.empty())
      std::cout << "json " << base64(l.json) << "\n";
    else
      std::cout << "none\n";
  }
  return 0;
}
