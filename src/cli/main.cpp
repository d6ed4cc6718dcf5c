// The `cosim` command line: subcommands for time-step studies, modal analysis and
// explicit runs. Any error ends with one line on stderr and a non-zero exit code.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>

#include "src/cli/commands.hpp"

int main(int argc, char** argv) {
  CLI::App app{"cosim: rigid multibody / explicit FE co-simulation for compliant grasping"};
  app.set_version_flag("--version", COSIM_VERSION);
  app.require_subcommand(1);
  cosim::app::register_timestep_command(app);
  cosim::app::register_modal_command(app);
  cosim::app::register_impulse_command(app);
  cosim::app::register_scene_commands(app);
  cosim::app::register_run_command(app);
  cosim::app::register_damping_command(app);
  cosim::app::register_timing_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "cosim: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cosim: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
