// clamber: one executable, subcommands in tools/cmd_*.cpp. Exit codes: 0 success,
// 1 planning failure (no path within the limit), 2 bad input.
#include <pmmintrin.h>
#include <xmmintrin.h>

#include <iostream>

#include "geometry/Error.h"
#include "tools/Commands.h"

int main(int argc, char** argv) {
  // Embree wants flush-to-zero / denormals-are-zero (BUILDING-NOTES).
  _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
  _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);

  CLI::App app{"clamber: grasp-based motion planning for animated characters"};
  app.require_subcommand(1);
  clamber::cli::Run run;
  clamber::cli::addInfoCommand(app, run);
  clamber::cli::addFieldCommand(app, run);
  clamber::cli::addGraspsCommand(app, run);
  clamber::cli::addSliceCommand(app, run);
  clamber::cli::addPlanCommand(app, run);
  clamber::cli::addVerifyCommand(app, run);
  clamber::cli::addBatchCommand(app, run);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "clamber: " << e.what() << "\n";
    return 2;
  }
  if (!run) return 2;
  try {
    return run();
  } catch (const clamber::InputError& e) {
    std::cerr << "clamber: " << e.what() << "\n";
    return 2;
  } catch (const clamber::PlanningFailure& e) {
    std::cerr << "clamber: no path: " << e.what() << "\n";
    return 1;
  } catch (const std::bad_alloc&) {
    std::cerr << "clamber: out of memory (input too large)\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "clamber: " << e.what() << "\n";
    return 2;
  }
}
