#pragma once
// Small text utilities shared by the readers, the messages and the writers.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace cosim::app {

// `s` without leading and trailing white space (space, tab, CR, LF, FF, VT).
std::string trim(std::string_view s);
// The fields of `s` between `separator`s (an empty `s` gives one empty field).
std::vector<std::string> split(std::string_view s, char separator);
// The items joined with `separator`.
std::string join(const std::vector<std::string>& items, std::string_view separator = ", ");
// The last line of `text` that is not blank, trimmed ("" when there is none): a
// spawned command's one-line error from its stderr.
std::string last_nonempty_line(std::string_view text);
// `s` in lower case (ASCII).
std::string to_lower(std::string_view s);

// A finite number written in full ("1e-3", "+2", " 0.5 " after trim): from_chars, so
// the locale never matters; nullopt for anything else (text, "nan", "inf", "1,5").
std::optional<double> parse_number(std::string_view s);
// "a,b,c" (commas, optional white space) as finite numbers; nullopt when any item is
// not one.
std::optional<std::vector<double>> parse_number_list(std::string_view s);

// printf "%.<digits>g" of v: 10 significant digits by default (messages, docs).
std::string format_number(double v, int digits = 10);
// "value unit", or the value alone for dimensionless ("-") or empty units.
std::string with_unit(const std::string& value, const std::string& unit);

// Optimal-string-alignment (restricted Damerau-Levenshtein) distance, case-insensitive.
int edit_distance(std::string_view a, std::string_view b);
// The closest candidate if it is close enough to be a likely typo (about one edit per
// four characters, at least one, at most three), else "".
std::string did_you_mean(const std::string& word, const std::vector<std::string>& candidates);
// " (did you mean 'X'?)" for the closest candidate, or "".
std::string did_you_mean_suffix(const std::string& word, const std::vector<std::string>& candidates);

}  // namespace cosim::app
