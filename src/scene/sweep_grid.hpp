#pragma once
// The grid of a sweep (`cosim sweep SCENE --grid KEY=VALUES ...`), and reading back
// the JSON a run printed. Read here because both are YAML (JSON is YAML's flow form).
//
//   --grid hand.initial_angle_deg=[30,33,35,37,40]   a YAML flow list of values
//   --grid load.mass_kg=0,0.026,0.052                 or comma-separated scalars
//   --grid simulation.gravity=[[0,0,-9.81],[0,0,-4.9]]  list values as flow lists
//
// Cases are the Cartesian product of the grids, the first grid varying slowest; each
// case is a list of `KEY=VALUE` overrides in the grids' order.
#include <optional>
#include <string>
#include <vector>

#include "src/common/json.hpp"

namespace cosim::app {

struct GridAxis {
  std::string key;
  std::vector<std::string> values;  // as --set takes them
  std::string argument;             // the --grid argument as given
};

// Throws app::Error naming the argument for a missing '=', an empty key or list, a
// value that is not a scalar or flow list, or a YAML syntax error.
GridAxis parse_grid_argument(const std::string& argument);

inline constexpr std::size_t kMaxSweepCases = 100'000;
// The Cartesian product; refuses a key given twice and more than kMaxSweepCases cases.
std::vector<std::vector<std::string>> grid_cases(const std::vector<GridAxis>& axes);

// The JSON text `text` (one object or array, as `cosim ... --json` prints it) as a Json
// value, keys in order, numbers as numbers; nullopt when it is not valid JSON/YAML.
std::optional<Json> json_from_text(const std::string& text);

}  // namespace cosim::app
