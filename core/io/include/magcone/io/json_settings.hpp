// JSON for every settings struct, through its describe() (settings.hpp): the writer emits
// every field; the reader starts from the struct's defaults, so a missing key keeps its
// documented default, and rejects unknown keys, wrong types, non-finite and out-of-range
// values with a message naming the key path (e.g. "filter.field_aid.sigma_uT").
#pragma once

#include <cmath>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "magcone/io/text.hpp"
#include "magcone/settings.hpp"

namespace magcone::io {

using Json = nlohmann::json;

// A problem with a scenario or settings file; what() names the source and the key path.
class SettingsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

inline std::string format_number(double v) {
  std::ostringstream os;
  os.precision(12);
  os << v;
  return os.str();
}

class JsonWriter {
 public:
  Json json = Json::object();

  template <class T>
  void field(const char* name, T& value, const Meta&) {
    json[name] = value;
  }
  void field(const char* name, Vec3& v, const Meta&) { json[name] = Json::array({v.x(), v.y(), v.z()}); }
  void field(const char* name, Mat3& m, const Meta&) {
    Json rows = Json::array();
    for (int r = 0; r < 3; ++r) rows.push_back(Json::array({m(r, 0), m(r, 1), m(r, 2)}));
    json[name] = rows;
  }
  template <class E>
  void choice(const char* name, E& value, const Choices<E>& choices, const Meta&) {
    json[name] = choices.name_of(value);
  }
  template <class S>
  void object(const char* name, S& sub, const Meta&) {
    JsonWriter w;
    describe(w, sub);
    json[name] = std::move(w.json);
  }
  template <class S>
  void list(const char* name, std::vector<S>& items, const Meta&) {
    Json arr = Json::array();
    for (S& item : items) {
      JsonWriter w;
      describe(w, item);
      arr.push_back(std::move(w.json));
    }
    json[name] = std::move(arr);
  }
};

class JsonReader {
 public:
  JsonReader(const Json& json, std::string path) : json_(json), path_(std::move(path)) {
    // path_ ends in "." ("gyro.", "motion.segments[0]."); fail() would prefix it a second time.
    if (!json_.is_object())
      throw SettingsError((path_.empty() ? std::string("(top level)") : path_.substr(0, path_.size() - 1)) +
                          ": must be a JSON object");
  }

  void field(const char* name, double& v, const Meta& m) {
    if (const Json* x = take(name)) v = number(*x, name, m);
  }
  void field(const char* name, int& v, const Meta& m) {
    if (const Json* x = take(name)) {
      if (!x->is_number_integer()) fail(name, "must be an integer");
      // An unsigned value above INT64_MAX must not be read as a signed one (2^64 - 1 is not -1).
      const double d = x->is_number_unsigned() ? static_cast<double>(x->get<std::uint64_t>())
                                               : static_cast<double>(x->get<std::int64_t>());
      check_range(d, name, m);
      v = static_cast<int>(d);
    }
  }
  void field(const char* name, std::uint64_t& v, const Meta& m) {
    if (const Json* x = take(name)) {
      if (!(x->is_number_unsigned() || (x->is_number_integer() && x->get<long long>() >= 0)))
        fail(name, "must be a non-negative integer");
      const auto u = x->get<std::uint64_t>();
      check_range(static_cast<double>(u), name, m);
      v = u;
    }
  }
  void field(const char* name, bool& v, const Meta&) {
    if (const Json* x = take(name)) {
      if (!x->is_boolean()) fail(name, "must be true or false");
      v = x->get<bool>();
    }
  }
  void field(const char* name, std::string& v, const Meta&) {
    if (const Json* x = take(name)) {
      if (!x->is_string()) fail(name, "must be a string");
      v = x->get<std::string>();
      if (!valid_utf8(v)) fail(name, "is not valid UTF-8 text");
    }
  }
  void field(const char* name, Vec3& v, const Meta& m) {
    if (const Json* x = take(name)) {
      if (!x->is_array() || x->size() != 3) fail(name, "must be an array of 3 numbers");
      Vec3 out;
      for (int i = 0; i < 3; ++i) out[i] = number((*x)[i], std::string(name) + "[" + std::to_string(i) + "]", m);
      v = out;
    }
  }
  void field(const char* name, Mat3& v, const Meta& m) {
    if (const Json* x = take(name)) {
      if (!x->is_array() || x->size() != 3) fail(name, "must be 3 rows of 3 numbers");
      Mat3 out;
      for (int r = 0; r < 3; ++r) {
        const Json& row = (*x)[r];
        const std::string row_name = std::string(name) + "[" + std::to_string(r) + "]";
        if (!row.is_array() || row.size() != 3) fail(row_name, "must be an array of 3 numbers");
        for (int c = 0; c < 3; ++c) out(r, c) = number(row[c], row_name + "[" + std::to_string(c) + "]", m);
      }
      v = out;
    }
  }
  template <class E>
  void choice(const char* name, E& value, const Choices<E>& choices, const Meta&) {
    if (const Json* x = take(name)) {
      std::string allowed;
      for (const auto& [e, n] : choices.items) allowed += std::string(allowed.empty() ? "" : ", ") + "\"" + n + "\"";
      if (!x->is_string()) fail(name, "must be one of " + allowed);
      const std::string s = x->get<std::string>();
      for (const auto& [e, n] : choices.items) {
        if (s == n) {
          value = e;
          return;
        }
      }
      fail(name, "\"" + s + "\" is not one of " + allowed);
    }
  }
  template <class S>
  void object(const char* name, S& sub, const Meta&) {
    if (const Json* x = take(name)) {
      JsonReader r(*x, path_ + name + ".");
      describe(r, sub);
      r.finish();
    }
  }
  template <class S>
  void list(const char* name, std::vector<S>& items, const Meta&) {
    if (const Json* x = take(name)) {
      if (!x->is_array()) fail(name, "must be an array");
      std::vector<S> out;
      for (std::size_t i = 0; i < x->size(); ++i) {
        S item{};
        JsonReader r((*x)[i], path_ + name + "[" + std::to_string(i) + "].");
        describe(r, item);
        r.finish();
        out.push_back(std::move(item));
      }
      items = std::move(out);
    }
  }

  // Rejects keys the struct does not have (typos must not pass silently).
  void finish() const {
    for (auto it = json_.begin(); it != json_.end(); ++it)
      if (!seen_.count(it.key())) fail(it.key(), "unknown key");
  }

 private:
  const Json* take(const char* name) {
    seen_.insert(name);
    auto it = json_.find(name);
    return it == json_.end() ? nullptr : &*it;
  }
  [[noreturn]] void fail(const std::string& name, const std::string& problem) const {
    throw SettingsError(path_ + name + ": " + problem);
  }
  void check_range(double d, const std::string& name, const Meta& m) const {
    if (d < m.min || d > m.max) {
      const std::string unit = m.unit && *m.unit ? std::string(" ") + m.unit : "";
      fail(name, "must be in [" + format_number(m.min) + ", " + format_number(m.max) + "]" + unit + ", got " + format_number(d));
    }
  }
  double number(const Json& x, const std::string& name, const Meta& m) const {
    if (!x.is_number()) fail(name, x.is_null() ? "must be a number (null is not one; NaN cannot be written in JSON)" : "must be a number");
    const double d = x.get<double>();
    if (!std::isfinite(d)) fail(name, "must be finite");
    check_range(d, name, m);
    return d;
  }

  const Json& json_;
  std::string path_;
  std::set<std::string> seen_;
};

template <class S>
Json to_json(const S& settings) {
  S copy = settings;
  JsonWriter w;
  describe(w, copy);
  return w.json;
}

// Reads S from JSON over base: a missing key keeps base's value; throws SettingsError.
template <class S>
S from_json_over(const Json& json, S base, const std::string& path = "") {
  JsonReader r(json, path);
  describe(r, base);
  r.finish();
  return base;
}

// Reads S from JSON, defaults for missing keys; throws SettingsError.
template <class S>
S from_json(const Json& json, const std::string& path = "") {
  return from_json_over(json, S{}, path);
}

}  // namespace magcone::io
