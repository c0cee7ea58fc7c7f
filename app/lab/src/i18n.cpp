// The message catalogue (i18n.hpp): parsed once from the embedded assets/i18n/uk.json.
#include "magcone/lab/i18n.hpp"

#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <unordered_map>

#include <nlohmann/json.hpp>

namespace magcone::lab {

namespace {

struct Catalogue {
  std::map<std::string, std::string> texts;
  std::map<std::string, PresetTexts> presets;
  // The lookup of every frame: hashed, and keyed by the same strings as `texts`.
  std::unordered_map<std::string, const char*> index;
};

const Catalogue& catalogue() {
  static const Catalogue c = [] {
    Catalogue out;
    for (const EmbeddedCatalogue& e : embedded_catalogues()) {
      if (std::strcmp(e.name, "uk") != 0) continue;
      // A malformed catalogue is a build input error: the tests parse it too and fail first.
      const nlohmann::json j = nlohmann::json::parse(e.json);
      for (const auto& [en, uk] : j.at("ui").items()) out.texts[en] = uk.get<std::string>();
      for (const auto& [name, p] : j.at("presets").items())
        out.presets[name] = PresetTexts{p.at("description").get<std::string>(), p.at("lesson").get<std::string>()};
    }
    for (const auto& [en, uk] : out.texts) out.index.emplace(en, uk.c_str());
    return out;
  }();
  return c;
}

}  // namespace

const char* tr(Language lang, const char* en) {
  if (lang == Language::kEn || !en) return en;
  const Catalogue& c = catalogue();
  const auto it = c.index.find(en);
  return it == c.index.end() ? en : it->second;
}

const std::map<std::string, std::string>& ukrainian_texts() { return catalogue().texts; }

const PresetTexts* ukrainian_preset(const std::string& preset) {
  const auto& p = catalogue().presets;
  const auto it = p.find(preset);
  return it == p.end() ? nullptr : &it->second;
}

const std::map<std::string, PresetTexts>& ukrainian_presets() { return catalogue().presets; }

std::string format(const char* fmt, ...) {
  char buf[1024];
  va_list args;
  va_start(args, fmt);
  std::vsnprintf(buf, sizeof buf, fmt, args);
  va_end(args);
  return buf;
}

std::vector<std::string> printf_conversions(const std::string& format) {
  // A '%' followed by anything else is text ("95 % of", "1 % reads"): the code's formats use
  // no space flag, so "% o" is not read as an octal conversion of a percent sign in prose.
  std::vector<std::string> out;
  for (std::size_t i = 0; i < format.size(); ++i) {
    if (format[i] != '%') continue;
    std::size_t k = i + 1;
    while (k < format.size() && format[k] != '\0' && std::strchr("-+#0123456789.hlLzjt", format[k])) ++k;
    if (k < format.size() && format[k] != '\0' && std::strchr("%diouxXeEfFgGaAcsp", format[k])) {
      out.push_back(format.substr(i, k - i + 1));
      i = k;
    }
  }
  return out;
}

}  // namespace magcone::lab
