// The lab's English / Ukrainian message catalogue (assets/i18n/uk.json, embedded at build
// time): every user-facing text of the panels and the Lab's status messages is written in
// English in the code and looked up here, so the English is also the catalogue's key.
// CLI and error texts from the core stay English.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "magcone/lesson.hpp"

namespace magcone::lab {

struct EmbeddedCatalogue {
  const char* name;   // file stem: the language, e.g. "uk"
  const char* json;   // the file's text
};

// The embedded catalogue files (generated from assets/i18n by magcone_embed_json).
const std::vector<EmbeddedCatalogue>& embedded_catalogues();

// The text in `lang`: `en` itself in English or when the catalogue has no entry (the tests
// make sure every key the code asks for has one). The pointer stays valid for the program.
const char* tr(Language lang, const char* en);

// The catalogue's UI entries, English to Ukrainian.
const std::map<std::string, std::string>& ukrainian_texts();

// A preset scenario's description and lesson paragraph in Ukrainian (the scenario files keep
// their English); nullptr when the catalogue has none for that preset.
struct PresetTexts {
  std::string description;
  std::string lesson;
};
const PresetTexts* ukrainian_preset(const std::string& preset);
const std::map<std::string, PresetTexts>& ukrainian_presets();

// The printf conversions of a format text in order ("%.2f", "%s", "%%" ...), to check that a
// translation takes the same arguments as its English.
std::vector<std::string> printf_conversions(const std::string& format);

// printf into a string: the Lab's status messages and the panels' texts are translated
// formats whose pieces are put together.
#if defined(__GNUC__)
__attribute__((format(printf, 1, 2)))
#endif
std::string format(const char* fmt, ...);

}  // namespace magcone::lab
