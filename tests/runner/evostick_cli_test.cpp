// End-to-end tests of `automode evostick`: exit codes, exact stdout, one-line errors, the
// design's files, Ctrl-C (whatever the simulator's speed), and (Slow) that a budget-7000
// design beats the best of 100 random genomes on fresh seeds.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <numeric>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "base/parallel.hpp"
#include "evostick/evolution.hpp"
#include "evostick/genome.hpp"
#include "evostick/irace_parameters.hpp"
#include "evostick/perceptron.hpp"
#include "runner/numbers.hpp"
#include "sim/mission.hpp"
#include "sim/model.hpp"
#include "sim/world.hpp"
#include "tests/support/cli.hpp"
#include "tests/support/scenes.hpp"

namespace automode::runner {
namespace {

using testing::CliResult;
using testing::mission_path;
using testing::read_all;
using testing::run_cli;

// `name` in the running test's own fresh folder (tests/support/temp_dir.hpp).
std::string temp_path(const std::string& name) { return testing::test_dir().file(name); }

int lines(const std::string& s) { return static_cast<int>(std::count(s.begin(), s.end(), '\n')); }

void expect_one_line_error(const CliResult& r, const std::string& needle) {
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_EQ(r.err.rfind("automode: ", 0), 0u) << r.err;
  EXPECT_NE(r.err.find(needle), std::string::npos) << "stderr: " << r.err;
}

std::string write_text(const std::string& name, const std::string& text) {
  const std::string path = temp_path(name);
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

evostick::Genome genome_of_seed(std::uint32_t seed) {
  sim::Rng rng(seed, 4242);
  return evostick::random_genome(rng);
}

std::string genome_file(const std::string& name, const evostick::Genome& g) {
  const std::string path = temp_path(name);
  evostick::write_genome(path, g);
  return path;
}

// The score of `g` on the mission file `mission` with `seed`, computed in this process.
double in_process(const evostick::Genome& g, const std::string& mission, std::uint32_t seed) {
  return sim::run(sim::load_mission(mission), sim::reference_model(),
                  evostick::perceptron_factory(g), seed)
      .score;
}

std::vector<std::string> weight_tokens(const evostick::Genome& g) {
  std::vector<std::string> tokens;
  for (std::size_t k = 0; k < evostick::kWeights; ++k) {
    std::string name = "--w";
    name += std::to_string(k);
    tokens.push_back(name);
    tokens.push_back(evostick::format_weight(g[k]));
  }
  return tokens;
}

std::vector<std::string> cat(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

// The shipped mission `task` (aggregation unless told) cut to `seconds`, so a design takes well
// under a second.
std::string short_mission(double seconds, const std::string& task = "aggregation") {
  std::string text = read_all(mission_path(task));
  const std::string key = "duration = 250.0";
  const std::size_t at = text.find(key);
  EXPECT_NE(at, std::string::npos);
  text.replace(at, key.size(), "duration = " + std::to_string(seconds));
  return write_text("short-" + task + "-" + std::to_string(seconds) + ".toml", text);
}

std::vector<double> numbers_of(const std::string& out) {
  std::istringstream in(out);
  std::vector<double> v;
  for (double x; in >> x;) v.push_back(x);
  return v;
}

double mean(const std::vector<double>& v) {
  return std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}

TEST(EvostickCli, HelpAndUsage) {
  const CliResult top = run_cli({"--help"});
  EXPECT_NE(top.out.find("evostick"), std::string::npos);
  const CliResult help = run_cli({"evostick", "--help"});
  EXPECT_EQ(help.status, 0);
  EXPECT_EQ(help.err, "");
  for (const char* cmd : {"design", "run", "target-runner", "grammar", "random-genome"}) {
    EXPECT_NE(help.out.find(cmd), std::string::npos) << cmd;
    const CliResult h = run_cli({"evostick", cmd, "--help"});
    EXPECT_EQ(h.status, 0) << cmd;
    EXPECT_GT(h.out.size(), 80u) << cmd;
    EXPECT_EQ(h.err, "") << cmd;
  }
  const CliResult none = run_cli({"evostick"});
  EXPECT_EQ(none.status, 1);
  EXPECT_NE(none.err.find("Usage: automode evostick"), std::string::npos);
  expect_one_line_error(run_cli({"evostick", "evolve"}), "unknown command \"evolve\"");
}

TEST(EvostickCli, GrammarIsTheCheckedInParameterFile) {
  const CliResult g = run_cli({"evostick", "grammar"});
  EXPECT_EQ(g.status, 0);
  EXPECT_EQ(g.err, "");
  EXPECT_EQ(g.out, read_all(testing::source_path("evostick/evostick.txt")))
      << "regenerate with `automode evostick grammar --output evostick/evostick.txt`";
  EXPECT_EQ(g.out, evostick::irace_parameters());
  const std::string path = temp_path("evostick.txt");
  const CliResult w = run_cli({"evostick", "grammar", "--output", path});
  EXPECT_EQ(w.status, 0);
  EXPECT_EQ(w.out, "");
  EXPECT_EQ(read_all(path), g.out);
  std::remove(path.c_str());
}

TEST(EvostickCli, RandomGenomeIsTheFirstOfTheDesignsInitialPopulation) {
  sim::Rng rng(17, evostick::kEvolutionStream);
  const std::string expected = evostick::format_genome(evostick::random_genome(rng));
  const CliResult r = run_cli({"evostick", "random-genome", "--seed", "17"});
  EXPECT_EQ(r.status, 0);
  EXPECT_EQ(r.err, "");
  EXPECT_EQ(r.out, expected);
  const std::string path = temp_path("random.txt");
  EXPECT_EQ(run_cli({"evostick", "random-genome", "--seed", "17", "--out", path}).status, 0);
  EXPECT_EQ(read_all(path), expected);
  std::remove(path.c_str());
}

// The missions are cut to 50 s: the score printed is what matters, not the mission's length
// (a random genome's robots press into the walls, slow under the sanitizers).
TEST(EvostickCli, RunPrintsTheScoreOfEachSeed) {
  const std::string aggregation = short_mission(50.0), foraging = short_mission(50.0, "foraging");
  const evostick::Genome g = genome_of_seed(1);
  const std::string path = genome_file("run.txt", g);
  const CliResult one =
      run_cli({"evostick", "run", "--mission", aggregation, "--genome", path, "--seed", "3"});
  EXPECT_EQ(one.status, 0);
  EXPECT_EQ(one.err, "");
  EXPECT_EQ(one.out, "Score " + format_number(in_process(g, aggregation, 3)) + "\n");

  const CliResult quiet = run_cli(
      {"evostick", "run", "--quiet", "--mission", foraging, "--genome", path, "--seed", "0"});
  EXPECT_EQ(quiet.status, 0);
  EXPECT_EQ(quiet.out, format_number(in_process(g, foraging, 0)) + "\n");

  const CliResult runs = run_cli({"evostick", "run", "--mission", aggregation, "--genome", path,
                                  "--seed", "5", "--runs", "3"});
  EXPECT_EQ(runs.status, 0);
  std::string expected;
  for (std::uint32_t s = 5; s < 8; ++s)
    expected += "Score " + format_number(in_process(g, aggregation, s)) + "\n";
  EXPECT_EQ(runs.out, expected);
  EXPECT_EQ(runs.err.rfind("n 3 mean ", 0), 0u) << runs.err;
  EXPECT_EQ(lines(runs.err), 1);
  for (const std::string& p : {path, aggregation, foraging}) std::remove(p.c_str());
}

TEST(EvostickCli, TargetRunnerPrintsExactlyTheNegatedScore) {
  const std::string aggregation = short_mission(50.0);
  const evostick::Genome g = genome_of_seed(2);
  const double score = in_process(g, aggregation, 11);
  const CliResult r =
      run_cli(cat({"evostick", "target-runner", "7", "2", "11", aggregation}, weight_tokens(g)));
  EXPECT_EQ(r.status, 0);
  EXPECT_EQ(r.err, "");
  EXPECT_EQ(r.out, format_number(-score) + "\n");
  // irace's boundMax as a fifth, bare-number argument is skipped.
  const CliResult b = run_cli(
      cat({"evostick", "target-runner", "7", "2", "11", aggregation, "250"}, weight_tokens(g)));
  EXPECT_EQ(b.status, 0);
  EXPECT_EQ(b.out, r.out);
  // Zero weights: no robot moves, foraging scores 0, printed "0" (never "-0").
  const CliResult zero =
      run_cli(cat({"evostick", "target-runner", "1", "1", "4", mission_path("foraging")},
                  weight_tokens(evostick::Genome{})));
  EXPECT_EQ(zero.status, 0);
  EXPECT_EQ(zero.out, "0\n");
  std::remove(aggregation.c_str());
}

TEST(EvostickCli, BadInputsAreOneLineErrors) {
  const std::string mission = mission_path("aggregation");
  const std::string good = genome_file("good.txt", genome_of_seed(3));
  std::string text = evostick::format_genome(genome_of_seed(3));
  const std::string short_genome = write_text("short.txt", text.substr(0, text.rfind(' ')) + "\n");
  const std::string word = write_text("word.txt", "abc " + text.substr(text.find(' ') + 1));
  const std::string range = write_text("range.txt", "5.5 " + text.substr(text.find(' ') + 1));
  const std::string missing = temp_path("missing.txt");
  auto run = [&](const std::string& genome) {
    return run_cli({"evostick", "run", "--mission", mission, "--genome", genome, "--seed", "1"});
  };
  expect_one_line_error(run(missing), missing + ": cannot read genome file");
  expect_one_line_error(run(short_genome), "expected 50 weights (one line of numbers), found 49");
  expect_one_line_error(run(word), "weight 0: \"abc\" is not a number");
  expect_one_line_error(run(range), "weight 0: 5.5 out of range [-5, 5]");
  expect_one_line_error(
      run_cli({"evostick", "run", "--mission", mission, "--genome", good, "--seed", "-1"}),
      "--seed");
  expect_one_line_error(run_cli({"evostick", "run", "--mission", mission, "--seed", "1"}),
                        "--genome");
  expect_one_line_error(run_cli({"evostick", "run", "--mission", temp_path("nowhere.toml"),
                                 "--genome", good, "--seed", "1"}),
                        "nowhere.toml");
  expect_one_line_error(run_cli({"evostick", "run", "--mission", mission, "--genome", good,
                                 "--seed", "4294967295", "--runs", "2"}),
                        "--runs: seeds beyond 4294967295");

  const std::string out = temp_path("never.txt");
  auto design = [&](std::vector<std::string> extra) {
    return run_cli(cat({"evostick", "design"}, extra));
  };
  expect_one_line_error(
      design({"--mission", mission, "--budget", "1099", "--seed", "1", "--out", out}),
      "--budget: budget 1099 is too small");
  expect_one_line_error(
      design({"--mission", mission, "--budget", "10k", "--seed", "1", "--out", out}),
      "--budget: \"10k\" is not an integer");
  expect_one_line_error(design({"--mission", mission, "--budget", "2000", "--seed", "1"}), "--out");
  expect_one_line_error(design({"--budget", "2000", "--seed", "1", "--out", out}), "--mission");
  expect_one_line_error(design({"--mission", mission, "--budget", "2000", "--out", out}), "--seed");
  expect_one_line_error(design({"--mission", mission, "--seed", "1", "--out", out}), "--budget");
  expect_one_line_error(design({"--mission", mission, "--budget", "2000", "--seed", "1", "--out",
                                out, "--parallel", "0"}),
                        "--parallel");
  expect_one_line_error(design({"--mission", mission, "--budget", "2000", "--seed", "1", "--out",
                                "/nonexistent-dir/g.txt"}),
                        "--out: /nonexistent-dir/g.txt: cannot write: the folder /nonexistent-dir "
                        "does not exist");
  EXPECT_FALSE(std::ifstream(out).good());

  const std::vector<std::string> head{"evostick", "target-runner", "1", "1", "1", mission};
  std::vector<std::string> weights = weight_tokens(genome_of_seed(4));
  std::vector<std::string> t = weights;
  t.erase(t.begin() + 2 * 9, t.begin() + 2 * 9 + 2);
  expect_one_line_error(run_cli(cat(head, t)),
                        "evostick target-runner: --w9: missing (every weight --w0 ... --w49 is "
                        "required)");
  t = cat(weights, {"--w9", "0"});
  expect_one_line_error(run_cli(cat(head, t)), "evostick target-runner: --w9: given twice");
  t = weights;
  t[2 * 30 + 1] = "-6";
  expect_one_line_error(run_cli(cat(head, t)),
                        "evostick target-runner: --w30: -6 out of range [-5, 5]");
  t[2 * 30 + 1] = "one";
  expect_one_line_error(run_cli(cat(head, t)), "--w30: \"one\" is not a number");
  expect_one_line_error(run_cli(cat(head, cat(weights, {"--w50", "1"}))), "--w50: no such weight");
  expect_one_line_error(
      run_cli({"evostick", "target-runner", "1", "1", "1"}),
      "expected ID IID SEED INSTANCE [BOUND] --w0 X ... --w49 X, got 3 arguments");
  expect_one_line_error(
      run_cli(cat({"evostick", "target-runner", "1", "1", "x", mission}, weights)), "SEED");
  for (const std::string& p : {good, short_genome, word, range}) std::remove(p.c_str());
}

// --out and --log are checked before the first generation (issue 17, classes 5 and 6): each of
// these used to run the design, silently without a log or failing only after a generation.
TEST(EvostickCli, DesignOutputPathsAreCheckedBeforeTheFirstGeneration) {
  const std::string mission = mission_path("aggregation");
  const std::string dir = temp_path("outputs-dir");
  std::filesystem::create_directories(dir);
  const std::string out = temp_path("outputs-genome.txt");
  const struct {
    std::vector<std::string> options;
    std::string expected;
  } cases[] = {
      {{"--out", out, "--log", ""}, "--log: empty path"},
      {{"--out", out, "--log", dir}, "--log: " + dir + ": is a directory, not a file"},
      {{"--out", out, "--log", dir + "/no/log.jsonl"},
       "--log: " + dir + "/no/log.jsonl: cannot write: the folder " + dir + "/no does not exist"},
      {{"--out", ""}, "--out: empty path"},
      {{"--out", dir}, "--out: " + dir + ": is a directory, not a file"},
      {{"--out", dir + "/no/genome.txt"},
       "--out: " + dir + "/no/genome.txt: cannot write: the folder " + dir + "/no does not exist"},
  };
  for (const auto& c : cases) {
    std::vector<std::string> args{"evostick", "design", "--mission", mission,
                                  "--budget", "1100",   "--seed",    "1"};
    args.insert(args.end(), c.options.begin(), c.options.end());
    SCOPED_TRACE(::testing::PrintToString(c.options));
    expect_one_line_error(run_cli(args), c.expected);
  }
  EXPECT_FALSE(std::filesystem::exists(out));
  std::filesystem::remove_all(dir);
}

// The debug level adds each generation's fitnesses (4 digits), those of the --log line; warn
// hides the plan and the progress (docs/outputs.md, "Log levels").
TEST(EvostickCli, DesignLogLevels) {
  const std::string mission = short_mission(1.0);
  const std::string out = temp_path("levels.txt"), log = temp_path("levels.jsonl");
  const CliResult debug =
      run_cli({"evostick", "design", "--mission", mission, "--budget", "1100", "--seed", "4",
               "--out", out, "--parallel", "2", "--log", log, "--log-level", "debug"});
  ASSERT_EQ(debug.status, 0) << debug.err;
  const std::string first_line = read_all(log).substr(0, read_all(log).find('\n'));
  const nlohmann::json generation = nlohmann::json::parse(first_line);
  std::string expected = "generation 1: fitness of genomes 0-99:";
  ASSERT_EQ(generation["fitness"].size(), 100u);
  for (const auto& f : generation["fitness"])
    expected += " " + runner::human_number(f.get<double>());
  EXPECT_NE(debug.err.find(expected + "\n"), std::string::npos) << debug.err;
  EXPECT_NE(debug.err.find("generation 1/1: best "), std::string::npos) << debug.err;

  const CliResult warn =
      run_cli({"evostick", "design", "--mission", mission, "--budget", "1100", "--seed", "4",
               "--out", temp_path("levels-warn.txt"), "--parallel", "2", "--log-level", "warn"});
  ASSERT_EQ(warn.status, 0) << warn.err;
  EXPECT_EQ(warn.err, "");
  EXPECT_EQ(read_all(temp_path("levels-warn.txt")), read_all(out));
  // --quiet lowers the level to warn; --log-level raises it again, without plan or progress.
  const CliResult quiet =
      run_cli({"evostick", "design", "--mission", mission, "--budget", "1100", "--seed", "4",
               "--out", temp_path("levels-quiet.txt"), "--quiet", "--log-level", "debug"});
  ASSERT_EQ(quiet.status, 0) << quiet.err;
  EXPECT_EQ(quiet.err, expected + "\n");
  // --quiet alone lowers AUTOMODE_LOG_LEVEL=debug to warn.
  testing::RunOptions debug_env;
  debug_env.env = {{"AUTOMODE_LOG_LEVEL", "debug"}};
  const CliResult quiet_env =
      testing::run_program(AUTOMODE_BINARY,
                           {"evostick", "design", "--mission", mission, "--budget", "1100",
                            "--seed", "4", "--out", temp_path("levels-quiet-env.txt"), "--quiet"},
                           debug_env);
  ASSERT_EQ(quiet_env.status, 0) << quiet_env.err;
  EXPECT_EQ(quiet_env.err, "");
  expect_one_line_error(run_cli({"evostick", "design", "--mission", mission, "--budget", "1100",
                                 "--seed", "4", "--out", out, "--log-level", "verbose"}),
                        "--log-level: unknown log level \"verbose\"");
}

TEST(EvostickCli, DesignWritesTheWinnerAndIsTheSameOnAnyThreadCount) {
  const std::string mission = short_mission(1.0);
  const std::string one = temp_path("design-1.txt"), two = temp_path("design-2.txt");
  const std::string log = temp_path("design.jsonl");
  const CliResult a = run_cli({"evostick", "design", "--mission", mission, "--budget", "1300",
                               "--seed", "9", "--out", one, "--parallel", "1", "--log", log});
  ASSERT_EQ(a.status, 0) << a.err;
  EXPECT_EQ(a.out, "");
  EXPECT_NE(a.err.find("1 generations x 100 genomes x 10 seeds + post-evaluation of 100 genomes x "
                       "3 seeds (1300 runs)"),
            std::string::npos)
      << a.err;
  EXPECT_NE(a.err.find("generation 1/1: best "), std::string::npos) << a.err;
  EXPECT_NE(a.err.find("budget 1000/1300 runs"), std::string::npos) << a.err;
  EXPECT_NE(a.err.find("post-evaluation mean of the winner "), std::string::npos) << a.err;
  EXPECT_NO_THROW(evostick::read_genome(one));
  EXPECT_EQ(lines(read_all(log)), 2);  // one generation, then the post-evaluation
  EXPECT_NE(read_all(log).find("\"post_evaluation\""), std::string::npos);

  const CliResult b = run_cli({"evostick", "design", "--mission", mission, "--budget", "1300",
                               "--seed", "9", "--out", two, "--parallel", "3", "--quiet"});
  ASSERT_EQ(b.status, 0) << b.err;
  EXPECT_EQ(b.err, "");
  EXPECT_EQ(read_all(two), read_all(one));
  // The winner's post-evaluation mean, as printed, is its mean over the post-evaluation seeds.
  const std::string err = a.err;
  const std::string key = "post-evaluation mean of the winner ";
  const double printed = std::stod(err.substr(err.find(key) + key.size()));
  const std::string first_key = "seeds from ";
  const auto first =
      static_cast<std::uint32_t>(std::stoul(err.substr(err.find(first_key) + first_key.size())));
  const CliResult assess = run_cli({"evostick", "run", "--quiet", "--mission", mission, "--genome",
                                    one, "--seed", std::to_string(first), "--runs", "3"});
  ASSERT_EQ(assess.status, 0) << assess.err;
  // Printed for people at 4 significant digits (runner/numbers.hpp, human_number).
  EXPECT_NEAR(mean(numbers_of(assess.out)), printed, 5e-4 * std::max(1.0, std::abs(printed)));
  EXPECT_GE(first, 2147483648u);
  for (const std::string& p : {one, two, log, mission}) std::remove(p.c_str());
}

// The best genome of the last generation line of a --log file (empty if there is none).
std::vector<double> last_logged_best_genome(const std::string& log) {
  const std::string key = "\"best_genome\":[";
  const std::size_t at = log.rfind(key);
  if (at == std::string::npos) return {};
  std::vector<double> weights;
  const char* p = log.c_str() + at + key.size();
  while (*p != ']' && *p != '\0') {
    char* end = nullptr;
    weights.push_back(std::strtod(p, &end));
    if (end == p) return {};
    p = *end == ',' ? end + 1 : end;
  }
  return weights;
}

// Ctrl-C, or what a scheduler sends (SIGTERM) or a closed terminal (SIGHUP), during a
// design, whatever the simulator's speed: the budget is the largest allowed (10^10 runs:
// 8,000,000 generations, which no machine finishes), and the signal is sent only once the
// second generation's progress line is out, so at least two generations are done. The
// exit status is 128 + the signal, as a shell reports it.
class EvostickStop : public ::testing::TestWithParam<int> {};

TEST_P(EvostickStop, LeavesTheBestGenomeSoFar) {
  const int signal = GetParam();
  const std::string tag = "interrupted-" + std::to_string(signal);
  const std::string mission = short_mission(1.0);
  const std::string out = temp_path(tag + ".txt");
  const std::string log = temp_path(tag + ".jsonl");
  const std::string err_path = temp_path(tag + ".err");
  std::remove(out.c_str());
  const std::int64_t budget = evostick::kMaxBudget;
  const int generations = evostick::split_budget(budget).generations;
  ASSERT_EQ(generations, 8000000);
  const std::vector<std::string> args{
      "evostick", "design", "--mission", mission, "--budget",   std::to_string(budget),
      "--seed",   "2",      "--out",     out,     "--parallel", "2",
      "--log",    log};
  const pid_t pid = testing::start_cli(args, err_path);
  ASSERT_GT(pid, 0);
  // The second generation's progress line comes after its genome is written to --out.
  const std::string second = "generation 2/" + std::to_string(generations) + ": ";
  int wstatus = 0;
  const bool ready = testing::wait_while_running(
      pid, [&] { return read_all(err_path).find(second) != std::string::npos; }, &wstatus);
  if (ready) {
    ::kill(pid, signal);
    ASSERT_EQ(waitpid(pid, &wstatus, 0), pid);
  }
  const std::string err = read_all(err_path);
  ASSERT_TRUE(ready) << "the design ended (or hung) before its second generation: status "
                     << wstatus << "\n"
                     << err;
  ASSERT_TRUE(WIFEXITED(wstatus)) << err;
  EXPECT_EQ(WEXITSTATUS(wstatus), 128 + signal) << err;
  const std::string last = err.substr(err.rfind('\n', err.size() - 2) + 1);
  EXPECT_NE(last.find("interrupted after"), std::string::npos) << err;
  EXPECT_NE(last.find(out), std::string::npos) << err;
  // "interrupted after K of G generations; the best genome of generation K ...": K >= 2, and
  // the log has K generation lines, then the interruption.
  const std::string after = "interrupted after ";
  const std::size_t at = last.find(after);
  ASSERT_NE(at, std::string::npos) << err;
  const long done = std::strtol(last.c_str() + at + after.size(), nullptr, 10);
  EXPECT_GE(done, 2) << err;
  const std::string of = " of " + std::to_string(generations) +
                         " generations; the best genome of generation " + std::to_string(done);
  EXPECT_NE(last.find(of), std::string::npos) << err;
  const std::string log_text = read_all(log);
  EXPECT_EQ(lines(log_text), done + 1) << log_text;
  const std::string record =
      "{\"generations_done\":" + std::to_string(done) + ",\"interrupted\":true}\n";
  EXPECT_NE(log_text.find(record), std::string::npos) << log_text;
  // --out holds the best genome of the last finished generation.
  evostick::Genome written{};
  ASSERT_NO_THROW(written = evostick::read_genome(out)) << read_all(out);
  const std::vector<double> logged = last_logged_best_genome(log_text);
  ASSERT_EQ(logged.size(), evostick::kWeights) << log_text;
  for (std::size_t k = 0; k < evostick::kWeights; ++k) EXPECT_EQ(written[k], logged[k]) << k;
  EXPECT_FALSE(std::ifstream(out + ".tmp").good());
  for (const std::string& p : {out, log, err_path, mission}) std::remove(p.c_str());
}

INSTANTIATE_TEST_SUITE_P(Signals, EvostickStop, ::testing::Values(SIGINT, SIGTERM, SIGHUP),
                         [](const auto& info) {
                           return std::string(info.param == SIGINT    ? "SIGINT"
                                              : info.param == SIGTERM ? "SIGTERM"
                                                                      : "SIGHUP");
                         });

// A design stopped as a scheduler's time limit stops it (SIGTERM) continues with --resume from
// its checkpoint (the last finished generation) to the genome, byte for byte, and the log
// lines of the uninterrupted design (docs/evostick.md, "Resuming").
TEST(EvostickCli, ResumedDesignEndsAsTheUninterruptedOne) {
  const std::string mission = short_mission(4.0);
  const std::string whole_out = temp_path("resume-whole.txt");
  const std::string whole_log = temp_path("resume-whole.jsonl");
  // 3100 runs: 2 generations and 11 post-evaluation runs per genome.
  const auto design = [&](const std::string& out, const std::vector<std::string>& extra) {
    std::vector<std::string> args{"evostick", "design", "--mission", mission, "--budget",   "3100",
                                  "--seed",   "5",      "--out",     out,     "--parallel", "2"};
    args.insert(args.end(), extra.begin(), extra.end());
    return args;
  };
  const CliResult whole = run_cli(design(whole_out, {"--log", whole_log}));
  ASSERT_EQ(whole.status, 0) << whole.err;
  EXPECT_FALSE(std::filesystem::exists(whole_out + ".checkpoint.json"));  // removed at the end

  const std::string out = temp_path("resume.txt"), log = temp_path("resume.jsonl");
  const std::string checkpoint = out + ".checkpoint.json";
  const std::string err_path = temp_path("resume.err");
  const pid_t pid = testing::start_cli(design(out, {"--log", log}), err_path);
  ASSERT_GT(pid, 0);
  int wstatus = 0;
  const bool ready = testing::wait_while_running(
      pid, [&] { return std::filesystem::exists(checkpoint); }, &wstatus);
  if (ready) {
    ::kill(pid, SIGTERM);
    ASSERT_EQ(waitpid(pid, &wstatus, 0), pid);
  }
  const std::string err = read_all(err_path);
  ASSERT_TRUE(ready) << "the design ended before its first checkpoint: " << err;
  ASSERT_TRUE(WIFEXITED(wstatus)) << err;
  EXPECT_EQ(WEXITSTATUS(wstatus), 128 + SIGTERM) << err;
  EXPECT_NE(err.find("continue with --resume (checkpoint " + checkpoint + ")"), std::string::npos)
      << err;
  ASSERT_TRUE(std::filesystem::exists(checkpoint));
  // Generations finished when the signal came: 1 (or 2, had the second finished at once).
  const std::string after = "interrupted after ";
  ASSERT_NE(err.find(after), std::string::npos) << err;
  const long done = std::strtol(err.c_str() + err.find(after) + after.size(), nullptr, 10);
  ASSERT_TRUE(done == 1 || done == 2) << err;

  // Without --resume the checkpoint is not overwritten; another design's is refused.
  expect_one_line_error(
      run_cli(design(out, {})),
      "--checkpoint " + checkpoint + ": exists (an unfinished design): continue it with --resume");
  std::vector<std::string> other = design(out, {"--resume"});
  other[7] = "6";  // --seed 6
  expect_one_line_error(run_cli(other),
                        "--resume: " + checkpoint + ": made by another design (its seed differs)");
  expect_one_line_error(run_cli(design(temp_path("never.txt"), {"--resume"})),
                        "--resume: " + temp_path("never.txt") + ".checkpoint.json: no checkpoint");
  // A hand-edited checkpoint is refused, naming what is wrong.
  const nlohmann::json real = nlohmann::json::parse(read_all(checkpoint));
  const std::vector<std::pair<std::function<void(nlohmann::json&)>, std::string>> edits = {
      {[](nlohmann::json& j) { j["extra"] = 1; },
       "unknown key \"extra\" (not written by automode)"},
      {[](nlohmann::json& j) { j.erase("design"); }, "not an automode evostick checkpoint"},
      {[](nlohmann::json& j) { j["format"] = 1; }, "not an automode evostick checkpoint"},
      {[](nlohmann::json& j) { j["best"].push_back(0.0); }, "best: 51 weights, not 50"},
      {[](nlohmann::json& j) { j["population"][7].erase(0); }, "population[7]: 49 weights, not 50"},
      {[](nlohmann::json& j) { j["best"][0] = 7.0; }, "best: weight 0 is 7, outside [-5, 5]"},
      {[](nlohmann::json& j) { j["population"][3][2] = 1e300; },
       "population[3]: weight 2 is 1e+300, outside [-5, 5]"},
      {[](nlohmann::json& j) { j["runs"] = 5; },
       fmt::format("runs is 5, but {} generations make {}", done, 1000 * done)},
  };
  const std::string edited = temp_path("resume-edited.json");
  for (const auto& [edit, error] : edits) {
    nlohmann::json j = real;
    edit(j);
    std::ofstream(edited) << j.dump();
    expect_one_line_error(run_cli(design(out, {"--resume", "--checkpoint", edited})),
                          "--resume: " + edited + ": " + error);
  }
  std::remove(edited.c_str());

  const CliResult resumed = run_cli(design(out, {"--resume", "--log", log}));
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  EXPECT_NE(resumed.err.find(fmt::format("# resuming from {}: {} of 2 generations done, {} runs",
                                         checkpoint, done, 1000 * done)),
            std::string::npos)
      << resumed.err;
  EXPECT_EQ(read_all(out), read_all(whole_out));
  EXPECT_FALSE(std::filesystem::exists(checkpoint));
  // The log: the finished generations, the interruption, then what the uninterrupted design
  // logged after them (elapsed times aside).
  const auto without_times = [](const std::string& text) {
    std::vector<nlohmann::json> records;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) {
      nlohmann::json j = nlohmann::json::parse(line);
      j.erase("elapsed_s");
      records.push_back(j);
    }
    return records;
  };
  const std::vector<nlohmann::json> expected = without_times(read_all(whole_log));
  const std::vector<nlohmann::json> got = without_times(read_all(log));
  ASSERT_EQ(expected.size(), 3u);  // 2 generations, the post-evaluation
  ASSERT_EQ(got.size(), 4u);
  const auto k = static_cast<std::size_t>(done);
  for (std::size_t i = 0; i < 4; ++i) {
    const nlohmann::json want =
        i < k    ? expected[i]
        : i == k ? nlohmann::json({{"generations_done", done}, {"interrupted", true}})
                 : expected[i - 1];
    EXPECT_EQ(got[i], want) << i;
  }
  for (const std::string& p : {whole_out, whole_log, out, log, err_path, mission})
    std::remove(p.c_str());
}

// 7000 design runs, 1000 runs of the random baseline, 60 assessments, on the aggregation
// mission cut to 100 s (a robot crosses the arena in about 16 s), 2.5 times faster than the
// mission's 250 s: about 100 CPU seconds, about a minute on 2 quiet cores.
TEST(EvostickCliSlow, Budget7000BeatsBestOfRandom) {
  const std::string mission = short_mission(100.0);
  const std::string evolved = temp_path("evolved-7000.txt");
  const CliResult design = run_cli({"evostick", "design", "--mission", mission, "--budget", "7000",
                                    "--seed", "1", "--out", evolved});
  ASSERT_EQ(design.status, 0) << design.err;
  EXPECT_NE(design.err.find("5 generations x 100 genomes x 10 seeds + post-evaluation of 100 "
                            "genomes x 20 seeds (7000 runs)"),
            std::string::npos)
      << design.err;

  // The best of 100 random genomes U(-5, 5), each evaluated on 10 seeds.
  const sim::Mission m = sim::load_mission(mission);
  const sim::Model model = sim::reference_model();
  sim::Rng rng(2024, 7);
  std::vector<evostick::Genome> genomes(100);
  for (evostick::Genome& g : genomes) g = evostick::random_genome(rng);
  std::vector<double> scores(genomes.size() * 10);
  const int threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  base::parallel_for(scores.size(), threads, [&](std::size_t t) {
    scores[t] = sim::run(m, model, evostick::perceptron_factory(genomes[t / 10]),
                         static_cast<std::uint32_t>(t % 10 + 1))
                    .score;
  });
  std::size_t best = 0;
  double best_mean = -1.0;
  for (std::size_t i = 0; i < genomes.size(); ++i) {
    const double mi =
        std::accumulate(scores.begin() + static_cast<std::ptrdiff_t>(10 * i),
                        scores.begin() + static_cast<std::ptrdiff_t>(10 * i + 10), 0.0) /
        10.0;
    if (mi > best_mean) {
      best_mean = mi;
      best = i;
    }
  }
  const std::string random = genome_file("random-best.txt", genomes[best]);

  // Both on the same 30 fresh seeds, through the command line.
  auto assess = [&](const std::string& genome) {
    const CliResult r = run_cli({"evostick", "run", "--quiet", "--mission", mission, "--genome",
                                 genome, "--seed", "2147483648", "--runs", "30"});
    EXPECT_EQ(r.status, 0) << r.err;
    const std::vector<double> v = numbers_of(r.out);
    EXPECT_EQ(v.size(), 30u);
    return v.empty() ? 0.0 : mean(v);
  };
  const double evolved_mean = assess(evolved), random_mean = assess(random);
  std::printf(
      "evolved (budget 7000, seed 1): %.4f; best of 100 random genomes: %.4f (%.4f on "
      "its 10 seeds)\n",
      evolved_mean, random_mean, best_mean);
  EXPECT_GT(evolved_mean, random_mean);
  for (const std::string& p : {evolved, random, mission}) std::remove(p.c_str());
}

}  // namespace
}  // namespace automode::runner
