// clamber batch JOBS.jsonl -o OUTDIR [--jobs N] [--shard K/N] [--merge] [--quiet]
//
// Plans many scenes x seeds (docs/batch.md). Each run is its own `clamber plan` child
// process writing OUTDIR/runs/<scene>/seed-<N>/, so a crash loses only that run; when it
// ends, its summary line is written to run.json there, which also marks it finished: a
// rerun skips it. OUTDIR/summary.jsonl (or, with --shard, summary-K-of-N.jsonl) holds one
// line per run; --merge rebuilds summary.jsonl from every run folder (after a Slurm array).
// A malformed jobs line is skipped and reported with its line number. Exit 0 once every
// run has finished, whatever the runs' outcomes; 2 on an unreadable jobs file or bad options.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include <nlohmann/json.hpp>

#include "geometry/AtomicWrite.h"
#include "geometry/Error.h"
#include "geometry/InputFile.h"
#include "geometry/Limits.h"
#include "src/scene/Scene.h"
#include "tools/Commands.h"

extern char** environ;

namespace clamber::cli {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;
using Clock = std::chrono::steady_clock;

struct BatchOptions {
  std::string jobsPath, outdir, shardText;
  int jobs = 0;  // 0: one per core
  bool merge = false;
  bool quiet = false;
};

// One planning run: a scene and a seed from a jobs line.
struct BatchRun {
  int line = 0;
  std::string scene;       // as the jobs file names it
  fs::path scenePath;      // resolved against the jobs file's folder
  unsigned long long seed = 0;
  std::optional<double> timeLimit;
  std::string folder;      // relative to OUTDIR: runs/<scene>/seed-<N>
};

// A jobs line that could not be used; it becomes a summary line of its own.
struct BadLine {
  int line = 0;
  std::string reason;
};

struct JobList {
  std::vector<BatchRun> runs;  // in file order, then seed order; no duplicates
  std::vector<BadLine> badLines;
};

// "meshes/wall2d/scene.json" -> "meshes_wall2d_scene": one folder name per scene path.
std::string folderName(const std::string& scene) {
  std::string stem = fs::path(scene).lexically_normal().replace_extension().string();
  std::string name;
  for (char c : stem) name += (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '.') ? c : '_';
  while (name.find("..") != std::string::npos) name.replace(name.find(".."), 2, "up");
  return name.empty() ? "scene" : name;
}

// Validates one jobs line; returns the reason it is unusable, or "" and fills `runs`.
std::string parseJobLine(const std::string& text, int line, const fs::path& jobsFolder, std::vector<BatchRun>& runs) {
  const Json job = Json::parse(text, nullptr, false);
  if (job.is_discarded()) return "not valid JSON";
  if (!job.is_object()) return "expected a JSON object {\"scene\": ..., \"seeds\": [...]}";
  if (!job.contains("scene") || !job["scene"].is_string() || job["scene"].get<std::string>().empty())
    return "\"scene\": expected a path to a scene.json";
  std::vector<unsigned long long> seeds;
  if (job.contains("seeds")) {
    if (!job["seeds"].is_array() || job["seeds"].empty()) return "\"seeds\": expected a non-empty list of integers";
    for (const Json& seed : job["seeds"]) {
      if (!seed.is_number_unsigned()) return "\"seeds\": expected non-negative integers, got " + seed.dump();
      seeds.push_back(seed.get<unsigned long long>());
    }
  } else if (job.contains("seed")) {
    if (!job["seed"].is_number_unsigned()) return "\"seed\": expected a non-negative integer";
    seeds.push_back(job["seed"].get<unsigned long long>());
  } else {
    return "missing \"seeds\"";
  }
  std::optional<double> timeLimit;
  if (job.contains("time_limit_s")) {
    const Json& limit = job["time_limit_s"];
    if (!limit.is_number() || !(limit.get<double>() > 0.0) || limit.get<double>() > 1e6)
      return "\"time_limit_s\": expected a positive number of seconds";
    timeLimit = limit.get<double>();
  }
  for (const auto& item : job.items())
    if (item.key() != "scene" && item.key() != "seeds" && item.key() != "seed" && item.key() != "time_limit_s")
      return "unknown key \"" + item.key() + "\"";
  const std::string scene = job["scene"].get<std::string>();
  for (unsigned long long seed : seeds) {
    BatchRun run;
    run.line = line;
    run.scene = scene;
    run.scenePath = fs::path(scene).is_absolute() ? fs::path(scene) : jobsFolder / scene;
    run.seed = seed;
    run.timeLimit = timeLimit;
    run.folder = "runs/" + folderName(scene) + "/seed-" + std::to_string(seed);
    runs.push_back(run);
  }
  return "";
}

JobList readJobs(const std::string& path) {
  // The same bounded reader as every input: a device or a file over kJsonFileBytes is refused.
  std::istringstream in(readInputFile(path, limits::kJsonFileBytes, "jobs file"));
  const fs::path folder = fs::absolute(path).parent_path();
  JobList jobs;
  std::set<std::string> seen;
  std::string text;
  for (int line = 1; std::getline(in, text); ++line) {
    if (text.find_first_not_of(" \t\r") == std::string::npos) continue;
    if (line > 1000000) throw InputError(path, "more than a million lines");
    std::vector<BatchRun> runs;
    const std::string reason = parseJobLine(text, line, folder, runs);
    if (!reason.empty()) {
      jobs.badLines.push_back({line, path + ": line " + std::to_string(line) + ": " + reason});
      continue;
    }
    for (BatchRun& run : runs)
      if (seen.insert(run.folder).second) jobs.runs.push_back(std::move(run));  // a repeat runs once
  }
  if (in.bad()) throw InputError(path, "cannot read jobs file");
  return jobs;
}

// "K/N" with 1 <= K <= N.
std::pair<int, int> parseShard(const std::string& text) {
  int k = 0, n = 0;
  char slash = 0;
  std::istringstream in(text);
  if (!(in >> k >> slash >> n) || slash != '/' || !(in >> std::ws).eof() || n < 1 || k < 1 || k > n || n > 100000)
    throw InputError("--shard must be K/N with 1 <= K <= N, got '" + text + "'");
  return {k, n};
}

std::optional<Json> readJsonFile(const fs::path& path) {
  std::ifstream in(path);
  if (!in) return std::nullopt;
  std::stringstream text;
  text << in.rdbuf();
  Json value = Json::parse(text.str(), nullptr, false);
  if (value.is_discarded() || !value.is_object()) return std::nullopt;
  return value;
}

std::string lastLine(const fs::path& path) {
  std::ifstream in(path);
  std::string line, last;
  while (std::getline(in, line))
    if (line.find_first_not_of(" \t\r") != std::string::npos) last = line;
  if (last.rfind("clamber: ", 0) == 0) last = last.substr(9);
  return last;
}

Json badLineRecord(const BadLine& bad) {
  Json record;
  record["line"] = bad.line;
  record["scene"] = nullptr;
  record["seed"] = nullptr;
  record["solved"] = false;
  record["error"] = bad.reason;
  return record;
}

// A finished run's summary line, from its exit status and the files its process left.
Json finishedRecord(const BatchRun& run, const fs::path& runFolder, int status, bool killed, double wallSeconds) {
  Json record;
  record["line"] = run.line;
  record["scene"] = run.scene;
  record["seed"] = run.seed;
  const std::optional<Json> report = readJsonFile(runFolder / "report.json");
  const bool exited = WIFEXITED(status);
  const int code = exited ? WEXITSTATUS(status) : -1;
  record["solved"] = report && report->value("solved", false) && code == 0;
  record["exit_code"] = code;
  record["plan_seconds"] = report ? report->value("plan_seconds", wallSeconds) : wallSeconds;
  record["wall_seconds"] = std::round(wallSeconds * 1000.0) / 1000.0;
  record["frames"] = report ? report->value("frames", 0) : 0;
  record["output"] = run.folder;
  if (run.timeLimit) record["time_limit_s"] = *run.timeLimit;
  if (killed) {
    record["error"] = "killed: still running well past its time limit";
  } else if (!exited) {
    const int signal = WTERMSIG(status);
    record["error"] = "crashed: signal " + std::to_string(signal) + " (" + strsignal(signal) + ")";
  } else if (code == 1) {
    record["reason"] = report && report->contains("failure_reason") ? report->value("failure_reason", "")
                                                                     : lastLine(runFolder / "plan.log");
  } else if (code != 0) {
    record["error"] = lastLine(runFolder / "plan.log");
  }
  return record;
}

Json notRunRecord(const BatchRun& run) {
  Json record;
  record["line"] = run.line;
  record["scene"] = run.scene;
  record["seed"] = run.seed;
  record["solved"] = false;
  record["output"] = run.folder;
  record["error"] = "not run (its shard has not finished)";
  return record;
}

class Progress {
 public:
  Progress(std::size_t total, bool quiet) : total_(total), quiet_(quiet), tty_(::isatty(2)), started_(Clock::now()) {}
  void finished(const Json& record) {
    ++done_;
    solved_ += record.value("solved", false) ? 1 : 0;
    errors_ += record.contains("error") ? 1 : 0;
    if (quiet_) return;
    const double seconds = std::chrono::duration<double>(Clock::now() - started_).count();
    char counts[160];
    std::snprintf(counts, sizeof counts, "%zu/%zu runs, %zu solved, %zu errors, %.0f s", done_, total_, solved_,
                  errors_, seconds);
    if (tty_) {
      const int width = 30, filled = total_ ? int(width * done_ / total_) : width;
      std::cerr << "\rbatch [" << std::string(filled, '#') << std::string(width - filled, '.') << "] " << counts
                << (done_ == total_ ? "\n" : "") << std::flush;
    } else {
      std::cerr << "batch: " << counts << ": " << record.value("scene", "") << " seed " << record["seed"].dump()
                << (record.value("solved", false) ? " solved" : " not solved") << "\n";
    }
  }

 private:
  std::size_t total_, done_ = 0, solved_ = 0, errors_ = 0;
  bool quiet_, tty_;
  Clock::time_point started_;
};

fs::path selfExecutable() {
  std::error_code error;
  const fs::path self = fs::read_symlink("/proc/self/exe", error);
  if (error) throw InputError("batch: cannot find the clamber executable (/proc/self/exe)");
  return self;
}

struct Child {
  pid_t pid = -1;
  const BatchRun* run = nullptr;
  fs::path folder;
  Clock::time_point started, deadline;
  bool killed = false;
};

Child startRun(const fs::path& executable, const BatchRun& run, const fs::path& outdir) {
  Child child;
  child.run = &run;
  child.folder = outdir / run.folder;
  std::error_code error;
  fs::remove_all(child.folder, error);  // a run cut off last time starts again cleanly
  fs::create_directories(child.folder, error);
  if (error) throw InputError(child.folder.string(), "cannot create run folder");

  // The child plans to its own limit; the watchdog allows for process start and smoothing.
  double limit = 60.0;
  if (run.timeLimit) limit = *run.timeLimit;
  else try { limit = loadScene(run.scenePath.string()).planner.timeLimitSeconds; } catch (const InputError&) {}
  std::vector<std::string> arguments = {executable.string(), "plan", run.scenePath.string(), "-o",
                                        child.folder.string(), "--seed", std::to_string(run.seed)};
  if (run.timeLimit) {
    char text[64];
    std::snprintf(text, sizeof text, "%.17g", *run.timeLimit);
    arguments.insert(arguments.end(), {"--time-limit", text});
  }
  std::vector<char*> argv;
  for (std::string& argument : arguments) argv.push_back(argument.data());
  argv.push_back(nullptr);

  const std::string log = (child.folder / "plan.log").string();
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  const int failed = posix_spawn(&child.pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (failed != 0) throw InputError(executable.string(), std::string("cannot start a run: ") + std::strerror(failed));
  child.started = Clock::now();
  child.deadline = child.started + std::chrono::duration_cast<Clock::duration>(
                                       std::chrono::duration<double>(limit * 1.5 + 30.0));
  return child;
}

// Runs `pending` with at most `parallel` children at once; writes each run.json as it ends.
void runAll(const std::vector<const BatchRun*>& pending, int parallel, const fs::path& outdir, Progress& progress) {
  const fs::path executable = selfExecutable();
  std::vector<Child> running;
  std::size_t next = 0;
  while (next < pending.size() || !running.empty()) {
    while (next < pending.size() && int(running.size()) < parallel)
      running.push_back(startRun(executable, *pending[next++], outdir));
    bool reaped = false;
    for (auto it = running.begin(); it != running.end();) {
      int status = 0;
      if (::waitpid(it->pid, &status, WNOHANG) != it->pid) {
        if (!it->killed && Clock::now() > it->deadline) {
          ::kill(it->pid, SIGKILL);
          it->killed = true;
        }
        ++it;
        continue;
      }
      const double wall = std::chrono::duration<double>(Clock::now() - it->started).count();
      const Json record = finishedRecord(*it->run, it->folder, status, it->killed, wall);
      writeTextAtomically((it->folder / "run.json").string(), record.dump() + "\n");
      progress.finished(record);
      it = running.erase(it);
      reaped = true;
    }
    if (!reaped) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

double median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

// Success rate and plan times (of solved runs) per scene, in first-seen order.
std::string summaryTable(const std::vector<Json>& records) {
  std::vector<std::string> order;
  std::map<std::string, std::vector<const Json*>> byScene;
  for (const Json& record : records) {
    const std::string scene = record["scene"].is_string() ? record["scene"].get<std::string>() : "(bad jobs lines)";
    if (!byScene.count(scene)) order.push_back(scene);
    byScene[scene].push_back(&record);
  }
  std::size_t width = 5;
  for (const std::string& scene : order) width = std::max(width, scene.size());
  std::ostringstream out;
  char row[512];
  std::snprintf(row, sizeof row, "%-*s %6s %6s %7s %9s %9s %7s\n", int(width), "scene", "runs", "solved", "rate",
                "median s", "max s", "errors");
  out << row;
  for (const std::string& scene : order) {
    std::size_t solved = 0, errors = 0;
    std::vector<double> seconds;
    for (const Json* record : byScene[scene]) {
      if (record->value("solved", false)) {
        ++solved;
        seconds.push_back(record->value("plan_seconds", 0.0));
      }
      errors += record->contains("error") ? 1 : 0;
    }
    const std::size_t runs = byScene[scene].size();
    std::snprintf(row, sizeof row, "%-*s %6zu %6zu %6.0f%% %9.2f %9.2f %7zu\n", int(width), scene.c_str(), runs, solved,
                  100.0 * double(solved) / double(runs), median(seconds),
                  seconds.empty() ? 0.0 : *std::max_element(seconds.begin(), seconds.end()), errors);
    out << row;
  }
  return out.str();
}

int runBatch(const BatchOptions& options) {
  const JobList jobs = readJobs(options.jobsPath);
  int shard = 1, shards = 1;
  if (!options.shardText.empty()) std::tie(shard, shards) = parseShard(options.shardText);
  if (options.merge && shards > 1) throw InputError("--merge gathers every shard: give it without --shard");
  if (options.jobs < 0 || options.jobs > 256) throw InputError("--jobs must be between 1 and 256");
  const int parallel = options.jobs > 0 ? options.jobs : int(std::max(1u, std::thread::hardware_concurrency()));

  const fs::path outdir = fs::absolute(options.outdir);
  std::error_code error;
  fs::create_directories(outdir, error);
  if (error || !fs::is_directory(outdir)) throw InputError(options.outdir, "cannot create output folder");
  if (!options.quiet)
    for (const BadLine& bad : jobs.badLines) std::cerr << "clamber: warning: " << bad.reason << " (skipped)\n";

  // This shard's runs: every N-th, so each shard gets a mix of scenes.
  std::vector<const BatchRun*> mine, pending;
  for (std::size_t i = 0; i < jobs.runs.size(); ++i)
    if (int(i % shards) == shard - 1) mine.push_back(&jobs.runs[i]);
  for (const BatchRun* run : mine)
    if (options.merge ? false : !fs::exists(outdir / run->folder / "run.json")) pending.push_back(run);
  if (!options.quiet && !options.merge && pending.size() < mine.size())
    std::cerr << "clamber: batch: " << mine.size() - pending.size() << " of " << mine.size()
              << " runs already finished (skipped)\n";

  Progress progress(pending.size(), options.quiet);
  runAll(pending, parallel, outdir, progress);

  // Summary lines in jobs-file order; the first shard also reports the bad lines.
  std::vector<Json> records;
  std::size_t badIndex = 0;
  auto addBadLinesBefore = [&](int line) {
    for (; badIndex < jobs.badLines.size() && jobs.badLines[badIndex].line < line; ++badIndex)
      if (shard == 1) records.push_back(badLineRecord(jobs.badLines[badIndex]));
  };
  for (const BatchRun* run : mine) {
    addBadLinesBefore(run->line);
    const std::optional<Json> record = readJsonFile(outdir / run->folder / "run.json");
    records.push_back(record ? *record : notRunRecord(*run));
  }
  addBadLinesBefore(1 << 30);

  std::string lines;
  for (const Json& record : records) lines += record.dump() + "\n";
  const std::string name = shards > 1 ? "summary-" + std::to_string(shard) + "-of-" + std::to_string(shards) + ".jsonl"
                                      : "summary.jsonl";
  writeTextAtomically((outdir / name).string(), lines);
  if (!options.quiet) std::cout << summaryTable(records) << std::flush;
  return 0;
}

}  // namespace

void addBatchCommand(CLI::App& app, Run& run) {
  auto options = std::make_shared<BatchOptions>();
  auto* sub = app.add_subcommand(
      "batch", "plans many scenes x seeds in parallel child processes; resumable; writes OUTDIR/summary.jsonl");
  sub->add_option("JOBS", options->jobsPath,
                  "JOBS.jsonl: one {\"scene\": PATH, \"seeds\": [..], \"time_limit_s\": S} per line, "
                  "scene paths relative to this file")
      ->required();
  sub->add_option("-o,--output", options->outdir, "output folder")->required();
  sub->add_option("--jobs", options->jobs, "runs at once (default: one per core)");
  sub->add_option("--shard", options->shardText,
                  "K/N: run only every N-th run starting at the K-th (1-based), summary in summary-K-of-N.jsonl");
  sub->add_flag("--merge", options->merge, "run nothing: gather every run folder into OUTDIR/summary.jsonl");
  sub->add_flag("--quiet", options->quiet, "no progress bar, warnings or table");
  sub->callback([&run, options] { run = [options] { return runBatch(*options); }; });
}

}  // namespace clamber::cli
