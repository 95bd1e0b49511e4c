// The race's own overhead per experiment (everything but the target's work): irace's iterated
// race over grammar/vanilla.txt (133 parameters) with a no-op target, in-process
// (CallbackEvaluator) and through ProcessEvaluator with a no-op bash target-runner at
// --parallel 1 and 2; and, when R irace is installed, R irace on the same runner and scenario
// in the same run. Prints ms/experiment for each.
//
//   race_bench [experiments (default 2000)] [--no-r]
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "race/evaluator.hpp"
#include "race/iterated_race.hpp"
#include "race/parameters.hpp"
#include "race/process_evaluator.hpp"
#include "race/scenario.hpp"

namespace fs = std::filesystem;
using automode::race::Experiment;
using automode::race::Result;

namespace {

const char* kIrace = "/usr/lib/R/site-library/irace/bin/irace";

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void write_file(const fs::path& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
}

// A cheap deterministic cost that differs between configurations and seeds.
Result cheap_cost(const Experiment& e) {
  const std::size_t h = std::hash<std::string>{}(e.command_line) ^ (e.seed * 2654435761u);
  Result r;
  r.cost = static_cast<double>(h % 1000) / 1000.0;
  return r;
}

struct Outcome {
  double seconds = 0;
  std::int64_t experiments = 0;
};

Outcome run_ours(const fs::path& scenario_file, automode::race::Evaluator& evaluator,
                 int parallel) {
  namespace race = automode::race;
  race::Scenario scenario = race::read_scenario(scenario_file.string());
  scenario.parallel = parallel;
  scenario.validate();
  const race::ParameterSpace space =
      race::read_parameters(scenario.parameter_file, scenario.digits);
  const std::vector<std::string> instances = race::train_instances(scenario);
  race::IteratedRaceOptions options;
  options.seed = 7;
  const auto t0 = std::chrono::steady_clock::now();
  const race::IteratedRaceResult r =
      race::iterated_race(scenario, space, race::Forbidden{}, {}, instances, evaluator, options);
  return {seconds_since(t0), r.experiments};
}

void print(const char* what, const Outcome& o) {
  std::printf("%-52s %8.3f ms/experiment  (%lld experiments in %.2f s)\n", what,
              1000.0 * o.seconds / static_cast<double>(o.experiments),
              static_cast<long long>(o.experiments), o.seconds);
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  long budget = 2000;
  bool with_r = true;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--no-r") {
      with_r = false;
    } else {
      budget = std::atol(argv[i]);
    }
  }
  if (budget < 1400) budget = 1400;  // the 133-parameter space needs >= 1350

  const fs::path dir = fs::temp_directory_path() / ("automode-race-bench-" + std::to_string(getpid()));
  fs::create_directories(dir / "instances");
  for (int i = 1; i <= 10; ++i) write_file(dir / "instances" / ("inst" + std::to_string(i)), "");
  const fs::path runner = dir / "target-runner";
  // ID IID SEED INSTANCE CONFIG...: a cost from the ID and seed, with bash arithmetic only.
  write_file(runner, "#!/bin/bash\necho $(( ($1 * 7919 + $3) % 1000 ))\n");
  fs::permissions(runner, fs::perms::owner_all | fs::perms::group_read | fs::perms::others_read);
  const std::string parameters = std::string(AUTOMODE_SOURCE_DIR) + "/grammar/vanilla.txt";
  const auto scenario_text = [&](int parallel) {
    return "parameterFile = \"" + parameters + "\"\n" + "trainInstancesDir = \"" +
           (dir / "instances").string() + "\"\n" + "targetRunner = \"" + runner.string() +
           "\"\n" + "execDir = \"" + dir.string() + "\"\n" + "maxExperiments = " +
           std::to_string(budget) + "\nseed = 7\nparallel = " + std::to_string(parallel) +
           "\ndigits = 2\n";
  };
  const fs::path scenario = dir / "scenario.txt";
  write_file(scenario, scenario_text(1));

  std::printf("# race_bench: irace mode, grammar/vanilla.txt, %ld experiments, 10 instances\n",
              budget);
  int status = 0;
  try {
    automode::race::CallbackEvaluator noop(cheap_cost, 1);
    print("automode race, in-process no-op target", run_ours(scenario, noop, 1));
    for (int parallel : {1, 2}) {
      automode::race::Scenario s = automode::race::read_scenario(scenario.string());
      s.parallel = parallel;
      automode::race::ProcessEvaluator process(automode::race::process_options(s));
      const std::string what =
          "automode race, bash no-op target-runner, --parallel " + std::to_string(parallel);
      print(what.c_str(), run_ours(scenario, process, parallel));
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "race_bench: %s\n", e.what());
    status = 1;
  }

  if (with_r && ::access(kIrace, X_OK) == 0) {
    for (int parallel : {1, 2}) {
      const fs::path rs = dir / ("scenario-r" + std::to_string(parallel) + ".txt");
      write_file(rs, scenario_text(parallel));
      const std::string log = (dir / ("irace-" + std::to_string(parallel) + ".log")).string();
      const std::string command = std::string(kIrace) + " --scenario " + rs.string() +
                                  " --log-file " + (dir / "irace.Rdata").string() + " > " + log +
                                  " 2>&1";
      const auto t0 = std::chrono::steady_clock::now();
      const int rc = std::system(command.c_str());
      const double t = seconds_since(t0);
      if (rc != 0) {
        std::printf("R irace --parallel %d failed (status %d); see %s\n", parallel, rc,
                    log.c_str());
        status = 1;
        continue;
      }
      // The experiments R irace reports using.
      std::ifstream in(log);
      std::string line;
      long used = budget;
      while (std::getline(in, line)) {
        const auto at = line.find("# experimentsUsedSoFar:");
        if (at != std::string::npos) used = std::atol(line.c_str() + at + 23);
      }
      const std::string what =
          "R irace 3.5 (incl. R startup), --parallel " + std::to_string(parallel);
      print(what.c_str(), Outcome{t, used});
    }
  } else if (with_r) {
    std::printf("R irace not installed (%s): skipped\n", kIrace);
  }
  std::error_code ec;
  fs::remove_all(dir, ec);
  return status;
}
