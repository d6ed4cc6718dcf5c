// The archives' non-template parts (src/scene/archive.hpp): schema entries from a
// visit's Meta, the default text of a number, and the did-you-mean suffix.
#include "src/scene/archive.hpp"

#include <cstdio>
#include <cstdlib>
#include <utility>

#include "src/common/text.hpp"

namespace cosim::app::scene_detail {

// The shorter of the fixed ("0.004", "1000") and exponent ("6.1e6", "1e-4") forms that
// read back as `v`; the exponent form only when it is at least two characters shorter.
std::string default_number_text(double v) {
  char buf[64];
  std::string fixed, exponent;
  for (int decimals = 0; decimals <= 20 && fixed.empty(); ++decimals) {
    std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
    if (std::strtod(buf, nullptr) == v) fixed = buf;
  }
  for (int digits = 0; digits <= 17 && exponent.empty(); ++digits) {
    std::snprintf(buf, sizeof buf, "%.*e", digits, v);
    if (std::strtod(buf, nullptr) == v) exponent = buf;
  }
  // "6.1e+06" -> "6.1e6", "1e-04" -> "1e-4".
  const std::size_t e = exponent.find('e');
  if (e != std::string::npos) {
    std::string mantissa = exponent.substr(0, e), power = exponent.substr(e + 1);
    const bool negative = power[0] == '-';
    power = power.substr(1);
    while (power.size() > 1 && power[0] == '0') power.erase(0, 1);
    exponent = mantissa + "e" + (negative ? "-" : "") + power;
  }
  if (fixed.empty() || (!exponent.empty() && exponent.size() + 2 <= fixed.size())) return exponent;
  return fixed;
}

SchemaEntry& SchemaArchive::add(const std::string& key, SchemaType type, const Meta& m, std::string default_value) {
  out_.push_back({});
  SchemaEntry& e = out_.back();
  e.path = join_pattern(prefix_, key);
  e.type = type;
  e.unit = m.unit;
  e.default_value = m.has_default ? std::move(default_value) : "";
  e.default_doc = m.default_doc;
  e.required = m.is_required;
  e.has_min = m.has_min, e.min_open = m.min_open, e.min = m.min;
  e.has_max = m.has_max, e.max_open = m.max_open, e.max = m.max;
  e.nonzero = m.is_nonzero;
  e.extensions = m.file_extensions;
  e.one_of_required = m.one_alternative_required;
  e.only_for = m.only_for_who;
  e.required_for = m.required_for_who;
  e.doc = m.doc;
  if (std::exchange(next_is_alternative_, false)) alternatives_.push_back(key);
  return e;
}

std::string suggestion(const std::string& name, const std::vector<std::string>& names) {
  const std::string guess = did_you_mean(name, names);
  if (!guess.empty()) return " (did you mean '" + guess + "'?)";
  return names.empty() ? std::string(" (there are none)") : "; known: " + join(names);
}

}  // namespace cosim::app::scene_detail
