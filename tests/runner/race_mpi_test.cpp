// `automode race --evaluator mpi` under mpirun (docs/mpi.md): the same stdout and elites as
// threads, every worker rank evaluating, a killed job resumed from its journal, a failing
// worker's error. Open MPI runs over TCP on the loopback interface only (no other address may
// be used on the test machines), as root with its root-allow variables set only here. In a
// build without MPI (-DAUTOMODE_MPI=OFF) only the refusal is tested.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "tests/support/cli.hpp"

namespace automode::testing {
namespace {

const std::string kScenario =
    std::string(AUTOMODE_SOURCE_DIR) + "/irace_scenarios/vanilla-aggregation/scenario.txt";
const std::string kSynthetic = std::string(AUTOMODE_SOURCE_DIR) + "/tests/data/race/synthetic";

#ifdef AUTOMODE_TEST_HAVE_MPI

const std::vector<std::pair<std::string, std::string>> kMpiEnv = {
    {"OMPI_ALLOW_RUN_AS_ROOT", "1"}, {"OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1"}};

std::vector<std::string> mpirun_args(int np, const std::vector<std::string>& args) {
  std::vector<std::string> all = {"--oversubscribe",
                                  "-np",
                                  std::to_string(np),
                                  "--mca",
                                  "pml",
                                  "ob1",
                                  "--mca",
                                  "btl",
                                  "tcp,self",
                                  "--mca",
                                  "btl_tcp_if_include",
                                  "lo",
                                  "--mca",
                                  "oob_tcp_if_include",
                                  "lo",
                                  AUTOMODE_BINARY};
  all.insert(all.end(), args.begin(), args.end());
  return all;
}

CliResult run_mpi(int np, const std::vector<std::string>& args) {
  RunOptions options;
  options.cwd = fresh_cwd();
  options.env = kMpiEnv;
  return run_program(AUTOMODE_MPIEXEC, mpirun_args(np, args), options);
}

// The frace race on aggregation of tests/runner/race_cli_test.cpp, irace's algorithm.
std::vector<std::string> aggregation_race(int seed, const std::string& summary,
                                          const std::vector<std::string>& extra) {
  std::vector<std::string> args = {
      "race",   "--scenario",         kScenario,   "--mode", "irace", "--max-experiments", "300",
      "--seed", std::to_string(seed), "--summary", summary};
  args.insert(args.end(), extra.begin(), extra.end());
  return args;
}

nlohmann::json read_json(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in, nullptr, false);
}

// Every rank >= 1 evaluated experiments, and the counts add up to the race's experiments.
void expect_every_worker_evaluated(const nlohmann::json& summary, int np) {
  ASSERT_TRUE(summary.contains("mpi")) << summary.dump();
  const auto& per_rank = summary["mpi"]["experiments_per_rank"];
  ASSERT_EQ(per_rank.size(), static_cast<std::size_t>(np)) << summary.dump();
  std::uint64_t total = 0;
  for (int r = 0; r < np; ++r) {
    if (r >= 1) {
      EXPECT_GT(per_rank[r].get<std::uint64_t>(), 0u) << "rank " << r;
    }
    total += per_rank[r].get<std::uint64_t>();
  }
  EXPECT_EQ(total, summary["experiments"].get<std::uint64_t>()) << summary.dump();
}

TEST(RaceMpi, SameOutputAndElitesAsThreadsOnEveryRankCount) {
  const TempDir dir("mpi");
  for (int seed : {1, 2}) {
    const std::string threads_summary = dir.file(fmt::format("threads-{}.json", seed));
    const CliResult threads = run_cli(aggregation_race(seed, threads_summary, {"--parallel", "2"}));
    ASSERT_EQ(threads.status, 0) << threads.err;
    ASSERT_NE(threads.out.find("# Best configurations"), std::string::npos) << threads.out;
    const nlohmann::json expected = read_json(threads_summary);
    // -np 3 for both seeds; -np 1 (rank 0 alone) and -np 2 for the first.
    for (int np : seed == 1 ? std::vector<int>{3, 1, 2} : std::vector<int>{3}) {
      SCOPED_TRACE(fmt::format("seed {}, -np {}", seed, np));
      const std::string summary = dir.file(fmt::format("mpi-{}-{}.json", seed, np));
      const CliResult mpi = run_mpi(np, aggregation_race(seed, summary, {"--evaluator", "mpi"}));
      ASSERT_EQ(mpi.status, 0) << mpi.err;
      EXPECT_EQ(mpi.out, threads.out);
      const nlohmann::json got = read_json(summary);
      EXPECT_EQ(got["elites"], expected["elites"]);
      EXPECT_EQ(got["experiments"], expected["experiments"]);
      expect_every_worker_evaluated(got, np);
      EXPECT_NE(mpi.err.find(fmt::format("# MPI: {} ranks;", np)), std::string::npos) << mpi.err;
    }
  }
}

// The process evaluator on the workers (irace's target-runners spread by MPI): the synthetic
// awk target of tests/data/race/synthetic, asked for in each of the three ways.
TEST(RaceMpi, WorkersCallTheTargetRunnerWithMpiProcess) {
  const TempDir dir("mpi-process");
  const std::vector<std::string> race = {
      "race",   "--scenario", kSynthetic + "/scenario.txt", "--max-experiments", "400",
      "--seed", "3"};
  std::vector<std::string> threads_args = race;
  threads_args.insert(threads_args.end(),
                      {"--parallel", "2", "--summary", dir.file("threads.json")});
  const CliResult threads = run_cli(threads_args);
  ASSERT_EQ(threads.status, 0) << threads.err;
  for (const std::vector<std::string>& how :
       {std::vector<std::string>{"--evaluator", "mpi-process"},
        std::vector<std::string>{"--evaluator", "mpi", "--mpi-target-runner"},
        std::vector<std::string>{"--mpi", "1"}}) {  // irace's option: the process evaluator
    SCOPED_TRACE(how.back());
    std::vector<std::string> args = race;
    args.insert(args.end(), how.begin(), how.end());
    args.insert(args.end(), {"--summary", dir.file("mpi.json")});
    const CliResult mpi = run_mpi(3, args);
    ASSERT_EQ(mpi.status, 0) << mpi.err;
    EXPECT_EQ(mpi.out, threads.out);
    const nlohmann::json got = read_json(dir.file("mpi.json"));
    EXPECT_EQ(got["elites"], read_json(dir.file("threads.json"))["elites"]);
    expect_every_worker_evaluated(got, 3);
  }
}

// The session of a process: its fourth field after the command in /proc/PID/stat.
pid_t session_of(pid_t pid) {
  std::ifstream in(fmt::format("/proc/{}/stat", pid));
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::size_t close = text.rfind(')');
  if (close == std::string::npos) return -1;
  std::istringstream rest(text.substr(close + 2));
  std::string state;
  long ppid = 0, pgrp = 0, session = 0;
  rest >> state >> ppid >> pgrp >> session;
  return static_cast<pid_t>(session);
}

// The live processes of session `sid` (mpirun, its ranks and what they started).
std::vector<pid_t> processes_of_session(pid_t sid) {
  std::vector<pid_t> pids;
  for (const auto& entry : std::filesystem::directory_iterator("/proc")) {
    const std::string name = entry.path().filename();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    const pid_t pid = static_cast<pid_t>(std::stol(name));
    std::ifstream status(fmt::format("/proc/{}/stat", pid));
    std::string text((std::istreambuf_iterator<char>(status)), std::istreambuf_iterator<char>());
    const std::size_t close = text.rfind(')');
    if (close == std::string::npos || text.substr(close + 2, 1) == "Z") continue;
    if (session_of(pid) == sid) pids.push_back(pid);
  }
  return pids;
}

std::size_t experiment_lines(const std::string& path) {
  std::ifstream in(path);
  std::size_t n = 0;
  for (std::string line; std::getline(in, line);)
    n += line.find("\"type\":\"experiment\"") != std::string::npos;
  return n;
}

TEST(RaceMpi, KilledJobResumesFromItsJournalToTheUninterruptedResult) {
  const TempDir dir("mpi-kill");
  const CliResult whole = run_cli(aggregation_race(4, dir.file("whole.json"), {"--parallel", "2"}));
  ASSERT_EQ(whole.status, 0) << whole.err;

  const std::string journal = dir.file("journal.jsonl");
  const std::vector<std::string> args = mpirun_args(
      3,
      aggregation_race(4, dir.file("killed.json"), {"--evaluator", "mpi", "--journal", journal}));
  const std::string cwd = fresh_cwd();
  const pid_t pid = fork();
  if (pid == 0) {
    setsid();  // a session of its own: mpirun, its ranks and nothing else
    if (chdir(cwd.c_str()) != 0) _exit(127);
    if (!std::freopen("/dev/null", "w", stdout) || !std::freopen("/dev/null", "w", stderr))
      _exit(127);
    for (const auto& [name, value] : kMpiEnv) setenv(name.c_str(), value.c_str(), 1);
    exec_program(AUTOMODE_MPIEXEC, args);
  }
  ASSERT_GT(pid, 0);
  // Killed once 60 experiments are journaled (of the 300), whole process group at once.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(5);
  while (experiment_lines(journal) < 60 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  const std::size_t before_kill = experiment_lines(journal);
  kill(-pid, SIGKILL);
  int wstatus = 0;
  waitpid(pid, &wstatus, 0);
  ASSERT_GE(before_kill, 60u) << "the race did not journal 60 experiments in 5 minutes";
  // Every rank gone (anything the group kill missed is killed too) before the resume starts.
  for (int tries = 0; tries < 500; ++tries) {
    const std::vector<pid_t> left = processes_of_session(pid);
    if (left.empty()) break;
    for (pid_t p : left) kill(p, SIGKILL);
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_TRUE(processes_of_session(pid).empty());
  const std::size_t journaled = experiment_lines(journal);
  ASSERT_LT(journaled, 300u) << "the race ended before it was killed";

  const CliResult resumed = run_mpi(
      3,
      aggregation_race(4, dir.file("resumed.json"), {"--evaluator", "mpi", "--resume", journal}));
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  EXPECT_EQ(resumed.out, whole.out);
  const nlohmann::json got = read_json(dir.file("resumed.json"));
  EXPECT_EQ(got["elites"], read_json(dir.file("whole.json"))["elites"]);
  // Every journaled experiment answered (a configuration sampled twice is answered twice), the
  // rest run.
  const auto from_journal = got["from_journal"].get<std::size_t>();
  const auto run = got["run"].get<std::size_t>();
  EXPECT_GE(from_journal, journaled) << got.dump();
  EXPECT_GT(run, 0u) << got.dump();
  EXPECT_EQ(from_journal + run, got["experiments"].get<std::size_t>()) << got.dump();
  // The ranks ran what the journal did not hold.
  std::size_t evaluated = 0;
  for (const auto& n : got["mpi"]["experiments_per_rank"]) evaluated += n.get<std::size_t>();
  EXPECT_EQ(evaluated, run);
  EXPECT_NE(resumed.err.find("answered from the journal"), std::string::npos) << resumed.err;
}

TEST(RaceMpi, AWorkerWhoseTargetRunnerFailsIsRetriedThenEndsTheRaceWithItsError) {
  const TempDir dir("mpi-fail");
  // Rank 2's calls fail; the others' succeed.
  const std::string runner = dir.file("target-runner");
  {
    std::ofstream out(runner);
    out << "#!/bin/sh\n"
           "if [ \"$OMPI_COMM_WORLD_RANK\" = 2 ]; then echo \"no licence on this node\" >&2; "
           "exit 3; fi\n"
           "exec "
        << kSynthetic << "/target-runner \"$@\"\n";
  }
  chmod(runner.c_str(), 0755);
  const std::string journal = dir.file("journal.jsonl");
  const CliResult r =
      run_mpi(3, {"race", "--scenario", kSynthetic + "/scenario.txt", "--max-experiments", "400",
                  "--seed", "3", "--evaluator", "mpi-process", "--target-runner", runner,
                  "--target-runner-retries", "1", "--journal", journal});
  EXPECT_NE(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("no licence on this node"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("(on MPI rank 2)"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("retry 1 of 1"), std::string::npos) << r.err;
  // The journal is whole: every line is a record, the last ends with a newline.
  std::ifstream in(journal);
  std::string line;
  std::size_t lines = 0;
  while (std::getline(in, line)) {
    ++lines;
    EXPECT_FALSE(nlohmann::json::parse(line, nullptr, false).is_discarded()) << line;
  }
  EXPECT_GE(lines, 1u);
  const std::string text = read_all(journal);
  ASSERT_FALSE(text.empty());
  EXPECT_EQ(text.back(), '\n');
}

// A worker whose own set-up fails tells rank 0 in its answer to a chunk; one that is sent no
// chunk (here rank 3: --check's two runs go to ranks 1 and 2) says it itself, once. When rank
// 0's set-up fails too (every rank's the same way), only rank 0 prints it.
TEST(RaceMpi, AWorkerWhoseSetUpFailsSaysSoEvenWithoutAChunk) {
  const std::string scenario =
      std::string(AUTOMODE_SOURCE_DIR) + "/tests/data/race/short-aggregation/scenario.txt";
  const std::vector<std::string> check = {"race",        "--scenario", scenario,
                                          "--evaluator", "mpi",        "--check"};
  std::vector<std::string> args = mpirun_args(3, check);
  args.insert(args.end(),
              {":", "-np", "1", "env", "AUTOMODE_DATA_DIR=/nonexistent", AUTOMODE_BINARY});
  args.insert(args.end(), check.begin(), check.end());
  RunOptions options;
  options.cwd = fresh_cwd();
  options.env = kMpiEnv;
  const CliResult one = run_program(AUTOMODE_MPIEXEC, args, options);
  EXPECT_NE(one.status, 0) << one.err;
  EXPECT_NE(one.out.find("# Check successful."), std::string::npos) << one.out;
  const std::string said =
      "automode: /nonexistent/sim/models/reference.toml: cannot open file (no such file) (on MPI "
      "rank 3, which was sent no experiment)\n";
  ASSERT_NE(one.err.find(said), std::string::npos) << one.err;
  EXPECT_EQ(one.err.find(said), one.err.rfind(said)) << one.err;

  options.env.emplace_back("AUTOMODE_DATA_DIR", "/nonexistent");
  const CliResult all = run_program(AUTOMODE_MPIEXEC, mpirun_args(3, check), options);
  EXPECT_NE(all.status, 0) << all.err;
  const std::string error = "/nonexistent/sim/models/reference.toml: cannot open file";
  ASSERT_NE(all.err.find(error), std::string::npos) << all.err;
  EXPECT_EQ(all.err.find(error), all.err.rfind(error)) << all.err;
  EXPECT_EQ(all.err.find("which was sent no experiment"), std::string::npos) << all.err;
  // The same for an EvoStick design whose mission no rank can read.
  const CliResult design = run_program(
      AUTOMODE_MPIEXEC,
      mpirun_args(3, {"evostick", "design", "--mission", "/nonexistent/m.toml", "--evaluator",
                      "mpi", "--budget", "1100", "--seed", "1", "--out", "genome.txt"}),
      options);
  EXPECT_NE(design.status, 0) << design.err;
  const std::string missing = "/nonexistent/m.toml: cannot open file";
  ASSERT_NE(design.err.find(missing), std::string::npos) << design.err;
  EXPECT_EQ(design.err.find(missing), design.err.rfind(missing)) << design.err;
}

// The aggregation mission at a tenth of its length, written into `dir`.
std::string short_aggregation(const TempDir& dir) {
  std::string text =
      read_all(std::string(AUTOMODE_SOURCE_DIR) + "/irace_scenarios/missions/aggregation.toml");
  const std::string key = "duration = 250.0";
  const std::size_t at = text.find(key);
  EXPECT_NE(at, std::string::npos);
  text.replace(at, key.size(), "duration = 25.0");
  const std::string path = dir.file("aggregation-25s.toml");
  std::ofstream(path) << text;
  return path;
}

// EvoStick's generations spread over the ranks: the genome threads give, byte for byte.
TEST(EvostickMpi, DesignGivesTheGenomeOfThreads) {
  const TempDir dir("mpi-evostick");
  const std::string mission = short_aggregation(dir);
  const auto design = [&](const std::string& out) {
    return std::vector<std::string>{"evostick", "design", "--mission", mission, "--budget",
                                    "1100",     "--seed", "9",         "--out", out};
  };
  std::vector<std::string> threads_args = design(dir.file("threads.txt"));
  threads_args.insert(threads_args.end(), {"--parallel", "2"});
  const CliResult threads = run_cli(threads_args);
  ASSERT_EQ(threads.status, 0) << threads.err;
  std::vector<std::string> mpi_args = design(dir.file("mpi.txt"));
  mpi_args.insert(mpi_args.end(), {"--evaluator", "mpi"});
  const CliResult mpi = run_mpi(3, mpi_args);
  ASSERT_EQ(mpi.status, 0) << mpi.err;
  const std::string genome = read_all(dir.file("threads.txt"));
  ASSERT_FALSE(genome.empty());
  EXPECT_EQ(read_all(dir.file("mpi.txt")), genome);
  EXPECT_FALSE(std::filesystem::exists(dir.file("mpi.txt.checkpoint.json")));
  // "# MPI: 3 ranks; runs evaluated by rank 0, 1, ...: A B C", B and C > 0, A + B + C = 1100.
  const std::string key = "# MPI: 3 ranks; runs evaluated by rank 0, 1, ...:";
  const std::size_t at = mpi.err.find(key);
  ASSERT_NE(at, std::string::npos) << mpi.err;
  std::istringstream counts(mpi.err.substr(at + key.size()));
  long a = 0, b = 0, c = 0;
  counts >> a >> b >> c;
  EXPECT_GT(b, 0) << mpi.err;
  EXPECT_GT(c, 0) << mpi.err;
  EXPECT_EQ(a + b + c, 1100) << mpi.err;
  EXPECT_NE(mpi.err.find("on each of 3 MPI ranks"), std::string::npos) << mpi.err;
}

TEST(RaceMpi, OutsideMpirunAndWithATargetEvaluatorMpiIsRefused) {
  EXPECT_TRUE(is_one_line_error(
      run_cli({"race", "--scenario", kScenario, "--evaluator", "mpi"}),
      "race: --evaluator mpi: this process was not started by mpirun: run `mpirun -np N "
      "automode race ...`"));
  EXPECT_TRUE(is_one_line_error(
      run_cli({"evostick", "design", "--mission",
               std::string(AUTOMODE_SOURCE_DIR) + "/irace_scenarios/missions/aggregation.toml",
               "--budget", "1100", "--seed", "1", "--out", "/dev/null", "--evaluator", "mpi"}),
      "evostick design: --evaluator mpi: this process was not started by mpirun: run `mpirun "
      "-np N automode evostick design ...`"));
  // Under mpirun: the error is automode's first line (mpirun adds its own note after it).
  const CliResult r = run_mpi(1, {"race", "--scenario", kSynthetic + "/scenario.txt", "--evaluator",
                                  "mpi-process", "--target-evaluator", "/bin/true"});
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(r.err.substr(0, r.err.find('\n')),
            "automode: race: --evaluator mpi-process: a targetEvaluator scores a whole race step "
            "at once, which MPI would split over ranks: run it with --parallel N (threads), or "
            "remove targetEvaluator");
}

#else

TEST(EvostickMpi, ThisBuildSaysItHasNoMpi) {
  const CliResult r =
      run_cli({"evostick", "design", "--mission",
               std::string(AUTOMODE_SOURCE_DIR) + "/irace_scenarios/missions/aggregation.toml",
               "--budget", "1100", "--seed", "1", "--out", "/dev/null", "--evaluator", "mpi"});
  EXPECT_TRUE(is_one_line_error(r,
                                "evostick design: --evaluator mpi: this build of automode has "
                                "no MPI"));
}

TEST(RaceMpi, ThisBuildSaysItHasNoMpi) {
  for (const std::vector<std::string>& how :
       {std::vector<std::string>{"--evaluator", "mpi"},
        std::vector<std::string>{"--evaluator", "mpi-process"},
        std::vector<std::string>{"--mpi", "1"}}) {
    std::vector<std::string> args = {"race", "--scenario", kScenario};
    args.insert(args.end(), how.begin(), how.end());
    const std::string why = how[0] == "--mpi" ? "mpi = 1" : "--evaluator " + how[1];
    EXPECT_TRUE(is_one_line_error(run_cli(args),
                                  "race: " + why +
                                      ": this build of automode has no MPI (configure it where "
                                      "MPI is installed: scripts/setup installs openmpi-bin and "
                                      "libopenmpi-dev)"));
  }
}

#endif

TEST(RaceMpi, MpiTargetRunnerWithoutMpiIsRefused) {
  EXPECT_TRUE(is_one_line_error(
      run_cli({"race", "--scenario", kScenario, "--mpi-target-runner"}),
      "race: --mpi-target-runner has the MPI workers run the target-runner: give it with "
      "--evaluator mpi"));
}

}  // namespace
}  // namespace automode::testing
