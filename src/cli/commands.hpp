#pragma once
// Each `cosim` subcommand lives in its own src/cmd_<name>.cpp and registers itself
// on the application here. Commands print JSON only on stdout when --json is given,
// and report errors by throwing (main turns them into one line and exit code 1).
#include <CLI/CLI.hpp>

namespace cosim::app {

void register_timestep_command(CLI::App& app);
void register_modal_command(CLI::App& app);
void register_impulse_command(CLI::App& app);
void register_scene_commands(CLI::App& app);  // check-scene, scene-schema
void register_run_command(CLI::App& app);
void register_damping_command(CLI::App& app);  // damping critical, damping fit
void register_timing_command(CLI::App& app);
void register_diagnose_command(CLI::App& app);  // diagnose evaluate
void register_sweep_command(CLI::App& app);
void register_blind_command(CLI::App& app);  // blind make, blind score

}  // namespace cosim::app
