// `cosim blind make` and `cosim blind score`: the blind check of the diagnosis
// (src/diagnosis/blind.hpp).
#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <string>

#include "src/cli/commands.hpp"
#include "src/cli/study_flags.hpp"
#include "src/common/json.hpp"
#include "src/diagnosis/blind.hpp"
#include "src/run/signal_stop.hpp"
#include "src/studies/study_input.hpp"

namespace cosim::app {
namespace {

struct BlindCommands {
  diagnosis::BlindMakeOptions make;
  diagnosis::BlindScoreOptions score;
  bool json = false;
};

void print_line(const std::string& line) { std::fprintf(stderr, "  %s\n", line.c_str()); }

void run_make(BlindCommands& c) {
  SignalStopScope signals;
  c.make.stop = SignalStopScope::token_flag();
  if (!c.json) c.make.log = print_line;
  const Json manifest = diagnosis::make_blind_set(c.make);
  if (c.json) {
    std::printf("%s\n", manifest.dump().c_str());
  } else {
    std::printf("%s: %s cases, %s runs, %.1f s (labels sealed in %s/%s)\n", c.make.out.c_str(),
                manifest.find("n")->dump(0).c_str(), manifest.find("runs")->dump(0).c_str(),
                manifest.find("wall_s")->number().value_or(0.0), c.make.out.c_str(),
                manifest.find("labels")->scalar_text().value_or("").c_str());
  }
}

void run_score(BlindCommands& c) {
  SignalStopScope signals;
  c.score.stop = SignalStopScope::token_flag();
  if (!c.json) c.score.log = print_line;
  const Json score = diagnosis::score_blind_set(c.score);
  if (c.json) {
    std::printf("%s\n", score.dump().c_str());
  } else {
    std::ifstream md(std::filesystem::path(c.score.dir) / "score.md");
    std::printf("%s", std::string(std::istreambuf_iterator<char>(md), {}).c_str());
    std::printf("\n(%s/score.json has every figure)\n", c.score.dir.c_str());
  }
}

}  // namespace

void register_blind_command(CLI::App& app) {
  CLI::App* blind = app.add_subcommand("blind", "Blind check of the diagnosis: synthetic records with sealed causes");
  blind->require_subcommand(1);
  auto c = std::make_shared<BlindCommands>();
  CLI::App* make = blind->add_subcommand(
      "make",
      "Write N cases of synthetic records of the rig, each with one drawn cause (an effect, none, or one "
      "the library lacks) injected in another form than the library's; labels sealed apart");
  make->add_option("--records", c->make.records, "template records file (YAML)")->required();
  make->add_option("--effects", c->make.effects, "effect library with a blind: section (default: the records file's)");
  make->add_option("--n", c->make.cases, "number of cases")->required();
  make->add_option("--seed", c->make.seed, "seed of every draw")->capture_default_str();
  make->add_option("--signature-factor", c->make.signature_factor,
                   "a drawn effect must leave this many times the noise on the diagnosed records")
      ->capture_default_str();
  make->add_option("--out", c->make.out, "the set's directory (new or empty)")->required();
  make->add_flag("--json", c->json, "print only JSON on stdout");
  make->callback([c]() { with_flag_names([&] { run_make(*c); }, {{"signature_factor", "--signature-factor"}}); });

  CLI::App* score = blind->add_subcommand(
      "score",
      "Diagnose every case of a blind set without its label, then score: top-1/top-2, confusion matrix, "
      "out-of-library flagged, none not over-attributed, held-out shrinkage, parameter recovery");
  score->add_option("dir", c->score.dir, "a set written by `cosim blind make`")->required();
  score->add_option("--effects", c->score.effects, "effect library (default: the one the set was made with)");
  score->add_option("--jobs", c->score.diagnosis.jobs, "worker processes of each diagnosis")->capture_default_str();
  score->add_option("--max-calibration-runs", c->score.diagnosis.max_calibration_runs, "runs of each calibration")
      ->capture_default_str();
  score->add_option("--fit-top", c->score.diagnosis.fit_top, "effects fitted with the full simulator")
      ->capture_default_str();
  score->add_option("--fit-runs", c->score.diagnosis.fit_runs, "candidates per fitted effect")->capture_default_str();
  score->add_option("--fit-pair-runs", c->score.diagnosis.fit_pair_runs, "candidates of the pair fit (0: none)")
      ->capture_default_str();
  score->add_flag("--json", c->json, "print only JSON on stdout");
  score->callback([c]() {
    with_flag_names([&] { run_score(*c); }, {{"max_calibration_runs", "--max-calibration-runs"},
                                             {"fit_top", "--fit-top"},
                                             {"fit_runs", "--fit-runs"},
                                             {"fit_pair_runs", "--fit-pair-runs"}});
  });
}

}  // namespace cosim::app
