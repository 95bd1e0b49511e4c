// End-to-end tests of the automode binary: exit codes, exact stdout, empty stderr on
// success, one-line errors.
#include "tests/support/cli.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "grammar/codec.hpp"
#include "runner/evaluate.hpp"
#include "runner/numbers.hpp"
#include "tests/support/scenes.hpp"

namespace automode::runner {
namespace {

using testing::mission_path;
using testing::run_cli;
using testing::words;

const std::string kExplore = "--nstates 1 --s0 0 --rwm0 50";
const std::string kPa1 = testing::kPa1;

std::vector<std::string> cat(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

double in_process(const std::string& pfsm, const std::string& mission, std::uint32_t seed) {
  return evaluate(grammar::parse(std::string_view(pfsm)), sim::load_mission(mission_path(mission)),
                  sim::reference_model(), seed)
      .score;
}

int lines(const std::string& s) { return static_cast<int>(std::count(s.begin(), s.end(), '\n')); }

void expect_one_line_error(const testing::CliResult& r, const std::string& needle) {
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find(needle), std::string::npos) << "stderr: " << r.err;
}

TEST(Cli, VersionAndHelp) {
  auto v = run_cli({"--version"});
  EXPECT_EQ(v.status, 0);
  EXPECT_EQ(v.out.rfind("automode ", 0), 0u);
  EXPECT_EQ(run_cli({"-v"}).out, v.out);  // as irace's -v
  for (const char* cmd : {"run", "target-runner", "dot", "grammar", "bench", "view"}) {
    auto h = run_cli({cmd, "--help"});
    EXPECT_EQ(h.status, 0) << cmd;
    EXPECT_GT(h.out.size(), 40u) << cmd;
    EXPECT_EQ(h.err, "") << cmd;
    EXPECT_EQ(run_cli({"help", cmd}).out, h.out) << cmd;  // as git help
  }
  auto top = run_cli({"--help"});
  EXPECT_EQ(top.status, 0);
  EXPECT_NE(top.out.find("target-runner"), std::string::npos);
  EXPECT_EQ(run_cli({"help"}).out, top.out);
  EXPECT_EQ(run_cli({"help", "help"}).out, top.out);
  EXPECT_TRUE(testing::is_one_line_error(run_cli({"--version", "extra"}),
                                         "automode: --version takes no arguments, not \"extra\""));
  EXPECT_TRUE(testing::is_one_line_error(run_cli({"-h", "run"}),
                                         "automode: -h takes no arguments, not \"run\""));
  EXPECT_TRUE(testing::is_one_line_error(run_cli({"help", "run", "dot"}),
                                         "automode: help: give one command"));
  EXPECT_EQ(run_cli({"help", "evostick", "design"}).out,
            run_cli({"evostick", "design", "--help"}).out);
  EXPECT_GT(run_cli({"help", "evostick", "design"}).out.size(), 40u);
  EXPECT_TRUE(testing::is_one_line_error(run_cli({"help", "--version"}),
                                         "automode: help: --version is not a command"));
  EXPECT_TRUE(testing::is_one_line_error(run_cli({"help", "bogus"}), "unknown command \"bogus\""));
  // No command: the usage on stderr (several lines, as `--help` prints it) and status 1.
  const auto none = run_cli({});
  EXPECT_EQ(none.status, 1);
  EXPECT_EQ(none.out, "");
  EXPECT_EQ(none.err, top.out);
}

TEST(Cli, RunPrintsTheScoreOfTheSeed) {
  const auto r =
      run_cli(cat({"run", "--mission", mission_path("aggregation"), "--seed", "3", "--fsm-config"},
                  words(kPa1)));
  EXPECT_EQ(r.status, 0);
  EXPECT_EQ(r.err, "");
  EXPECT_EQ(r.out, "Score " + format_number(in_process(kPa1, "aggregation", 3)) + "\n");
  const auto again =
      run_cli(cat({"run", "--mission", mission_path("aggregation"), "--seed", "3", "--fsm-config"},
                  words(kPa1)));
  EXPECT_EQ(again.out, r.out);
}

TEST(Cli, RunQuietPrintsBareNumber) {
  const auto r = run_cli(
      cat({"run", "--quiet", "--mission", mission_path("foraging"), "--seed", "0", "--fsm-config"},
          words(kExplore)));
  EXPECT_EQ(r.status, 0);
  EXPECT_EQ(r.out, format_number(in_process(kExplore, "foraging", 0)) + "\n");
}

TEST(Cli, RunsGiveOneLinePerSeedAndASummary) {
  const auto r = run_cli(cat(
      {"run", "--mission", mission_path("foraging"), "--seed", "5", "--runs", "3", "--fsm-config"},
      words(kExplore)));
  EXPECT_EQ(r.status, 0);
  std::string expected;
  for (std::uint32_t s = 5; s < 8; ++s)
    expected += "Score " + format_number(in_process(kExplore, "foraging", s)) + "\n";
  EXPECT_EQ(r.out, expected);
  EXPECT_EQ(r.err.rfind("n 3 mean ", 0), 0u) << r.err;
  EXPECT_EQ(lines(r.err), 1);
}

TEST(Cli, TargetRunnerPrintsExactlyTheNegatedScore) {
  const double score = in_process(kPa1, "aggregation", 11);
  const auto r =
      run_cli(cat({"target-runner", "7", "2", "11", mission_path("aggregation")}, words(kPa1)));
  EXPECT_EQ(r.status, 0);
  EXPECT_EQ(r.err, "");
  EXPECT_EQ(r.out, format_number(-score) + "\n");
  // irace's boundMax as a fifth, bare-number argument is skipped.
  const auto b = run_cli(
      cat({"target-runner", "7", "2", "11", mission_path("aggregation"), "250"}, words(kPa1)));
  EXPECT_EQ(b.status, 0);
  EXPECT_EQ(b.out, r.out);
}

// --time (maxTime scenarios): "cost time", the cost as without it, the time the CPU seconds of
// the simulation; a scenario's target-runner-time link passes it.
TEST(Cli, TargetRunnerTimePrintsCostAndTime) {
  const auto plain =
      run_cli(cat({"target-runner", "7", "2", "11", mission_path("aggregation")}, words(kPa1)));
  ASSERT_EQ(plain.status, 0) << plain.err;
  const std::string cost = plain.out.substr(0, plain.out.size() - 1);
  const std::string wrapper =
      testing::source_path("irace_scenarios/vanilla-aggregation/target-runner-time");
  testing::RunOptions with_bin;
  with_bin.env = {{"AUTOMODE_BIN", AUTOMODE_BINARY}};
  for (const auto& r :
       {run_cli(cat({"target-runner", "--time", "7", "2", "11", mission_path("aggregation")},
                    words(kPa1))),
        testing::run_program(
            wrapper, cat({"7", "2", "11", mission_path("aggregation")}, words(kPa1)), with_bin)}) {
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(r.err, "");
    ASSERT_EQ(r.out.rfind(cost + " ", 0), 0u) << r.out;
    const std::string time = r.out.substr(cost.size() + 1);
    ASSERT_FALSE(time.empty());
    EXPECT_EQ(time.back(), '\n');
    const double seconds = std::stod(time);
    EXPECT_GT(seconds, 0.0) << time;
    EXPECT_LT(seconds, 600.0) << time;
  }
  // Without the link's name, the wrapper prints the cost alone.
  const auto wrapped = testing::run_program(
      testing::source_path("irace_scenarios/vanilla-aggregation/target-runner"),
      cat({"7", "2", "11", mission_path("aggregation")}, words(kPa1)), with_bin);
  EXPECT_EQ(wrapped.out, plain.out);
}

TEST(Cli, TargetRunnerZeroIsNotNegative) {
  // Stop forever: no robot moves, aggregation score depends on placement only; foraging is 0.
  const auto r = run_cli(
      cat({"target-runner", "1", "1", "4", mission_path("foraging")}, words("--nstates 1 --s0 1")));
  EXPECT_EQ(r.status, 0);
  EXPECT_EQ(r.out, "0\n");
}

TEST(Cli, DotAndGrammar) {
  const auto d = run_cli(cat({"dot", "--fsm-config"}, words(kPa1)));
  EXPECT_EQ(d.status, 0);
  EXPECT_NE(d.out.find("digraph"), std::string::npos);
  EXPECT_NE(d.out.find("doublecircle"), std::string::npos);
  const auto g = run_cli({"grammar", "--states", "4", "--transitions", "4"});
  EXPECT_EQ(g.status, 0);
  EXPECT_EQ(g.out, testing::read_all(testing::source_path("grammar/vanilla.txt")));
}

TEST(Cli, TraceWritesEveryStep) {
  const testing::TempDir dir("trace");
  const std::string path = dir.file("trace.csv");
  const auto r = run_cli(cat({"run", "--quiet", "--mission", mission_path("aggregation"), "--seed",
                              "1", "--trace", path, "--fsm-config"},
                             words(kExplore)));
  EXPECT_EQ(r.status, 0);
  const std::string csv = testing::read_all(path);
  EXPECT_EQ(csv.rfind("step,robot,x,y,theta\n", 0), 0u);
  EXPECT_EQ(lines(csv), 1 + 2501 * 20);
}

TEST(CliErrors, EachBadInputIsOneLineAndExitOne) {
  const std::string agg = mission_path("aggregation");
  expect_one_line_error(
      run_cli(cat({"run", "--mission", agg, "--seed", "abc", "--fsm-config"}, words(kExplore))),
      "--seed");
  expect_one_line_error(
      run_cli(
          cat({"run", "--mission", agg, "--seed", "4294967296", "--fsm-config"}, words(kExplore))),
      "--seed");
  expect_one_line_error(
      run_cli(cat({"run", "--mission", agg, "--seed", "-1", "--fsm-config"}, words(kExplore))),
      "seed");
  expect_one_line_error(
      run_cli(cat({"run", "--mission", "/nonexistent/m.toml", "--seed", "1", "--fsm-config"},
                  words(kExplore))),
      "/nonexistent/m.toml");
  expect_one_line_error(run_cli(cat({"run", "--mission", agg, "--seed", "1", "--fsm-config"},
                                    words("--nstates 1 --s0 9"))),
                        "--s0");
  expect_one_line_error(run_cli({"run", "--mission", agg, "--seed", "1"}), "--fsm-config");
  expect_one_line_error(run_cli({"run", "--mission", agg, "--seed", "1", "--fsm-config"}), "PFSM");
  expect_one_line_error(
      run_cli(cat({"run", "--bogus", "--mission", agg, "--seed", "1", "--fsm-config"},
                  words(kExplore))),
      "--bogus");
  expect_one_line_error(run_cli(cat({"run", "--seed", "1", "--fsm-config"}, words(kExplore))),
                        "--mission");
  expect_one_line_error(
      run_cli(cat({"run", "--mission", agg, "--seed", "1", "--runs", "0", "--fsm-config"},
                  words(kExplore))),
      "--runs");
  expect_one_line_error(run_cli(cat({"run", "--mission", agg, "--seed", "1", "--model",
                                     "/nonexistent/model.toml", "--fsm-config"},
                                    words(kExplore))),
                        "/nonexistent/model.toml");
  expect_one_line_error(run_cli({"frobnicate"}), "frobnicate");
  expect_one_line_error(run_cli({"target-runner", "1", "1", "5"}), "target-runner");
  expect_one_line_error(run_cli(cat({"target-runner", "1", "1", "x5", agg}, words(kExplore))),
                        "SEED");
  expect_one_line_error(
      run_cli({"target-runner", "1", "1", "5", agg, "--nstates", "2", "--s0", "1"}), "--s1");
  expect_one_line_error(
      run_cli(cat({"target-runner", "1", "1", "5", "/nonexistent.toml"}, words(kExplore))),
      "/nonexistent.toml");
  expect_one_line_error(run_cli({"dot", "--nstates"}), "--nstates");
  expect_one_line_error(run_cli({"grammar", "--states", "9"}), "--states");
}

}  // namespace
}  // namespace automode::runner
