#include "runner/race_init.hpp"

#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <climits>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

#include "base/files.hpp"
#include "grammar/irace_parameters.hpp"
#include "runner/cli_support.hpp"
#include "runner/log.hpp"
#include "sim/error.hpp"

namespace automode::runner {
namespace {

constexpr std::size_t kMaxMissionBytes = 4u << 20;

// The scenario of irace_scenarios/vanilla-aggregation, with every file in this folder.
constexpr const char* kScenario =
    "# Written by `automode race --init`: AutoMoDe-Vanilla's F-Race on the aggregation mission\n"
    "# (docs/race.md). Run `automode race` in this folder (it reads ./scenario.txt), or R irace\n"
    "# (`irace`), which reads this file too: it ignores the .automode_ variables, caps the\n"
    "# candidates at 1024 and calls ./target-runner.\n"
    "# The PFSM space (`automode grammar`: up to 4 states, 4 transitions each).\n"
    "parameterFile = \"./parameters.txt\"\n"
    "# The missions, one file name per line of instances.txt.\n"
    "trainInstancesDir = \"./\"\n"
    "trainInstancesFile = \"./instances.txt\"\n"
    "targetRunner = \"./target-runner\"\n"
    "# The paper's smaller budget, in simulation runs.\n"
    "maxExperiments = 10000\n"
    "# Vanilla's F-Race: one race of B/6 uniformly sampled PFSMs, Friedman tests from the 5th\n"
    "# instance, to a single survivor or the budget.\n"
    "nbIterations = 1\n"
    "minNbSurvival = 1\n"
    "elitist = 0\n"
    "firstTest = 5\n"
    "eachTest = 1\n"
    "testType = \"F-test\"\n"
    "digits = 2\n"
    "# automode only: F-Race mode (no 1024 cap) and the in-process simulator; set\n"
    "# .automode_evaluator = \"process\" to call ./target-runner as irace does.\n"
    ".automode_mode = \"frace\"\n"
    ".automode_evaluator = \"builtin\"\n";

// This binary's absolute path, for the target-runner.
std::string own_binary() {
  char path[PATH_MAX];
  const ssize_t n = ::readlink("/proc/self/exe", path, sizeof path - 1);
  if (n <= 0)
    throw Error(fmt::format("race --init: cannot find this binary ({})", std::strerror(errno)));
  return std::string(path, static_cast<std::size_t>(n));
}

// A shell word in single quotes.
std::string single_quoted(const std::string& text) {
  std::string out = "'";
  for (char c : text) {
    if (c == '\'')
      out += "'\\''";
    else
      out.push_back(c);
  }
  out.push_back('\'');
  return out;
}

std::string target_runner(const std::string& binary) {
  const std::string quoted = single_quoted(binary);
  return fmt::format(
      "#!/bin/sh\n"
      "# Written by `automode race --init`: irace's target-runner (ID IID SEED INSTANCE [BOUND]\n"
      "# PFSM...) through `automode target-runner`. The binary: $AUTOMODE_BIN if set, else the\n"
      "# one that wrote this file, else automode on PATH.\n"
      "if [ -n \"${{AUTOMODE_BIN:-}}\" ]; then\n"
      "  bin=$AUTOMODE_BIN\n"
      "elif [ -x {0} ]; then\n"
      "  bin={0}\n"
      "elif command -v automode >/dev/null 2>&1; then\n"
      "  bin=automode\n"
      "else\n"
      "  echo \"target-runner: \"{0}\" is gone and automode is not on PATH (set AUTOMODE_BIN)\" "
      ">&2\n"
      "  exit 1\n"
      "fi\n"
      "exec \"$bin\" target-runner \"$@\"\n",
      quoted);
}

}  // namespace

int init_race_folder(const std::string& folder) {
  const std::string mission_path = base::data_dir() + "/irace_scenarios/missions/aggregation.toml";
  const base::FileText mission = base::read_regular_file(mission_path, kMaxMissionBytes);
  if (const std::string problem =
          base::file_problem(mission_path, mission, "mission file", kMaxMissionBytes);
      !problem.empty())
    throw Error("race --init: " + problem);
  const std::vector<std::pair<std::string, std::string>> files = {
      {"scenario.txt", kScenario},
      {"parameters.txt", grammar::irace_parameters(4, 4)},
      {"instances.txt", "aggregation.toml\n"},
      {"aggregation.toml", mission.text},
      {"target-runner", target_runner(own_binary())},
  };
  std::string written, kept;
  for (const auto& [name, content] : files) {
    const std::string path = folder + "/" + name;
    const base::FileKind kind = base::file_kind(path);
    if (kind == base::FileKind::kRegular) {
      kept += fmt::format("{}{}", kept.empty() ? "" : ", ", name);
      continue;
    }
    if (kind != base::FileKind::kMissing)
      throw Error(fmt::format("race --init: {} is {}, not a file: move it away first", path,
                              base::file_kind_name(kind)));
    write_file_atomically(path, content);
    if (name == "target-runner" && ::chmod(path.c_str(), 0755) != 0)
      throw Error(fmt::format("race --init: {}: cannot make it executable ({})", path,
                              std::strerror(errno)));
    written += fmt::format("{}{}", written.empty() ? "" : ", ", name);
  }
  log_info(fmt::format("race --init: wrote {} in {}{}", written.empty() ? "nothing" : written,
                       folder, kept.empty() ? "" : fmt::format("; kept {} (already there)", kept)));
  log_info("race --init: now run `automode race` here (or R irace: `irace`)");
  return 0;
}

}  // namespace automode::runner
