// Fuzz target: the page's URL-hash decoder (io::decode_link): any hash gives either nothing,
// a message, or at most kMaxLinkJsonBytes of UTF-8 JSON text, which then parses as a
// scenario or is refused with a message. The inflater alone is driven too.
#include "fuzz_support.hpp"
#include "magcone/io/link.hpp"
#include "magcone/io/scenario_io.hpp"
#include "magcone/io/text.hpp"

using namespace magcone;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string hash = fuzz::text(data, size);
  const io::LinkContent link = io::decode_link(hash);
  fuzz::require(link.json.empty() || link.error.empty(), "a link with both a scenario and an error");
  fuzz::require(link.json.size() <= io::kMaxLinkJsonBytes, "a link larger than the limit");
  fuzz::require(io::valid_utf8(link.json), "a link that is not UTF-8");
  fuzz::require(io::valid_utf8(link.error), "a message that is not UTF-8");
  if (!link.json.empty()) {
    try {
      (void)io::parse_scenario(link.json, "link");
    } catch (const io::SettingsError&) {
    }
  }
  std::string out;
  const std::string problem = io::inflate_raw(hash, 1 << 16, out);
  fuzz::require(problem.empty() || out.empty(), "a failed inflate left output");
  return 0;
}
