// Seeded fuzz test of every input the commands read (README "Verification: fuzz
// test"): mutations of the shipped scenes, of the meshes in tests/data, of the
// measured CSV records, the channel map and the records file in data/realbeam, the
// beam's effect library (scenes/effects/beam.yaml), and of `--set` values.
// Each case is checked in process (scene parse + validation + mesh build as
// `cosim check-scene` does, the model build for small scenes, the mesh readers, the
// CSV and channel-map readers); a sampled subset also runs the `cosim` binary
// (check-scene, or a 1 ms run) with a time limit. A case passes when it succeeds or
// fails with a typed error whose message is one line and names a file:line, a key or
// a flag; it fails on a crash (a signal), a time limit passed, an untyped exception
// or a message of several lines.
//
// Every case is derived from (seed, case index) alone, so a failure prints the seed
// and index that replay it: COSIM_FUZZ_SEED=S COSIM_FUZZ_CASE=N test_fuzz
// --gtest_filter=Fuzz.Quick* runs that one case; the mutated input is written to
// fuzz_S_N.<ext> in the working directory.
#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "fe/error.hpp"
#include "fe/mesh_io.hpp"
#include "fe/mesh_quality.hpp"
#include "src/model/fe_mesh_builder.hpp"
#include "src/model/scene_model.hpp"
#include "src/scene/channel_map.hpp"
#include "src/scene/effect_library.hpp"
#include "src/scene/parser.hpp"
#include "src/scene/records_file.hpp"
#include "src/studies/measured_record.hpp"
#include "tests/support/run_command.hpp"

extern char** environ;

namespace cosim::app {
namespace {

namespace fs = std::filesystem;

#if defined(__SANITIZE_ADDRESS__)
constexpr double kSlowdown = 10.0;  // ASan + UBSan builds (tools/sanitize.sh) run ~5x slower
#else
constexpr double kSlowdown = 1.0;
#endif
// Per-case limits: a case that takes longer hangs (the review's hangs ran forever).
// A model build adds its start-up step estimate (up to 1500 power iterations: 0.1 to
// 0.3 s for a badly shaped 100-element mesh, over 1 s on a loaded machine).
constexpr double kInProcessLimitS = 1.0 * kSlowdown;
constexpr double kModelBuildLimitS = 3.0 * kSlowdown;
constexpr double kSpawnedLimitS = 10.0 * kSlowdown;
// In-process meshes are held below this (simulation.memory_limit_gib), so that a
// mutated division count is refused in milliseconds instead of generated.
constexpr const char* kMemoryLimit = "simulation.memory_limit_gib=0.02";

// SplitMix64: a case's random stream from (seed, index) alone.
struct Rng {
  std::uint64_t state;
  std::uint64_t next() {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  std::size_t below(std::size_t n) { return n == 0 ? 0 : static_cast<std::size_t>(next() % n); }
  bool chance(double p) { return static_cast<double>(next() >> 11) / 9007199254740992.0 < p; }
  template <class T>
  const T& pick(const std::vector<T>& v) {
    return v[below(v.size())];
  }
};

std::string slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

std::vector<std::string> split_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::string line;
  std::istringstream in(text);
  while (std::getline(in, line)) lines.push_back(line);
  return lines;
}

std::string join_lines(const std::vector<std::string>& lines) {
  std::string s;
  for (const auto& l : lines) s += l + "\n";
  return s;
}

// Values that broke or might break a reader: zero, negatives, overflow, denormals,
// non-finite spellings, non-numbers, integer overflow, empty.
const std::vector<std::string> kSpecialValues = {
    "0",    "-1",    "1e308", "-1e308", "1e-320", "-1e-320",    "nan",         ".nan",  "NaN",        "inf",
    ".inf", "-.inf", "abc",   "\"\"",   "~",      "2147483648", "-2147483649", "9e18",  "1e20",       "0x10",
    "[]",   "{}",    "[1]",   "1e-300", "-0",     "true",       "1.5",         "1e+09", "\"${1/0}\"", "${nan}"};

std::string huge_list(Rng& rng) {
  std::string s = "[";
  const std::size_t n = 1000 + rng.below(20000);
  for (std::size_t k = 0; k < n; ++k) s += k ? ",1" : "1";
  return s + "]";
}

std::string deep_nesting(Rng& rng) {
  const std::size_t depth = 20 + rng.below(300);
  return std::string(depth, '[') + "1" + std::string(depth, ']');
}

std::string alias_bomb() {
  std::string s = "bomb0: &b0 [x, x, x, x, x, x, x, x, x, x]\n";
  for (int k = 1; k < 9; ++k) {
    const std::string prev = "*b" + std::to_string(k - 1);
    s += "bomb" + std::to_string(k) + ": &b" + std::to_string(k) + " [";
    for (int j = 0; j < 10; ++j) s += (j ? ", " : "") + prev;
    s += "]\n";
  }
  return s;
}

// Positions of number-like tokens in a line.
std::vector<std::pair<std::size_t, std::size_t>> number_tokens(const std::string& line) {
  std::vector<std::pair<std::size_t, std::size_t>> tokens;
  std::size_t i = 0;
  while (i < line.size()) {
    const char c = line[i];
    const bool starts =
        std::isdigit(static_cast<unsigned char>(c)) ||
        ((c == '-' || c == '.') && i + 1 < line.size() && std::isdigit(static_cast<unsigned char>(line[i + 1])));
    if (starts && (i == 0 || !std::isalnum(static_cast<unsigned char>(line[i - 1])))) {
      std::size_t j = i + 1;
      while (j < line.size() &&
             (std::isalnum(static_cast<unsigned char>(line[j])) || line[j] == '.' || line[j] == '-' || line[j] == '+'))
        ++j;
      tokens.emplace_back(i, j - i);
      i = j;
    } else {
      ++i;
    }
  }
  return tokens;
}

// One text mutation; `yaml` adds the YAML-structure ones. Returns its description.
std::string mutate(std::string& text, Rng& rng, bool yaml) {
  std::vector<std::string> lines = split_lines(text);
  if (lines.empty()) lines.push_back("");
  const std::size_t at = rng.below(lines.size());
  const int kinds = yaml ? 12 : 8;
  const int kind = static_cast<int>(rng.below(kinds));
  std::string what;
  switch (kind) {
    case 0:
      what = "delete line " + std::to_string(at + 1);
      lines.erase(lines.begin() + static_cast<std::ptrdiff_t>(at));
      break;
    case 1:
      what = "duplicate line " + std::to_string(at + 1);
      lines.insert(lines.begin() + static_cast<std::ptrdiff_t>(at), lines[at]);
      break;
    case 2:
    case 3:
    case 4: {  // a number replaced (the most productive mutation: weighted x3)
      std::vector<std::size_t> candidates;
      for (std::size_t k = 0; k < lines.size(); ++k)
        if (!number_tokens(lines[k]).empty()) candidates.push_back(k);
      if (candidates.empty()) return mutate(text, rng, yaml);
      const std::size_t l = rng.pick(candidates);
      const auto tokens = number_tokens(lines[l]);
      const auto [pos, len] = tokens[rng.below(tokens.size())];
      const std::string value = rng.pick(kSpecialValues);
      what = "line " + std::to_string(l + 1) + ": " + lines[l].substr(pos, len) + " -> " + value;
      lines[l].replace(pos, len, value);
      break;
    }
    case 5: {  // truncated
      const std::size_t cut = rng.below(text.size() + 1);
      text.resize(cut);
      return "truncated at byte " + std::to_string(cut);
    }
    case 6: {  // a byte replaced by one that means something to a parser
      static const std::string bytes = ":,{}[]\"'#&*!|>-\t .e+0\x01\xff";
      if (text.empty()) return mutate(text, rng, yaml);
      const std::size_t p = rng.below(text.size());
      text[p] = bytes[rng.below(bytes.size())];
      return "byte " + std::to_string(p) + " replaced";
    }
    case 7: {  // two lines swapped
      const std::size_t other = rng.below(lines.size());
      std::swap(lines[at], lines[other]);
      what = "lines " + std::to_string(at + 1) + " and " + std::to_string(other + 1) + " swapped";
      break;
    }
    case 8: {  // a key renamed
      const std::size_t colon = lines[at].find(':');
      if (colon == std::string::npos || colon == 0) return mutate(text, rng, yaml);
      lines[at].insert(colon, rng.chance(0.5) ? "x" : "_");
      what = "key renamed on line " + std::to_string(at + 1);
      break;
    }
    case 9: {  // a value replaced by a huge list or deep nesting
      const std::size_t colon = lines[at].find(": ");
      if (colon == std::string::npos) return mutate(text, rng, yaml);
      const std::string value = rng.chance(0.5) ? huge_list(rng) : deep_nesting(rng);
      lines[at] = lines[at].substr(0, colon + 2) + value;
      what = "line " + std::to_string(at + 1) + ": value -> a list of " + std::to_string(value.size()) + " chars";
      break;
    }
    case 10:  // an alias bomb in front
      text = alias_bomb() + text;
      return "alias bomb prepended";
    case 11: {  // indentation changed
      if (rng.chance(0.5))
        lines[at] = "  " + lines[at];
      else if (lines[at].rfind("  ", 0) == 0)
        lines[at] = lines[at].substr(2);
      what = "indentation of line " + std::to_string(at + 1);
      break;
    }
  }
  text = join_lines(lines);
  return what;
}

// ---- the checks --------------------------------------------------------------------
struct Outcome {
  std::string problem;  // "" = the case passed
};

// A typed error's message: one line, and it names a file:line, a key or a flag.
std::string check_app_error(const Error& e) {
  const std::string w = e.what();
  if (w.empty()) return "an empty error message";
  if (w.find('\n') != std::string::npos) return "a message of several lines: " + w;
  const ErrorContext& c = e.context();
  // A study's error on a record or map names the file in its message ("FILE:LINE:").
  static const std::regex located(R"([^ ]+\.(yaml|csv|msh|inp):[0-9]+)");
  if (c.file.empty() && c.key.empty() && c.body.empty() && !std::regex_search(w, located))
    return "the error names no file, key or body: " + w;
  return "";
}

std::string check_fe_error(const fe::Error& e, const std::string& file) {
  const std::string w = e.what();
  if (w.empty()) return "an empty error message";
  if (w.find('\n') != std::string::npos) return "a message of several lines: " + w;
  if (!file.empty() && w.find(file) == std::string::npos) return "the error does not name the file: " + w;
  return "";
}

// Runs `body`; the problem (an untyped exception, a bad message) or "".
std::string guarded(const std::function<void()>& body, const std::string& file) {
  try {
    body();
  } catch (const Error& e) {
    return check_app_error(e);
  } catch (const fe::Error& e) {
    return check_fe_error(e, file);
  } catch (const std::exception& e) {
    return std::string("an untyped exception: ") + e.what();
  } catch (...) {
    return "a non-standard exception";
  }
  return "";
}

std::string check_scene_text(const std::string& text, const std::vector<std::string>& overrides, bool& built) {
  std::vector<std::string> all = overrides;
  all.emplace_back(kMemoryLimit);
  return guarded(
      [&] {
        const SceneSpec spec = parse_scene(text, "fuzz.yaml", all);
        const std::vector<FeMeshReport> meshes = check_fe_meshes(spec);
        int elements = 0;
        for (const FeMeshReport& m : meshes) elements += m.quality.elements;
        // The model (rigid world, contacts, probes, the start-up step estimate) for
        // small scenes only: its power iteration is the cost.
        if (elements <= 300 && spec.rigid_bodies.size() <= 8) {
          built = true;
          SceneModel model(spec);
          (void)model;
        }
      },
      "fuzz.yaml");
}

std::string check_mesh_text(const std::string& text, const fs::path& path) {
  { std::ofstream(path, std::ios::binary) << text; }
  return guarded(
      [&] {
        const fe::Mesh mesh = fe::read_mesh(path.string());
        (void)fe::measure_mesh_quality(mesh);
      },
      path.filename().string());
}

std::string check_csv_text(const std::string& text, const fs::path& path, const ChannelMap& map) {
  { std::ofstream(path, std::ios::binary) << text; }
  return guarded([&] { (void)read_measured_channel(path.string(), map); }, path.filename().string());
}

std::string check_map_text(const std::string& text, const fs::path& path, const fs::path& csv) {
  { std::ofstream(path, std::ios::binary) << text; }
  return guarded([&] { (void)read_measured_channel(csv.string(), load_channel_map(path.string())); },
                 path.filename().string());
}

// Spawns cosim with `args`; kills it after `limit_s`. The problem or "".
std::string check_spawned(const std::vector<std::string>& args, const fs::path& dir) {
  int err_pipe[2];
  if (::pipe(err_pipe) != 0) return "pipe failed";
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_adddup2(&actions, err_pipe[1], STDERR_FILENO);
  posix_spawn_file_actions_addclose(&actions, err_pipe[0]);
  posix_spawn_file_actions_addclose(&actions, err_pipe[1]);
  std::vector<std::string> argv{COSIM_BINARY};
  argv.insert(argv.end(), args.begin(), args.end());
  std::vector<char*> cargv;
  for (auto& a : argv) cargv.push_back(a.data());
  cargv.push_back(nullptr);
  pid_t pid = 0;
  const int rc = ::posix_spawn(&pid, COSIM_BINARY, &actions, nullptr, cargv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(err_pipe[1]);
  if (rc != 0) {
    ::close(err_pipe[0]);
    return "cannot spawn cosim";
  }
  std::string err;
  const auto start = std::chrono::steady_clock::now();
  bool killed = false;
  char buf[4096];
  for (;;) {
    const double left =
        kSpawnedLimitS - std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (left <= 0.0 && !killed) {
      ::kill(pid, SIGKILL);
      killed = true;
    }
    pollfd fd{err_pipe[0], POLLIN, 0};
    const int ready = ::poll(&fd, 1, killed ? 1000 : std::max(1, static_cast<int>(left * 1000)));
    if (ready <= 0) continue;
    const ssize_t n = ::read(err_pipe[0], buf, sizeof buf);
    if (n <= 0) break;
    if (err.size() < 65536) err.append(buf, static_cast<std::size_t>(n));
  }
  ::close(err_pipe[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  (void)dir;
  if (killed) return "no exit within " + std::to_string(kSpawnedLimitS) + " s";
  if (WIFSIGNALED(status)) return "killed by signal " + std::to_string(WTERMSIG(status)) + "; stderr: " + err;
  const int code = WEXITSTATUS(status);
  if (code != 0 && code != 1 && code != 2 && code != 3) return "exit " + std::to_string(code) + ": " + err;
  // Every stderr line is cosim's own: an error, or a note of the run. A message that
  // spans lines leaves a line without the prefix.
  int errors = 0;
  for (const std::string& line : split_lines(err)) {
    if (line.rfind("cosim: error: ", 0) == 0)
      ++errors;
    else if (line.rfind("cosim run: ", 0) != 0)
      return "a stderr line that is not cosim's: " + line;
  }
  if (code != 0 && errors != 1)
    return "exit " + std::to_string(code) + " with " + std::to_string(errors) + " error lines: " + err;
  return "";
}

// ---- the corpus ----------------------------------------------------------------------
struct Corpus {
  std::vector<std::pair<std::string, std::string>> scenes;  // name, text
  std::vector<std::pair<std::string, std::string>> meshes;  // extension, text
  std::vector<std::string> csvs;
  std::string map;
  ChannelMap channel_map;
  std::vector<std::string> set_keys;  // schema paths with list indices "0"
  std::string small_scene;            // block_drop.yaml, for --set cases
  std::string records;                // data/realbeam/records.yaml, its paths made absolute
  std::string effects;                // scenes/effects/beam.yaml
};

const Corpus& corpus() {
  static const Corpus c = [] {
    Corpus k;
    const fs::path root(COSIM_SOURCE_DIR);
    for (const auto& e : fs::directory_iterator(root / "scenes"))
      if (e.path().extension() == ".yaml") k.scenes.emplace_back(e.path().filename().string(), slurp(e.path()));
    std::sort(k.scenes.begin(), k.scenes.end());
    for (const char* m : {"two_hexes.msh", "hex_and_tet.inp"}) {
      const fs::path p = fs::path(COSIM_TEST_DATA) / m;
      k.meshes.emplace_back(p.extension().string(), slurp(p));
    }
    for (const char* r : {"gravity_a.csv", "load52_a.csv"}) k.csvs.push_back(slurp(root / "data/realbeam" / r));
    k.map = slurp(root / "data/realbeam/map.yaml");
    k.channel_map = load_channel_map((root / "data/realbeam/map.yaml").string());
    for (const SchemaEntry& e : scene_schema()) {
      if (e.type == SchemaType::Map || e.type == SchemaType::MapList) continue;
      std::string path = e.path;
      for (std::size_t p; (p = path.find("[]")) != std::string::npos;) path.replace(p, 2, ".0");
      k.set_keys.push_back(path);
    }
    k.small_scene = slurp(root / "scenes/block_drop.yaml");
    // The records file's relative paths made absolute, so that its copy in the case
    // directory names the same files.
    k.records = slurp(root / "data/realbeam/records.yaml");
    const std::string data = (root / "data/realbeam").string() + "/";
    for (const char* name : {"gravity_a.csv", "gravity_b.csv", "load52_a.csv", "load52_b.csv", "map.yaml"})
      for (std::size_t p; (p = k.records.find(std::string(" ") + name)) != std::string::npos;)
        k.records.replace(p + 1, std::string(name).size(), data + name);
    for (std::size_t p; (p = k.records.find("../../")) != std::string::npos;)
      k.records.replace(p, 6, root.string() + "/");
    k.effects = slurp(root / "scenes/effects/beam.yaml");
    return k;
  }();
  return c;
}

enum class Kind { Scene, Set, Mesh, Csv, Map, Records, Effects };
const char* kind_name(Kind k) {
  switch (k) {
    case Kind::Scene: return "scene";
    case Kind::Set: return "--set";
    case Kind::Mesh: return "mesh";
    case Kind::Csv: return "csv";
    case Kind::Map: return "map";
    case Kind::Records: return "records";
    case Kind::Effects: return "effects";
  }
  return "?";
}

struct Case {
  Kind kind = Kind::Scene;
  std::string input;  // the mutated text
  std::string ext;    // of the file it is written to
  std::vector<std::string> overrides;
  std::string what;  // the mutations, for the report
};

Case make_case(std::uint64_t seed, std::uint64_t index) {
  const Corpus& c = corpus();
  Rng rng{seed * 0x100000001B3ull ^ index};
  Case k;
  const std::size_t r = rng.below(100);
  k.kind = r < 42   ? Kind::Scene
           : r < 60 ? Kind::Set
           : r < 74 ? Kind::Mesh
           : r < 86 ? Kind::Csv
           : r < 92 ? Kind::Map
           : r < 96 ? Kind::Records
                    : Kind::Effects;
  const int mutations = 1 + static_cast<int>(rng.below(3));
  auto apply = [&](bool yaml) {
    for (int m = 0; m < mutations; ++m) k.what += (m ? "; " : "") + mutate(k.input, rng, yaml);
  };
  switch (k.kind) {
    case Kind::Scene: {
      const auto& [name, text] = rng.pick(c.scenes);
      k.input = text;
      k.ext = ".yaml";
      k.what = name + ": ";
      apply(true);
      break;
    }
    case Kind::Set: {
      k.input = c.small_scene;
      k.ext = ".yaml";
      for (int m = 0; m < mutations; ++m) {
        std::string value = rng.chance(0.7) ? rng.pick(kSpecialValues)
                            : rng.chance(0.5)
                                ? "[" + rng.pick(kSpecialValues) + ", 0, " + rng.pick(kSpecialValues) + "]"
                                : huge_list(rng).substr(0, 200) + "]";
        const std::string key = rng.pick(c.set_keys);
        k.overrides.push_back(key + "=" + value);
        k.what += (m ? "; " : "") + k.overrides.back();
      }
      break;
    }
    case Kind::Mesh: {
      const auto& [ext, text] = rng.pick(c.meshes);
      k.input = text;
      k.ext = ext;
      k.what = "tests/data mesh " + ext + ": ";
      apply(false);
      break;
    }
    case Kind::Csv:
      k.input = rng.pick(c.csvs);
      k.ext = ".csv";
      k.what = "realbeam record: ";
      apply(false);
      break;
    case Kind::Map:
      k.input = c.map;
      k.ext = ".yaml";
      k.what = "realbeam map: ";
      apply(true);
      break;
    case Kind::Records:
      k.input = c.records;
      k.ext = ".yaml";
      k.what = "realbeam records file: ";
      apply(true);
      break;
    case Kind::Effects:
      k.input = c.effects;
      k.ext = ".yaml";
      k.what = "beam effect library: ";
      apply(true);
      break;
  }
  return k;
}

// Runs one case in process and, when `spawn`, through the binary too.
std::string run_case(const Case& k, const fs::path& dir, bool spawn) {
  const Corpus& c = corpus();
  const auto start = std::chrono::steady_clock::now();
  std::string problem;
  bool built = false;  // a model was built (a longer limit)
  const fs::path file = dir / ("fuzz" + k.ext);
  switch (k.kind) {
    case Kind::Scene: problem = check_scene_text(k.input, {}, built); break;
    case Kind::Set: problem = check_scene_text(k.input, k.overrides, built); break;
    case Kind::Mesh: problem = check_mesh_text(k.input, file); break;
    case Kind::Csv: problem = check_csv_text(k.input, file, c.channel_map); break;
    case Kind::Map: {
      const fs::path csv = dir / "record.csv";
      if (!fs::exists(csv)) std::ofstream(csv) << c.csvs.front();
      problem = check_map_text(k.input, file, csv);
      break;
    }
    case Kind::Records:
      std::ofstream(file, std::ios::binary) << k.input;
      problem = guarded([&] { (void)load_records_file(file.string()); }, file.filename().string());
      break;
    case Kind::Effects:
      std::ofstream(file, std::ios::binary) << k.input;
      problem = guarded([&] { (void)load_effect_library(file.string()); }, file.filename().string());
      break;
  }
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const double limit = built ? kModelBuildLimitS : kInProcessLimitS;
  if (problem.empty() && took > limit)
    problem = "took " + std::to_string(took) + " s in process (limit " + std::to_string(limit) + " s)";
  if (!problem.empty() || !spawn) return problem;

  // Through the binary: check-scene of a scene, or a 1 ms run of a --set case.
  if (k.kind == Kind::Scene || k.kind == Kind::Set) {
    std::ofstream(file, std::ios::binary) << k.input;
    std::vector<std::string> args{"check-scene", file.string()};
    if (k.kind == Kind::Set) {
      args = {"run", file.string(), "--quiet", "--out", (dir / "out").string(), "--set", "simulation.end_time_s=1e-3"};
    }
    for (const std::string& o : k.overrides) {
      args.push_back("--set");
      args.push_back(o);
    }
    args.push_back("--set");
    args.push_back(kMemoryLimit);
    return check_spawned(args, dir);
  }
  if (k.kind == Kind::Mesh) {
    const fs::path scene = dir / "mesh_scene.yaml";
    std::ofstream(scene) << "simulation: {end_time_s: 0.001}\nfe_bodies:\n  - name: m\n    mesh: {file: " +
                                file.filename().string() + "}\n";
    return check_spawned({"check-scene", scene.string(), "--set", kMemoryLimit}, dir);
  }
  return "";
}

std::uint64_t env_number(const char* name, std::uint64_t fallback) {
  const char* v = std::getenv(name);
  return v && *v ? std::strtoull(v, nullptr, 10) : fallback;
}

// Runs `cases` cases of `seed` (spawning every `spawn_every`-th), one failure per
// problem, each with its reproducer.
void run_fuzz(std::uint64_t seed, std::uint64_t cases, std::uint64_t spawn_every) {
  seed = env_number("COSIM_FUZZ_SEED", seed);
  const std::uint64_t only = env_number("COSIM_FUZZ_CASE", ~0ull);
  cosim::test::TempDir dir;
  int failures = 0;
  std::uint64_t counts[7] = {0, 0, 0, 0, 0, 0, 0}, spawned = 0;
  for (std::uint64_t i = 0; i < cases; ++i) {
    if (only != ~0ull && i != only) continue;
    const Case k = make_case(seed, i);
    const bool spawn = i % spawn_every == spawn_every - 1 || only == i;
    spawned += spawn;
    ++counts[static_cast<int>(k.kind)];
    const std::string problem = run_case(k, dir.path(), spawn);
    if (problem.empty()) continue;
    const std::string repro = "fuzz_" + std::to_string(seed) + "_" + std::to_string(i) + k.ext;
    std::ofstream(repro, std::ios::binary) << k.input;
    ADD_FAILURE() << "seed " << seed << " case " << i << " (" << kind_name(k.kind) << ", " << k.what
                  << "): " << problem.substr(0, 600) << "\n  input: " << fs::absolute(repro).string()
                  << "\n  replay: COSIM_FUZZ_SEED=" << seed << " COSIM_FUZZ_CASE=" << i;
    if (++failures >= 20) {
      ADD_FAILURE() << "stopped after 20 failures";
      break;
    }
  }
  std::printf(
      "fuzz seed %llu: %llu scene, %llu --set, %llu mesh, %llu csv, %llu map, %llu records, %llu effects cases; "
      "%llu spawned\n",
      static_cast<unsigned long long>(seed), static_cast<unsigned long long>(counts[0]),
      static_cast<unsigned long long>(counts[1]), static_cast<unsigned long long>(counts[2]),
      static_cast<unsigned long long>(counts[3]), static_cast<unsigned long long>(counts[4]),
      static_cast<unsigned long long>(counts[5]), static_cast<unsigned long long>(counts[6]),
      static_cast<unsigned long long>(spawned));
}

}  // namespace

// 1000 cases, 20 of them through the binary: the quick suite's share.
TEST(Fuzz, QuickMutatedInputs) { run_fuzz(1, 1000, 50); }

// 100000 cases, 1000 through the binary (ctest label `long`, tools/verify.sh).
TEST(Fuzz, LongMutatedInputs) { run_fuzz(2, 100000, 100); }

}  // namespace cosim::app
