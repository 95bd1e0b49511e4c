// One file, one role (docs/outputs.md): no command writes one file for two outputs or over one
// of its inputs, no path option reads an empty value as its default, and the irace log of
// `ablation` is read as every other input (docs/inputs.md). End to end through the binary; every
// file a case could destroy is a copy in the test's own folder.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/cli.hpp"
#include "tests/support/scenes.hpp"
#include "tests/support/temp_dir.hpp"

namespace automode::runner {
namespace {

namespace fs = std::filesystem;
using testing::CliResult;
using testing::read_all;
using testing::run_cli;

const std::string kSynthetic = std::string(AUTOMODE_SOURCE_DIR) + "/tests/data/race/synthetic";
const std::string kIraceLog =
    std::string(AUTOMODE_SOURCE_DIR) + "/tests/data/race/irace-log/r-irace.Rdata";

struct Case {
  std::vector<std::string> args;
  std::string error;  // part of the one line on stderr
};

void expect_errors(const std::vector<Case>& cases) {
  for (const Case& c : cases) {
    std::string line;
    for (const std::string& a : c.args) line += "'" + a + "' ";
    SCOPED_TRACE(line);
    EXPECT_TRUE(testing::is_one_line_error(run_cli(c.args), c.error));
  }
}

// The synthetic race's scenario with its parameter file copied into `dir`, so that a case that
// wrongly wrote over it would destroy only the copy.
std::string synthetic_scenario(const std::string& dir) {
  fs::copy_file(kSynthetic + "/parameters.txt", dir + "/parameters.txt",
                fs::copy_options::overwrite_existing);
  fs::copy_file(kSynthetic + "/target-runner", dir + "/target-runner",
                fs::copy_options::overwrite_existing);
  const std::string scenario = dir + "/scenario.txt";
  std::ofstream(scenario) << "parameterFile = \"" << dir << "/parameters.txt\"\n"
                          << "trainInstancesDir = \"\"\n"
                          << "trainInstancesFile = \"" << kSynthetic << "/instances.txt\"\n"
                          << "targetRunner = \"" << dir << "/target-runner\"\n"
                          << "maxExperiments = 200\n";
  return scenario;
}

TEST(FileRoles, EvostickDesignOutputsAreThreeFiles) {
  const std::string dir = testing::test_dir().path();
  const std::string mission = dir + "/mission.toml";
  fs::copy_file(testing::mission_path("aggregation"), mission);
  const std::string before = read_all(mission);
  const std::vector<std::string> design = {"evostick",   "design", "--mission", mission,
                                           "--budget",   "1100",   "--seed",    "1",
                                           "--parallel", "1"};
  auto with = [&](std::vector<std::string> more) {
    std::vector<std::string> args = design;
    args.insert(args.end(), more.begin(), more.end());
    return args;
  };
  const std::string g = dir + "/g.txt";
  fs::create_directory(dir + "/sub");
  expect_errors({
      // The checkpoint, removed at the end, would take the genome or the log with it.
      {with({"--out", g, "--checkpoint", g}),
       "--out " + g + " and --checkpoint " + g + " are the same file: give each its own"},
      {with({"--out", g, "--checkpoint", dir + "/c.json", "--log", dir + "/./c.json"}),
       "--checkpoint " + dir + "/c.json and --log " + dir + "/./c.json are the same file"},
      {with({"--out", dir + "/h.txt", "--log", dir + "/sub/../h.txt"}),
       "--out " + dir + "/h.txt and --log " + dir + "/sub/../h.txt are the same file"},
      {with({"--out", mission}),
       "--out " + mission + " is the file --mission reads: write it elsewhere"},
  });
  EXPECT_EQ(read_all(mission), before);
  EXPECT_FALSE(fs::exists(g));
  EXPECT_FALSE(fs::exists(dir + "/h.txt"));
  // A checkpoint is renamed into place: a folder or a device cannot be one.
  expect_errors({{with({"--out", g, "--checkpoint", dir}),
                  "--checkpoint " + dir + ": is a directory, not a checkpoint file"},
                 {with({"--out", g, "--checkpoint", "/dev/null"}),
                  "--checkpoint /dev/null: is a character device, not a checkpoint file"}});
}

TEST(FileRoles, RaceOutputsAreNotEachOtherNorItsInputs) {
  const std::string dir = testing::test_dir().path();
  const std::string scenario = synthetic_scenario(dir);
  const std::string parameters = read_all(dir + "/parameters.txt");
  const std::string j = dir + "/j.jsonl";
  expect_errors({
      {{"race", "-s", scenario, "--journal", j, "--summary", j},
       "race: --journal " + j + " and --summary " + j + " are the same file: give each its own"},
      {{"race", "-s", scenario, "--summary", dir + "/s.json", "--log-file", dir + "/s.json"},
       "race: --summary " + dir + "/s.json and logFile (--log-file) " + dir +
           "/s.json are the same file"},
      {{"race", "-s", scenario, "--summary", scenario},
       "race: --summary " + scenario + " is the file --scenario reads: write it elsewhere"},
      {{"race", "-s", scenario, "--log-file", dir + "/parameters.txt"},
       "race: logFile (--log-file) " + dir + "/parameters.txt is the file parameterFile reads"},
      {{"race", "-s", scenario, "--summary", dir + "/target-runner"},
       "race: --summary " + dir + "/target-runner is the file targetRunner reads"},
  });
  EXPECT_EQ(read_all(dir + "/parameters.txt"), parameters);
  EXPECT_FALSE(fs::exists(j));
  EXPECT_FALSE(fs::exists(dir + "/s.json"));
}

// The builtin evaluator calls no target-runner: --timeout and --heartbeat have nothing to watch,
// and say so rather than being ignored.
TEST(FileRoles, RaceWarnsOfWatchersTheBuiltinEvaluatorHasNoUseFor) {
  const std::string scenario =
      std::string(AUTOMODE_SOURCE_DIR) + "/irace_scenarios/vanilla-aggregation/scenario.txt";
  for (const std::string flag : {"--timeout", "--heartbeat"}) {
    const CliResult r =
        run_cli({"race", "-s", scenario, "--evaluator", "builtin", "--check", flag, "5"});
    EXPECT_EQ(r.status, 0) << r.err;
    EXPECT_NE(
        r.err.find("automode race: warning: " + flag +
                   " watches target-runner calls; the builtin evaluator makes none (--evaluator "
                   "process does)\n"),
        std::string::npos)
        << r.err;
  }
  const CliResult quiet = run_cli({"race", "-s", scenario, "--evaluator", "builtin", "--check"});
  EXPECT_EQ(quiet.status, 0) << quiet.err;
  EXPECT_EQ(quiet.err.find("warning"), std::string::npos) << quiet.err;
}

// What a run, an evaluated genome and a page write is never one of the files they read.
TEST(FileRoles, RunsAndPagesWriteOverNoInput) {
  const std::string dir = testing::test_dir().path();
  const std::string mission = dir + "/mission.toml";
  fs::copy_file(testing::mission_path("aggregation"), mission);
  const std::string genome = dir + "/genome.json";
  ASSERT_EQ(run_cli({"evostick", "random-genome", "--seed", "1", "--out", genome}).status, 0);
  const std::string before = read_all(mission), genome_before = read_all(genome);
  const std::vector<std::string> pfsm = {"--fsm-config", "--nstates", "1", "--s0", "1"};
  auto with_pfsm = [&](std::vector<std::string> args) {
    args.insert(args.end(), pfsm.begin(), pfsm.end());
    return args;
  };
  expect_errors({
      {with_pfsm({"run", "--mission", mission, "--seed", "1", "--trace", mission}),
       "run: --trace " + mission + " is the file --mission reads: write it elsewhere"},
      {with_pfsm({"run", "--mission", mission, "--seed", "1", "--probes",
                  dir + "/../" + fs::path(dir).filename().string() + "/mission.toml"}),
       "run: --probes " + dir + "/../"},
      {{"evostick", "run", "--mission", mission, "--genome", genome, "--seed", "1", "--trace",
        genome},
       "evostick run: --trace " + genome + " is the file --genome reads: write it elsewhere"},
      {with_pfsm({"view", "--mission", mission, "--seed", "1", "-o", mission}),
       "view: --output " + mission + " is the file --mission reads: write it elsewhere"},
      {{"view", "--mission", mission, "--seed", "1", "-o", genome, "--genome", genome},
       "view: --output " + genome + " is the file --genome reads: write it elsewhere"},
  });
  EXPECT_EQ(read_all(mission), before);
  EXPECT_EQ(read_all(genome), genome_before);
}

// Descriptors are written directly, never replaced: two outputs may share one even when it
// goes to a regular file (stdout and stderr of a batch job in one file).
TEST(FileRoles, OutputsMayShareADescriptor) {
  const std::string dir = testing::test_dir().path();
  // The mission cut to 4 s: 1100 runs of 40 steps.
  std::string mission = read_all(testing::mission_path("aggregation"));
  const std::string duration = "duration = 250.0";
  ASSERT_NE(mission.find(duration), std::string::npos);
  mission.replace(mission.find(duration), duration.size(), "duration = 4.0");
  std::ofstream(dir + "/short.toml") << mission;
  const CliResult r =
      run_cli({"evostick", "design", "--mission", dir + "/short.toml", "--budget", "1100", "--seed",
               "1", "--parallel", "1", "--out", "/dev/stdout", "--log", "/dev/stdout", "--quiet"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("\"generation\""), std::string::npos) << r.out;
  // Such an --out has no default checkpoint beside it (it once went to
  // /dev/stdout.checkpoint.json).
  EXPECT_FALSE(fs::exists("/dev/stdout.checkpoint.json"));
  EXPECT_FALSE(fs::exists("/proc/self/fd/1.checkpoint.json"));
}

TEST(FileRoles, AblationWritesNoLogOverTheOneItReads) {
  const std::string dir = testing::test_dir().path();
  const std::string log = dir + "/irace.Rdata";
  fs::copy_file(kIraceLog, log);
  const std::string before = read_all(log);
  expect_errors(
      {{{"ablation", "-l", log, "-o", log},
        "ablation: --output-file " + log + " is the file --log-file reads: write it elsewhere"}});
  EXPECT_EQ(read_all(log), before);
}

TEST(FileRoles, EmptyPathsAreRefusedNotDefaulted) {
  const std::string mission = testing::mission_path("aggregation");
  const std::vector<std::string> pfsm = {"--fsm-config", "--nstates", "1", "--s0", "1"};
  auto run = [&](std::vector<std::string> args) {
    args.insert(args.end(), pfsm.begin(), pfsm.end());
    return args;
  };
  expect_errors({
      {run({"run", "--mission", "", "--seed", "1"}), "run: --mission: empty path"},
      {run({"run", "--mission", mission, "--seed", "1", "--model", ""}),
       "run: --model: empty path"},
      {{"bench", "--model", ""}, "bench: --model: empty path"},
      {{"bench", "--missions", ""}, "bench: --missions: empty path"},
      {{"grammar", "--output", ""}, "grammar: --output: empty path"},
      {{"evostick", "grammar", "--output", ""}, "evostick grammar: --output: empty path"},
      {{"evostick", "random-genome", "--seed", "1", "--out", ""},
       "evostick random-genome: --out: empty path"},
      {{"evostick", "run", "--mission", mission, "--genome", "", "--seed", "1"},
       "evostick run: --genome: empty path"},
      {{"evostick", "design", "--mission", mission, "--budget", "1100", "--seed", "1", "--out",
        "g.txt", "--model", ""},
       "evostick design: --model: empty path"},
      {run({"view", "--mission", mission, "--seed", "1", "-o", "x.html", "--model", ""}),
       "view: --model: empty path"},
      {{"race", "--scenario", ""}, "race: --scenario: empty path"},
      {{"ablation", "-l", ""}, "ablation: --log-file: empty path"},
      {{"ablation", "-l", kIraceLog, "-e", ""}, "ablation: --exec-dir: empty path"},
      // A path left out takes the next flag for its value: named as such.
      {run({"run", "--mission", "--seed", "1"}),
       "run: --mission: missing its path (--seed is the next flag)"},
      {{"evostick", "design", "--mission", mission, "--budget", "1100", "--seed", "1", "--out",
        "--parallel", "1"},
       "evostick design: --out: missing its path (--parallel is the next flag)"},
  });
}

// The irace log is a regular file of bounded size, as every input (docs/inputs.md): /dev/zero
// was read until memory ran out, a fifo waited forever.
TEST(FileRoles, AblationLogIsReadAsEveryInput) {
  const std::string dir = testing::test_dir().path();
  const std::string fifo = dir + "/fifo.Rdata";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const std::string cut = dir + "/cut.Rdata";
  const std::string whole = read_all(kIraceLog);
  std::ofstream(cut, std::ios::binary) << whole.substr(0, whole.size() / 2);
  expect_errors({
      {{"ablation", "-l", "/dev/zero"},
       "/dev/zero: not a regular file (a character device), not a Rdata file"},
      {{"ablation", "-l", fifo}, fifo + ": not a regular file (a fifo), not a Rdata file"},
      {{"ablation", "-l", dir}, dir + ": is a directory, not a Rdata file"},
      {{"ablation", "-l", dir + "/none.Rdata"},
       dir + "/none.Rdata: cannot open the Rdata file (no such file)"},
      {{"ablation", "-l", cut}, cut + ": truncated gzip data"},
      {{"ablation", "-l", kIraceLog, "-e", dir + "/none"},
       "with the command line's --exec-dir " + dir + "/none: execDir"},
      {{"ablation", "-l", kIraceLog, "--parallel", "x"},
       "command line --parallel x: parallel must be a number"},
  });
}

TEST(FileRoles, RefusedAblationFlagsAreNamedWithOrWithoutAValue) {
  expect_errors({
      {{"ablation", "-l", kIraceLog, "--plot"}, "ablation: --plot: draw the ablation log with R"},
      {{"ablation", "-l", kIraceLog, "-p", "x.pdf"},
       "ablation: --plot: draw the ablation log with R"},
      {{"ablation", "-l", kIraceLog, "-O", "pdf"},
       "ablation: --plot-type: draw the ablation log with R"},
      {{"ablation", "-l", kIraceLog, "--scenario"}, "ablation: --scenario is not supported"},
      {{"ablation", "-l", kIraceLog, "--new-path"},
       "ablation: --old-path/--new-path are not supported"},
  });
}

// The CSV comes whole or not at all: a bad mission, or a model no run can start with, leaves
// nothing on stdout (is_one_line_error also checks that stdout is empty).
TEST(FileRoles, BenchPrintsNoHalfCsv) {
  const std::string dir = testing::test_dir().path();
  fs::copy_file(testing::mission_path("aggregation"), dir + "/aggregation.toml");
  std::ofstream(dir + "/foraging.toml") << "[arena]\n";
  std::string model = read_all(std::string(AUTOMODE_SOURCE_DIR) + "/sim/models/reference.toml");
  const std::string step = "control_step = 0.1";
  ASSERT_NE(model.find(step), std::string::npos);
  model.replace(model.find(step), step.size(), "control_step = 1000");
  std::ofstream(dir + "/slow.toml") << model;
  expect_errors(
      {{{"bench", "--missions", dir, "--runs", "1"}, dir + "/foraging.toml"},
       {{"bench", "--missions", dir + "/none", "--runs", "1"}, dir + "/none/aggregation.toml"},
       {{"bench", "--runs", "1", "--model", dir + "/slow.toml"}, "makes no control steps"}});
}

// With one run per PFSM none is profiled: the shares are NA, not a row of zeros.
TEST(FileRoles, BenchOfOneRunHasNoShares) {
  const CliResult r = run_cli({"bench", "--runs", "1"});
  ASSERT_EQ(r.status, 0) << r.err;
  std::istringstream rows(r.out);
  std::string header, pa1, pf1;
  std::getline(rows, header);
  std::getline(rows, pa1);
  std::getline(rows, pf1);
  EXPECT_EQ(header.rfind("pfsm,mission,runs,median_ms,mean_ms,physics_pct,", 0), 0u);
  for (const std::string& row : {pa1, pf1}) {
    EXPECT_NE(row.find(",NA,NA,NA,NA,NA,NA,NA,NA,"), std::string::npos) << row;
    EXPECT_EQ(row.find(",0.0,"), std::string::npos) << row;
  }
}

// A newline in a path or an argument is shown escaped: the error stays one line.
TEST(FileRoles, ControlCharactersInArgumentsStayOnOneLine) {
  expect_errors({
      {{"run", "--mission", "no\nsuch", "--seed", "1", "--fsm-config", "--nstates", "1", "--s0",
        "1"},
       "automode: no\\nsuch: "},
      {{"race", "-s", "a\tb"}, "a\\tb"},
      {{"evostick", "run", "--mission", testing::mission_path("aggregation"), "--seed", "1",
        "--genome", "g\r1"},
       "g\\r1"},
  });
}

TEST(FileRoles, UnexpectedArgumentsAreListedInTheirOrder) {
  expect_errors({
      {{"run", "--mission", testing::mission_path("aggregation"), "--seed", "1", "x", "y", "z",
        "--fsm-config", "--nstates", "1", "--s0", "1"},
       "automode: run: the following arguments were not expected: x y z\n"},
      {{"grammar", "a", "b"},
       "automode: grammar: the following arguments were not expected: a b\n"},
  });
}

}  // namespace
}  // namespace automode::runner
