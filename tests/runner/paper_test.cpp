// The paper-reproduction scripts: scripts/analyze-paper on a small fixed CSV gives the
// Hodges–Lehmann estimates and intervals computed by hand, and scripts/reproduce-paper
// --quick runs the whole protocol end to end (designs, assessments, CSV, figures, report).
// Both need R: they fail if Rscript is missing (always with CI=true); AUTOMODE_SKIP_R=1
// skips them explicitly.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "tests/support/cli.hpp"
#include "tests/support/fake_automode.hpp"
#include "tests/support/text.hpp"

namespace automode::testing {
namespace {

namespace fs = std::filesystem;

const char* const kRscript = "/usr/bin/Rscript";
const std::string kSource = AUTOMODE_SOURCE_DIR;

// gap.csv rows by "method/model" for one task and arm.
std::map<std::string, std::vector<std::string>> gap_rows(const std::string& dir) {
  std::map<std::string, std::vector<std::string>> rows;
  const auto lines = lines_of(read_all(dir + "/gap.csv"));
  for (std::size_t i = 1; i < lines.size(); ++i) {
    auto f = csv_fields(lines[i]);
    if (f.size() >= 12) rows[f[0] + "/" + f[3]] = f;
  }
  return rows;
}

TEST(PaperAnalysis, ReproducesHandComputedHodgesLehmannIntervals) {
  AUTOMODE_REQUIRE_TOOL(kRscript, "Rscript");
  const TempDir out_dir("analyze");
  const std::string out = out_dir.path();
  const CliResult r = run_program(kSource + "/scripts/analyze-paper",
                                  {"--csv", kSource + "/tests/data/paper/small.csv", "--out", out});
  ASSERT_EQ(r.status, 0) << r.err;
  auto rows = gap_rows(out);
  ASSERT_TRUE(rows.count("vanilla/pr1-noise")) << read_all(out + "/gap.csv");
  ASSERT_TRUE(rows.count("evostick/pr1-noise")) << read_all(out + "/gap.csv");
  // By hand, from tests/data/paper/small.csv: the 8 paired differences sim − pr1-noise of
  // vanilla are 0.05 −0.02 0.09 −0.01 0.13 −0.04 0.06 0.17 (distinct |d|, so R's exact
  // method applies). The estimate is the median of the 36 Walsh averages (d_i + d_j)/2,
  // i <= j: 0.055. The 95 % interval is [W_(k), W_(37−k)] of the sorted averages with k = 4
  // (the 0.025-quantile of the signed-rank statistic for n = 8 is 4: P(V <= 3) = 5/256):
  // [W_(4), W_(33)] = [−0.02, 0.13]. EvoStick's differences 0.40 0.41 0.27 0.72 0.23 0.66
  // 0.29 0.68 give 0.47 and [0.27, 0.68].
  const auto& v = rows["vanilla/pr1-noise"];
  EXPECT_EQ(v[4], "8");
  EXPECT_NEAR(std::stod(v[7]), 0.055, 1e-9);
  EXPECT_NEAR(std::stod(v[8]), -0.02, 1e-9);
  EXPECT_NEAR(std::stod(v[9]), 0.13, 1e-9);
  EXPECT_NEAR(std::stod(v[10]), 0.95, 1e-12);
  // Two-sided exact signed-rank p-value: the negative differences have ranks 1, 2, 3, so
  // V = 30 of 36; P(V >= 30) = P(V <= 6) = 14/256, doubled.
  EXPECT_NEAR(std::stod(v[11]), 28.0 / 256.0, 1e-12);
  const auto& e = rows["evostick/pr1-noise"];
  EXPECT_NEAR(std::stod(e[7]), 0.47, 1e-9);
  EXPECT_NEAR(std::stod(e[8]), 0.27, 1e-9);
  EXPECT_NEAR(std::stod(e[9]), 0.68, 1e-9);
  // All 8 differences positive: V = 36, p = 2/256.
  EXPECT_NEAR(std::stod(e[11]), 2.0 / 256.0, 1e-12);

  EXPECT_TRUE(is_png(out + "/fig-aggregation-10000.png"));
  const std::string report = read_all(out + "/REPORT.md");
  EXPECT_NE(report.find("![aggregation, budget 10000](fig-aggregation-10000.png)"), std::string::npos);
  EXPECT_NE(report.find("EvoStick loses performance from simulation to pr1-noise (the paper: CI above 0): **held** — estimate 0.470, CI [0.270, 0.680]"),
            std::string::npos)
      << report;
  EXPECT_NE(report.find("AutoMoDe-Vanilla loses little from simulation to pr1-noise (the paper: its CI contains 0): **held**"),
            std::string::npos)
      << report;
  // Simulation medians 0.625 vs 0.775 differ at p 0.045: the "similar in simulation"
  // finding is reported as not holding.
  EXPECT_NE(report.find("perform similarly in simulation (the paper: by visual inspection): **did not hold**"),
            std::string::npos)
      << report;
}

// With 3 designs R cannot reach a 90 % interval nor a rank-sum p below 0.05 reliably: the
// report gives the numbers but judges no finding, and says why.
TEST(PaperAnalysis, FewDesignsAreNotJudged) {
  AUTOMODE_REQUIRE_TOOL(kRscript, "Rscript");
  const TempDir out_dir("analyze-few");
  const std::string out = out_dir.path();
  {
    const auto lines = lines_of(read_all(kSource + "/tests/data/paper/small.csv"));
    std::ofstream f(out + "/few.csv");
    f << lines[0] << "\n";
    for (std::size_t i = 1; i < lines.size(); ++i) {
      const auto design = csv_fields(lines[i])[4];
      if (design == "1" || design == "2" || design == "3") f << lines[i] << "\n";
    }
  }
  const CliResult r = run_program(kSource + "/scripts/analyze-paper", {"--csv", out + "/few.csv"});
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string report = read_all(out + "/REPORT.md");
  EXPECT_EQ(report.find("**held**"), std::string::npos) << report;
  EXPECT_EQ(report.find("**did not hold**"), std::string::npos) << report;
  EXPECT_NE(report.find("EvoStick loses performance from simulation to pr1-noise (the paper: CI above 0): "
                        "could not be tested (3 designs, interval level "),
            std::string::npos)
      << report;
  EXPECT_NE(report.find("beats EvoStick on pr1-noise (the paper: significantly, at every budget): "
                        "could not be tested (3 and 3 designs, fewer than 5 a side)"),
            std::string::npos)
      << report;
  const auto rows = gap_rows(out);
  ASSERT_TRUE(rows.count("vanilla/pr1-noise"));
  EXPECT_EQ(rows.at("vanilla/pr1-noise")[4], "3");
}

// Designs that all differ by the same amount (integer foraging scores make it common): R gives
// no interval, but every Walsh average is that amount, so the estimate and the interval are
// that point and the finding is judged.
TEST(PaperAnalysis, ConstantGapIsAPointInterval) {
  AUTOMODE_REQUIRE_TOOL(kRscript, "Rscript");
  const TempDir dir_dir("analyze-constant");
  const std::string dir = dir_dir.path();
  {
    std::ofstream f(dir + "/constant.csv");
    f << "method,task,arm,budget,design,design_seed,model,seed,score,design_seconds,controller\n";
    for (int d = 1; d <= 6; ++d) {
      f << "vanilla,foraging,10000,10000," << d << "," << d << ",reference,1," << 40 + d << ",1,\"x\"\n";
      f << "vanilla,foraging,10000,10000," << d << "," << d << ",pr1-noise,2," << 40 + d << ",1,\"x\"\n";
      f << "evostick,foraging,10000,10000," << d << "," << d << ",reference,1," << 30 + d << ",1,\"g\"\n";
      f << "evostick,foraging,10000,10000," << d << "," << d << ",pr1-noise,2," << 27 + d << ",1,\"g\"\n";
    }
  }
  const CliResult r = run_program(kSource + "/scripts/analyze-paper", {"--csv", dir + "/constant.csv"});
  ASSERT_EQ(r.status, 0) << r.err;
  auto rows = gap_rows(dir);
  ASSERT_TRUE(rows.count("evostick/pr1-noise")) << read_all(dir + "/gap.csv");
  const auto& e = rows["evostick/pr1-noise"];
  EXPECT_EQ(e[4], "6");
  EXPECT_EQ(std::stod(e[7]), 3.0);
  EXPECT_EQ(std::stod(e[8]), 3.0);
  EXPECT_EQ(std::stod(e[9]), 3.0);
  EXPECT_EQ(std::stod(e[10]), 1.0);
  // Six equal positive differences tie in rank (all 3.5): V = 21, and R's normal
  // approximation with continuity and tie corrections gives z = (21 - 10.5 - 0.5) /
  // sqrt(91 / 4 - 210 / 48) = 2.3328, p = 2 (1 - Phi(z)) = 0.019656.
  EXPECT_NEAR(std::stod(e[11]), 0.019656, 1e-6);
  const auto& v = rows["vanilla/pr1-noise"];
  EXPECT_EQ(std::stod(v[7]), 0.0);
  EXPECT_EQ(std::stod(v[11]), 1.0);
  const std::string report = read_all(dir + "/REPORT.md");
  EXPECT_NE(report.find("EvoStick loses performance from simulation to pr1-noise (the paper: CI above 0): **held** — estimate 3.00, CI [3.00, 3.00]"),
            std::string::npos)
      << report;
  EXPECT_NE(report.find("AutoMoDe-Vanilla loses little from simulation to pr1-noise (the paper: its CI contains 0): **held** — estimate 0, CI [0, 0]"),
            std::string::npos)
      << report;
}

// tests/data/paper/level90.csv: 8 designs of the 10,000 run (vanilla, aggregation, reference
// and pr4-physics) whose ties make R lower the interval to a level it prints as 0.9 but
// stores as 0.8999999999999999: that is the 90 % the findings require, so it is judged.
TEST(PaperAnalysis, NinetyPercentIntervalIsJudged) {
  AUTOMODE_REQUIRE_TOOL(kRscript, "Rscript");
  const TempDir out_dir("analyze-level90");
  const std::string out = out_dir.path();
  const CliResult r = run_program(kSource + "/scripts/analyze-paper",
                                  {"--csv", kSource + "/tests/data/paper/level90.csv", "--out", out});
  ASSERT_EQ(r.status, 0) << r.err;
  auto rows = gap_rows(out);
  ASSERT_TRUE(rows.count("vanilla/pr4-physics")) << read_all(out + "/gap.csv");
  EXPECT_NEAR(std::stod(rows["vanilla/pr4-physics"][10]), 0.9, 1e-9);
  const std::string report = read_all(out + "/REPORT.md");
  EXPECT_NE(report.find("AutoMoDe-Vanilla loses little from simulation to pr4-physics (the paper: its CI contains 0): **held**"),
            std::string::npos)
      << report;
}

TEST(PaperAnalysis, BadCsvIsOneLineAndStatusOne) {
  AUTOMODE_REQUIRE_TOOL(kRscript, "Rscript");
  const TempDir dir_dir("analyze-bad");
  const std::string dir = dir_dir.path();
  {
    std::ofstream f(dir + "/bad.csv");
    f << "method,task,arm,budget,design,model,seed,score\nvanilla,aggregation,1,1,1,reference,1,0.5\n";
  }
  CliResult r = run_program(kSource + "/scripts/analyze-paper", {"--csv", dir + "/bad.csv"});
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(r.err, "analyze-paper: " + dir + "/bad.csv: missing column(s) design_seed, design_seconds, controller\n");
  r = run_program(kSource + "/scripts/analyze-paper", {"--csv", dir + "/none.csv"});
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(r.err, "analyze-paper: " + dir + "/none.csv: no such file\n");
  r = run_program(kSource + "/scripts/analyze-paper", {"--csv"});
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(r.err, "analyze-paper: option --csv needs a value\n");
  {
    const auto lines = lines_of(read_all(kSource + "/tests/data/paper/small.csv"));
    std::ofstream f(dir + "/text.csv");
    for (std::size_t i = 0; i < lines.size(); ++i) {
      std::string line = lines[i];
      if (i == 9) line.replace(line.find(",0."), 1, ",abc");  // the score of row 10 becomes text
      f << line << "\n";
    }
  }
  r = run_program(kSource + "/scripts/analyze-paper", {"--csv", dir + "/text.csv"});
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(r.err, "analyze-paper: " + dir + "/text.csv: a score is not a number (row 10)\n");
}

TEST(ReproducePaper, BadOptionsAreOneLineAndStatusOne) {
  const std::string script = kSource + "/scripts/reproduce-paper";
  const TempDir refused("paper-refused");  // --out of the refused chocolate plan
  struct Case {
    std::vector<std::string> args;
    std::string message;
  };
  const std::vector<Case> cases = {
      {{"--designs", "0"}, "reproduce-paper: --designs must be an integer in [1, 99], not '0'\n"},
      {{"--methods", "neat"}, "reproduce-paper: --methods: unknown method 'neat' (vanilla, evostick, chocolate)\n"},
      {{"--tasks", "flocking"}, "reproduce-paper: --tasks: no mission irace_scenarios/missions/flocking.toml\n"},
      {{"--models", "pr9"}, "reproduce-paper: --models: no model sim/models/pseudo-reality/pr9.toml\n"},
      {{"--budgets", "10k"}, "reproduce-paper: --budgets: '10k' is not a positive integer\n"},
      {{"--frobnicate"}, "reproduce-paper: unknown option --frobnicate (try --help)\n"},
      {{"--jobs"}, "reproduce-paper: option --jobs needs a value\n"},
      {{"--designs", "1", "--shard", "2/2", "--list"}, "reproduce-paper: nothing to run: the plan is empty (shard 2/2 of 1 designs)\n"},
      {{"--methods", ""}, "reproduce-paper: nothing to run: the plan is empty\n"},
      {{"--jobs", "1", "--frobnicate", "1"}, "reproduce-paper: unknown option --frobnicate (try --help)\n"},
      {{"--shard", "0/3"}, "reproduce-paper: --shard must be K/N with 1 <= K <= N, not '0/3'\n"},
      {{"--shard", "4/3"}, "reproduce-paper: --shard must be K/N with 1 <= K <= N, not '4/3'\n"},
      {{"--shard", "2"}, "reproduce-paper: --shard must be K/N with 1 <= K <= N, not '2'\n"},
      {{"--methods", "chocolate", "--budgets", "1000", "--bin", AUTOMODE_BINARY, "--out", refused.file("out")},
       "reproduce-paper: chocolate needs a budget of at least 1350 (irace's minimum for 133 parameters), not 1000\n"},
  };
  for (const Case& c : cases) {
    const CliResult r = run_program(script, c.args);
    EXPECT_EQ(r.status, 1) << ::testing::PrintToString(c.args);
    EXPECT_EQ(r.err, c.message) << ::testing::PrintToString(c.args);
  }
}

// --list prints the plan in run order (design by design), marking finished designs; the
// shards K/N of a plan are disjoint, keep its order and together make all of it. Nothing is
// written.
TEST(ReproducePaper, ListAndShardsPartitionThePlan) {
  const TempDir out_dir("paper-list");
  const std::string out = out_dir.path();
  const std::string script = kSource + "/scripts/reproduce-paper";
  const std::vector<std::string> base = {"--budgets", "10000", "--designs", "3", "--out", out, "--list"};
  fs::create_directories(out + "/designs/vanilla-foraging-10000-d02");
  std::ofstream(out + "/designs/vanilla-foraging-10000-d02/rows.csv") << "x\n";
  const CliResult all = run_program(script, base);
  ASSERT_EQ(all.status, 0) << all.err;
  const auto lines = lines_of(all.out);
  ASSERT_EQ(lines.size(), 12u) << all.out;
  EXPECT_EQ(lines[0], "vanilla-aggregation-10000-d01 to do");
  EXPECT_EQ(lines[1], "evostick-aggregation-10000-d01 to do");
  EXPECT_EQ(lines[2], "vanilla-foraging-10000-d01 to do");
  EXPECT_EQ(lines[6], "vanilla-foraging-10000-d02 done");
  EXPECT_EQ(lines[11], "evostick-foraging-10000-d03 to do");
  // A shard takes whole designs (every method and task of them): 1/2 designs 1 and 3, 2/2
  // design 2.
  std::vector<std::string> merged(lines.size());
  for (int k = 1; k <= 2; ++k) {
    auto args = base;
    args.insert(args.end(), {"--shard", std::to_string(k) + "/2"});
    const CliResult r = run_program(script, args);
    ASSERT_EQ(r.status, 0) << r.err;
    const auto part = lines_of(r.out);
    ASSERT_EQ(part.size(), k == 1 ? 8u : 4u) << r.out;
    for (std::size_t j = 0; j < part.size(); ++j) {
      const std::size_t design = k == 1 ? 2 * (j / 4) : 1;  // 0-based
      const std::size_t at = 4 * design + j % 4;
      EXPECT_TRUE(merged[at].empty());
      merged[at] = part[j];
    }
  }
  EXPECT_EQ(merged, lines);
  // An unfinished folder left by a stopped run is "started"; one whose lock a run holds is
  // "running".
  fs::create_directories(out + "/designs/evostick-aggregation-10000-d03.partial");
  EXPECT_EQ(lines_of(run_program(script, base).out)[9], "evostick-aggregation-10000-d03 started");
  fs::create_directories(out + "/.locks");
  const std::string lock_path = out + "/.locks/evostick-aggregation-10000-d03";
  {
    const int fd = ::open(lock_path.c_str(), O_WRONLY | O_CREAT, 0644);
    ASSERT_GE(fd, 0);
    ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);
    EXPECT_EQ(lines_of(run_program(script, base).out)[9], "evostick-aggregation-10000-d03 running");
    ::close(fd);
  }
  EXPECT_EQ(lines_of(run_program(script, base).out)[9], "evostick-aggregation-10000-d03 started");
  fs::remove_all(out + "/.locks");
  fs::remove_all(out + "/designs/evostick-aggregation-10000-d03.partial");
  // A folder that does not exist yet lists every design as to do.
  auto missing = base;
  missing[5] = out + "/not-yet";
  const CliResult none = run_program(script, missing);
  EXPECT_EQ(none.status, 0) << none.err;
  EXPECT_EQ(lines_of(none.out).size(), 12u);
  EXPECT_EQ(none.out.find("done"), std::string::npos);
  std::size_t entries = 0;
  for (const auto& e : fs::directory_iterator(out)) entries += e.path().filename() != "designs";
  EXPECT_EQ(entries, 0u) << "--list wrote into " << out;
}

// A shard runs its designs only and keeps its own bookkeeping: of vanilla's 2 quick
// aggregation designs, shard 2/2 runs design 2.
TEST(ReproducePaper, ShardRunsOnlyItsDesigns) {
  const TempDir out_dir("paper-shard");
  const std::string out = out_dir.path();
  // The shard's choice is the script's: a fake automode stands for the simulations.
  const CliResult r = run_program(
      kSource + "/scripts/reproduce-paper",
      {"--quick", "--designs", "2", "--methods", "vanilla", "--tasks", "aggregation", "--shard",
       "2/2", "--bin", write_fake_automode(out_dir.path()), "--out", out + "/run", "--jobs", "1"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("reproduce-paper: 1 designs (shard 2/2)"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("[1/1] vanilla-aggregation-quick-d02"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("all 1 designs of shard 2/2 done"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::exists(out + "/run/.plan.shard-2-of-2"));
  EXPECT_TRUE(fs::exists(out + "/run/designs/vanilla-aggregation-quick-d02"));
  EXPECT_FALSE(fs::exists(out + "/run/designs/vanilla-aggregation-quick-d01"));
  const auto lines = lines_of(read_all(out + "/run/results.csv"));
  ASSERT_EQ(lines.size(), 3u);
  for (std::size_t i = 1; i < lines.size(); ++i) EXPECT_EQ(csv_fields(lines[i])[4], "2") << lines[i];
}

// A failing assessment fails its design: nothing of it enters the CSV or the finished
// designs, the message names the design and the model, and a rerun retries it. The fake
// automode races to a fixed PFSM and fails its run on pr3-biases.
TEST(ReproducePaper, FailedAssessmentFailsTheDesign) {
  const TempDir out_dir("paper-fail");
  const std::string out = out_dir.path();
  const std::string fake = out + "/fake-automode";
  {
    std::ofstream f(fake);
    f << "#!/usr/bin/env bash\n"
         "case \"$1\" in\n"
         "  race) printf '# Best configurations as commandlines (first number is the configuration ID)\\n1  --nstates 1 --s0 0 --rwm0 50\\n' ;;\n"
         "  run) [[ \"$*\" == *pr3-biases* ]] && { echo 'automode: boom' >&2; exit 3; }; echo 0.5 ;;\n"
         "esac\n";
  }
  fs::permissions(fake, fs::perms::owner_all);
  const std::vector<std::string> args = {"--quick", "--designs", "1", "--methods", "vanilla", "--tasks", "aggregation",
                                         "--bin", fake, "--out", out + "/run", "--jobs", "1"};
  const CliResult r = run_program(kSource + "/scripts/reproduce-paper", args);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("reproduce-paper: vanilla-aggregation-quick-d01: the assessment on pr3-biases failed (see " + out +
                       "/run/designs/vanilla-aggregation-quick-d01.partial/assess-pr3-biases.log)"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("reproduce-paper: some designs failed"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out + "/run/designs/vanilla-aggregation-quick-d01"));
  EXPECT_EQ(read_all(out + "/run/results.csv"),
            "method,task,arm,budget,design,design_seed,model,seed,score,design_seconds,controller,run,"
            "fingerprint\n");
  EXPECT_EQ(read_all(out + "/run/designs/vanilla-aggregation-quick-d01.partial/assess-pr3-biases.log"), "automode: boom\n");
}

// The --quick protocol end to end: 2 methods x 2 tasks, each design assessed on the reference
// model and on pr3-biases; the figures and the report; a rerun skips every finished design and
// leaves the CSV unchanged.
TEST(ReproducePaperSlow, QuickRunEndToEnd) {
  AUTOMODE_REQUIRE_TOOL(kRscript, "Rscript");
  const TempDir out_dir("paper-quick");
  const std::string out = out_dir.path();
  const std::string script = kSource + "/scripts/reproduce-paper";
  // One design per method and task (the quick plan's default is 3): the same path end to end
  // in a third of the time (the 4 EvoStick designs took 612 of 686 s with 2 each). The report
  // of so few designs is checked by PaperAnalysis.FewDesignsAreNotJudged.
  const std::vector<std::string> args = {"--quick", "--designs", "1", "--bin", AUTOMODE_BINARY,
                                         "--out", out, "--jobs", "2", "--analyze"};
  CliResult r = run_program(script, args);
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string csv = read_all(out + "/results.csv");
  const auto lines = lines_of(csv);
  ASSERT_EQ(lines.size(), 9u) << csv;
  EXPECT_EQ(lines[0], "method,task,arm,budget,design,design_seed,model,seed,score,design_seconds,controller,run,"
                      "fingerprint");
  std::set<std::string> models, keys;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const auto f = csv_fields(lines[i]);
    ASSERT_EQ(f.size(), 13u) << lines[i];  // run 1 of --assess-runs 1, then the fingerprint
    EXPECT_EQ(f[11], "1") << lines[i];
    EXPECT_TRUE(f[0] == "vanilla" || f[0] == "evostick") << lines[i];
    EXPECT_TRUE(f[1] == "aggregation" || f[1] == "foraging") << lines[i];
    EXPECT_EQ(f[2], "quick");
    EXPECT_EQ(f[3], f[0] == "evostick" ? "1100" : "300") << lines[i];
    const unsigned long seed = std::stoul(f[7]);
    EXPECT_GE(seed, 2147483648ul) << lines[i];
    const double score = std::stod(f[8]);
    EXPECT_TRUE(std::isfinite(score) && score >= 0) << lines[i];
    if (f[0] == "vanilla") {
      EXPECT_EQ(f[10].rfind("--nstates ", 0), 0u) << lines[i];
    } else {
      EXPECT_TRUE(fs::exists(out + "/" + f[10])) << lines[i];
    }
    models.insert(f[6]);
    EXPECT_EQ(f[4], "1") << lines[i];
    keys.insert(f[0] + f[1] + f[4] + f[6]);
  }
  EXPECT_EQ(models, (std::set<std::string>{"reference", "pr3-biases"}));
  EXPECT_EQ(keys.size(), 8u);
  EXPECT_TRUE(is_png(out + "/fig-aggregation-quick.png"));
  EXPECT_TRUE(is_png(out + "/fig-foraging-quick.png"));
  const std::string report = read_all(out + "/REPORT.md");
  EXPECT_NE(report.find("## aggregation, budget quick"), std::string::npos) << report;
  EXPECT_NE(report.find("## foraging, budget quick"), std::string::npos) << report;

  // Resume: everything is done, so nothing runs again and the CSV is the same.
  r = run_program(script,
                  {"--quick", "--designs", "1", "--bin", AUTOMODE_BINARY, "--out", out, "--jobs", "2"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("4 designs"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("4 already done"), std::string::npos) << r.err;
  EXPECT_EQ(read_all(out + "/results.csv"), csv);
}

}  // namespace
}  // namespace automode::testing
