#include "src/commands.hpp"

namespace cosim::app {

// Placeholder until the command is implemented.
void register_impulse_command(CLI::App& app) { app.add_subcommand("impulse", "(not implemented yet)"); }

}  // namespace cosim::app
