// The `cosim` command line: subcommands for time-step studies, modal analysis and
// explicit runs. Any error ends with one line on stderr and a non-zero exit code:
// 2 bad usage, 1 an error, 3 a run stopped by a run guard, 128 + N a run stopped by
// signal N (130 SIGINT, 143 SIGTERM, 129 SIGHUP).
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <cstdlib>
#include <exception>

#include "src/cli/commands.hpp"
#include "src/run/mpi_ranks.hpp"
#include "src/run/run_guards.hpp"
#include "src/studies/scene_run.hpp"

namespace {

// OpenMP threads that wait passively. libgomp's default lets a waiting thread spin for
// a while before it sleeps; a run starts and joins a parallel region a few times per
// step with serial work (contact, rigid bodies) between, so with more threads than
// free cores the spinning threads take the cores from the ones with work: on a
// 2-core machine with two busy processes, a 2-thread run of the 4.5-in finger took
// 24 s instead of 0.8 s. libgomp reads OMP_WAIT_POLICY when it is loaded, before main,
// so it is set here by running the binary once more with it. A policy (or
// GOMP_SPINCOUNT) already in the environment is kept: OMP_WAIT_POLICY=active restores
// the spinning on a machine given to the run alone.
void use_passive_openmp_waits(char** argv) {
  if (std::getenv("OMP_WAIT_POLICY") || std::getenv("GOMP_SPINCOUNT")) return;
  if (::setenv("OMP_WAIT_POLICY", "PASSIVE", 1) != 0) return;
  ::execv("/proc/self/exe", argv);  // returns only on failure: go on with the default policy
}

}  // namespace

int main(int argc, char** argv) {
  use_passive_openmp_waits(argv);
  // Under mpirun: ranks >= 1 serve the executor's jobs and never return here.
  cosim::app::mpi::start(argc, argv);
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
  cosim::app::register_diagnose_command(app);
  cosim::app::register_blind_command(app);
  cosim::app::register_sweep_command(app);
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
  } catch (const cosim::app::RunStoppedError& e) {  // a guard (3) or a signal (128 + N)
    std::fprintf(stderr, "cosim: %s%s\n", e.exit_code() == cosim::app::kGuardExitCode ? "error: " : "", e.what());
    return e.exit_code();
  } catch (const cosim::app::RunGuardError& e) {  // a run refused by a guard before it started
    std::fprintf(stderr, "cosim: error: %s\n", e.what());
    return cosim::app::kGuardExitCode;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cosim: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
