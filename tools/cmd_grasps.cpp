// clamber grasps (stub: to be implemented).
#include "tools/Commands.h"

namespace clamber::cli {

void addGraspsCommand(CLI::App& app, Run& run) {
  auto* sub = app.add_subcommand("grasps", "not implemented yet");
  sub->callback([&run] { run = [] { return 2; }; });
}

}  // namespace clamber::cli
