#include "src/commands.hpp"

namespace cosim::app {

// Placeholder until the command is implemented.
void register_modal_command(CLI::App& app) { app.add_subcommand("modal", "(not implemented yet)"); }

}  // namespace cosim::app
