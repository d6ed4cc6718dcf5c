#include "src/commands.hpp"

namespace cosim::app {

// Placeholder until the command is implemented.
void register_timestep_command(CLI::App& app) { app.add_subcommand("timestep", "(not implemented yet)"); }

}  // namespace cosim::app
