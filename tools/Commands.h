#pragma once
// The clamber subcommands. Each add*Command registers its subcommand and options on `app`
// and, when that subcommand is chosen, stores the work to do in `run` (main calls it).
// Commands throw InputError (exit 2) or PlanningFailure (exit 1); main reports them.

#include <functional>
#include <string>

#include <CLI/CLI.hpp>
#include <glm/vec3.hpp>

#include "geometry/Mesh.h"

namespace clamber::cli {

using Run = std::function<int()>;

void addInfoCommand(CLI::App& app, Run& run);
void addFieldCommand(CLI::App& app, Run& run);
void addGraspsCommand(CLI::App& app, Run& run);
void addSliceCommand(CLI::App& app, Run& run);
void addPlanCommand(CLI::App& app, Run& run);
void addVerifyCommand(CLI::App& app, Run& run);
void addBatchCommand(CLI::App& app, Run& run);

// "X,Y,Z" -> vector; throws InputError naming `what` on anything else (NaN included).
glm::dvec3 parseVector3(const std::string& text, const std::string& what);

// A seed: decimal digits only, 0 <= seed < 2^64 ("-5", "1e3" and 18446744073709551616 are
// refused). Throws InputError naming `what`.
unsigned long long parseSeed(const std::string& text, const std::string& what);

// A time limit in seconds: a finite number in (0, limits::kTimeLimitSeconds]. Throws InputError.
double parseTimeLimit(const std::string& text, const std::string& what);

// A mesh file's frame from the --scale and --up options (y, +y, z or +z, either case);
// throws InputError for a scale that is not a positive finite number or another axis.
WorldFrame meshFrameFromOptions(double scale, const std::string& up);

}  // namespace clamber::cli
