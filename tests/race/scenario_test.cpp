// irace 3.5 scenario files, command-line overrides and instance lists (docs/race.md, "Scenario
// files").
#include "race/scenario.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include "race/error.hpp"
#include "tests/support/temp_dir.hpp"

namespace automode::race {
namespace {

namespace fs = std::filesystem;

// The running test's own fresh folder (tests/support/temp_dir.hpp), removed when it ends.
fs::path temp_dir() { return testing::test_dir().path(); }

std::string write(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream(path) << text;
  return path.string();
}

std::string error_of(const std::string& text) {
  try {
    parse_scenario(text, "/s/scenario.txt");
  } catch (const RaceError& e) {
    return e.what();
  }
  return "no error";
}

// The message of the RaceError that `call` throws ("no error" if none).
template <typename Call>
std::string message_of(Call call) {
  try {
    call();
  } catch (const RaceError& e) {
    return e.what();
  }
  return "no error";
}

TEST(Scenario, DefaultsAreIrace35) {
  const Scenario s = parse_scenario("", "/s/scenario.txt");
  EXPECT_EQ(s.max_experiments, 0);
  EXPECT_EQ(s.max_time, 0);
  EXPECT_EQ(s.parallel, 0);
  EXPECT_EQ(s.exec_dir, "./");
  EXPECT_EQ(s.train_instances_dir, "./Instances");
  EXPECT_EQ(s.train_instances_file, "");
  EXPECT_EQ(s.target_runner, "./target-runner");
  EXPECT_EQ(s.target_runner_retries, 0);
  EXPECT_FALSE(s.seed);
  EXPECT_FALSE(s.deterministic);
  EXPECT_EQ(s.first_test, 5);
  EXPECT_EQ(s.each_test, 1);
  EXPECT_EQ(s.mu, 5);
  EXPECT_EQ(s.nb_iterations, 0);
  EXPECT_EQ(s.nb_experiments_per_iteration, 0);
  EXPECT_EQ(s.min_nb_survival, 0);
  EXPECT_EQ(s.nb_configurations, 0);
  EXPECT_EQ(s.confidence, 0.95);
  EXPECT_EQ(s.test_type, "");
  EXPECT_TRUE(s.elitist);
  EXPECT_EQ(s.elitist_new_instances, 1);
  EXPECT_EQ(s.elitist_limit, 2);
  EXPECT_TRUE(s.soft_restart);
  EXPECT_FALSE(s.soft_restart_threshold);
  EXPECT_DOUBLE_EQ(s.effective_soft_restart_threshold(), 1e-4);
  EXPECT_EQ(s.digits, 4);
  EXPECT_TRUE(s.sample_instances);
  EXPECT_EQ(s.bound_max, 0);
  EXPECT_EQ(s.parameter_file, "./parameters.txt");
  EXPECT_EQ(s.log_file, "./irace.Rdata");
  EXPECT_EQ(s.recovery_file, "");
  EXPECT_EQ(s.postselection, 0.0);
  EXPECT_EQ(s.test_nb_elites, 1);
  EXPECT_FALSE(s.test_iteration_elites);
  EXPECT_TRUE(s.extras.empty());
}

TEST(Scenario, ReadsAssignmentsCommentsAndDotVariables) {
  const fs::path dir = temp_dir();
  const std::string path = write(dir / "tuning" / "scenario.txt", R"(## AutoMoDe scenario
parameterFile = "../grammar/vanilla.txt"   # relative to this file
targetRunner <- "./target-runner"
trainInstancesDir = ""
trainInstancesFile = "instances # not a comment.txt"
execDir = "."
logFile = "logs/irace.Rdata"
.budget = 1000
maxExperiments = .budget * 2
parallel = 2; seed = 123
deterministic = TRUE
elitist = 0
firstTest = 6 ; eachTest = 2
confidence = 0.99
softRestartThreshold = 1e-3
testType = "t-test"
.automode_mode = "frace"
.automode_evaluator = 'builtin'
seed = NA
)");
  const Scenario s = read_scenario(path);
  const std::string base = (dir / "tuning").string();
  EXPECT_EQ(s.scenario_file, path);
  EXPECT_EQ(s.parameter_file, (dir / "grammar" / "vanilla.txt").string());
  EXPECT_EQ(s.target_runner, base + "/target-runner");
  EXPECT_EQ(s.train_instances_dir, "");
  EXPECT_EQ(s.train_instances_file, base + "/instances # not a comment.txt");
  EXPECT_EQ(s.exec_dir, base);
  EXPECT_EQ(s.log_file, "logs/irace.Rdata");  // relative to execDir, resolved by validate()
  EXPECT_EQ(s.max_experiments, 2000);
  EXPECT_EQ(s.parallel, 2);
  EXPECT_FALSE(s.seed);  // the last assignment wins
  EXPECT_TRUE(s.deterministic);
  EXPECT_FALSE(s.elitist);
  EXPECT_EQ(s.first_test, 6);
  EXPECT_EQ(s.each_test, 2);
  EXPECT_EQ(s.confidence, 0.99);
  EXPECT_EQ(*s.soft_restart_threshold, 1e-3);
  EXPECT_EQ(s.test_type, "t-test");
  EXPECT_EQ(s.extras.at(".automode_mode"), "frace");
  EXPECT_EQ(s.extras.at(".automode_evaluator"), "builtin");
  EXPECT_EQ(s.extras.at(".budget"), "1000");
  EXPECT_TRUE(s.set_options.count("maxExperiments"));
  EXPECT_FALSE(s.set_options.count("mu"));

  Scenario v = s;
  v.validate();
  EXPECT_EQ(v.log_file, base + "/logs/irace.Rdata");
}

// `.automode_timeout` (and `.automode_heartbeat`) in seconds: a dot-prefixed variable, which
// irace 3.5 ignores (it rejects unknown names without the dot).
TEST(Scenario, TimeoutVariableTable) {
  struct Case {
    const char* line;
    std::optional<double> seconds;  // expected when there is no error
    std::string error;              // a part of the expected error, else ""
  };
  const std::vector<Case> cases = {
      {"", std::nullopt, ""},
      {".automode_timeout = 30", 30.0, ""},
      {".automode_timeout = 0.5", 0.5, ""},
      {".automode_timeout <- 2 * 60", 120.0, ""},
      {".automode_timeout = \"45\"", 45.0, ""},
      {".automode_timeout = 0", 0.0, ""},
      {".automode_timeout = -1", std::nullopt,
       "/s/scenario.txt: .automode_timeout must be a number of seconds >= 0, not \"-1\""},
      {".automode_timeout = \"soon\"", std::nullopt, "not \"soon\""},
      {".automode_timeout = NA", std::nullopt, "not \"NA\""},
      {".automode_timeout = TRUE", std::nullopt, "not \"TRUE\""},
      {".automode_timeout = 1e999", std::nullopt, "not \"Inf\""},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.line);
    const Scenario s =
        parse_scenario(std::string("maxExperiments = 10\n") + c.line + "\n", "/s/scenario.txt");
    try {
      EXPECT_EQ(extra_seconds(s, ".automode_timeout"), c.seconds);
      EXPECT_TRUE(c.error.empty()) << "accepted; expected: " << c.error;
    } catch (const RaceError& e) {
      EXPECT_FALSE(c.error.empty()) << e.what();
      EXPECT_NE(std::string(e.what()).find(c.error), std::string::npos) << e.what();
    }
  }
  // Without the dot it is an unknown option, as it would be for irace.
  EXPECT_EQ(error_of("automode_timeout = 30\n"),
            "/s/scenario.txt:1: unknown scenario option 'automode_timeout'");
  EXPECT_EQ(extra_seconds(parse_scenario(".automode_heartbeat = 5\n", "s"), ".automode_heartbeat"),
            5.0);
  // A misspelt variable of ours would silently fall back to the default: refused by name.
  EXPECT_EQ(error_of("maxExperiments = 10\n.automode_evaluater = \"builtin\"\n"),
            "/s/scenario.txt:2: unknown automode variable '.automode_evaluater' (known: "
            ".automode_mode, .automode_evaluator, .automode_timeout, .automode_heartbeat)");
  // Other dotted names are the user's own R variables, ignored as irace does.
  EXPECT_EQ(parse_scenario(".automode = 1\n.my_budget = 2\n", "s").extras.size(), 2u);
}

TEST(Scenario, BadFilesNameLineAndProblem) {
  EXPECT_EQ(error_of("maxExperiments = 10\nparametersFile = \"p.txt\"\n"),
            "/s/scenario.txt:2: unknown scenario option 'parametersFile'");
  EXPECT_EQ(error_of("maxExperiments = \"many\"\n"),
            "/s/scenario.txt:1: maxExperiments must be a number, not \"many\"");
  EXPECT_EQ(error_of("firstTest = 5.5\n"),
            "/s/scenario.txt:1: firstTest must be an integer, not 5.5");
  EXPECT_EQ(error_of("elitist = 2\n"), "/s/scenario.txt:1: elitist must be 0 or 1, not 2");
  EXPECT_EQ(error_of("parameterFile = 3\n"),
            "/s/scenario.txt:1: parameterFile must be a string in quotes, not 3");
  EXPECT_EQ(error_of("maxExperiments == 3\n"),
            "/s/scenario.txt:1: expected an assignment 'name = value', not: maxExperiments == 3");
  EXPECT_EQ(error_of("mu =\n"), "/s/scenario.txt:1: missing value after 'mu ='");
  EXPECT_EQ(error_of("mu = 2 *\n"),
            "/s/scenario.txt:1: syntax error in expression '2 *' at position 4: unexpected end "
            "of expression");
  EXPECT_EQ(error_of("mu = x + 1\n"), "/s/scenario.txt:1: object 'x' not found");
  EXPECT_EQ(error_of("targetRunnerData = \"x\"\n"),
            "/s/scenario.txt:1: 'targetRunnerData' is an R object that only R irace can use; "
            "automode cannot read it from a scenario file");
  EXPECT_EQ(error_of("mu = c(1, 2)\n"), "/s/scenario.txt:1: mu needs a single value, not 1 2");
  EXPECT_EQ(message_of([] { read_scenario("/nonexistent/scenario.txt"); }),
            "/nonexistent/scenario.txt: cannot open the scenario file (no such file)");
}

TEST(Scenario, CommandLineOverrides) {
  Scenario s = parse_scenario("maxExperiments = 100\n", "/s/scenario.txt");
  apply_overrides(s, {"--max-experiments",
                      "2000",
                      "--parallel",
                      "2",
                      "--seed",
                      "1",
                      "--first-test",
                      "10",
                      "--confidence=0.9",
                      "--iterations",
                      "1",
                      "--min-survival",
                      "1",
                      "--num-configurations",
                      "300",
                      "--elitist",
                      "0",
                      "--elitist-limit",
                      "0",
                      "--deterministic",
                      "1",
                      "--digits",
                      "3",
                      "--test-type",
                      "F-test",
                      "--soft-restart",
                      "0",
                      "--mu",
                      "7",
                      "--each-test",
                      "2",
                      "--target-runner-retries",
                      "3",
                      "-p",
                      "params.txt",
                      "--train-instances-dir",
                      "",
                      "--train-instances-file",
                      "/i/list.txt",
                      "--exec-dir",
                      "/tmp",
                      "--target-runner",
                      "/bin/runner",
                      "--log-file",
                      "out.Rdata",
                      "--max-time",
                      "0"});
  EXPECT_EQ(s.max_experiments, 2000);
  EXPECT_EQ(s.parallel, 2);
  EXPECT_EQ(*s.seed, 1);
  EXPECT_EQ(s.first_test, 10);
  EXPECT_EQ(s.confidence, 0.9);
  EXPECT_EQ(s.nb_iterations, 1);
  EXPECT_EQ(s.min_nb_survival, 1);
  EXPECT_EQ(s.nb_configurations, 300);
  EXPECT_FALSE(s.elitist);
  EXPECT_EQ(s.elitist_limit, 0);
  EXPECT_TRUE(s.deterministic);
  EXPECT_EQ(s.digits, 3);
  EXPECT_EQ(s.test_type, "F-test");
  EXPECT_FALSE(s.soft_restart);
  EXPECT_EQ(s.mu, 7);
  EXPECT_EQ(s.each_test, 2);
  EXPECT_EQ(s.target_runner_retries, 3);
  EXPECT_EQ(s.parameter_file, (fs::current_path() / "params.txt").string());
  EXPECT_EQ(s.train_instances_dir, "");
  EXPECT_EQ(s.train_instances_file, "/i/list.txt");
  EXPECT_EQ(s.exec_dir, "/tmp");
  EXPECT_EQ(s.target_runner, "/bin/runner");
  EXPECT_EQ(s.log_file, "out.Rdata");
  s.validate();
  EXPECT_EQ(s.log_file, "/tmp/out.Rdata");

  try {
    apply_override(s, "--max-experiment", "10");
    FAIL();
  } catch (const RaceError& e) {
    EXPECT_TRUE(std::string(e.what()).starts_with("unknown option --max-experiment (irace"));
  }
  try {
    apply_override(s, "--parallel", "two");
    FAIL();
  } catch (const RaceError& e) {
    EXPECT_EQ(std::string(e.what()),
              "command line --parallel two: parallel must be a number, not \"two\"");
  }
  EXPECT_EQ(message_of([&] { apply_overrides(s, {"--mu"}); }), "command line --mu: missing value");
  EXPECT_EQ(message_of([&] {
              apply_overrides(s, {"--bogus=1"});
            }).rfind("unknown option --bogus (irace scenario options: ", 0),
            0u);
  apply_override(s, "--seed", "NA");
  EXPECT_FALSE(s.seed);
  apply_override(s, "--elitist", "TRUE");
  EXPECT_TRUE(s.elitist);
  EXPECT_GE(scenario_flags().size(), 50u);
}

std::string validate_error(const std::string& text) {
  Scenario s = parse_scenario("execDir = \"/tmp\"\n" + text, "/s/scenario.txt");
  try {
    s.validate();
  } catch (const RaceError& e) {
    return e.what();
  }
  return "no error";
}

TEST(Scenario, ValidateChecksValuesTogether) {
  EXPECT_EQ(validate_error("maxExperiments = 100\n"), "no error");
  EXPECT_EQ(validate_error(""),
            "/s/scenario.txt: exactly one of maxExperiments (0) and maxTime (0) must be > 0");
  EXPECT_EQ(validate_error("maxExperiments = 100\nmaxTime = 10\n"),
            "/s/scenario.txt: exactly one of maxExperiments (100) and maxTime (10) must be > 0");
  EXPECT_EQ(validate_error("maxExperiments = 100\nfirstTest = 5; eachTest = 2\n"),
            "/s/scenario.txt: firstTest (5) must be a multiple of eachTest (2)");
  EXPECT_EQ(validate_error("maxExperiments = 100\nfirstTest = 1\n"),
            "/s/scenario.txt: firstTest must be > 1, not 1");
  EXPECT_EQ(validate_error("maxExperiments = 100\ndigits = 16\n"),
            "/s/scenario.txt: digits must be in 1..15, not 16");
  EXPECT_EQ(validate_error("maxExperiments = 100\nconfidence = 1\n"),
            "/s/scenario.txt: confidence must be in (0, 1), not 1");
  EXPECT_EQ(validate_error("maxExperiments = 100\nparallel = -1\n"),
            "/s/scenario.txt: parallel must be >= 0, not -1");
  EXPECT_EQ(validate_error("maxExperiments = 100\ntestType = \"wilcox\"\n"),
            "/s/scenario.txt: testType 'wilcox' is not one of F-test, t-test, t-test-bonferroni, "
            "t-test-holm");
  EXPECT_EQ(validate_error("maxExperiments = 100\ncapping = 1\n"),
            "/s/scenario.txt: capping needs elitist = 1 and boundMax > 0");
  EXPECT_EQ(validate_error("maxExperiments = 100\nboundDigits = 16\n"),
            "/s/scenario.txt: boundDigits (16) must be between 0 and 15");
  EXPECT_EQ(validate_error("maxExperiments = 100\nboundDigits = -1\n"),
            "/s/scenario.txt: boundDigits (-1) must be between 0 and 15");
  EXPECT_EQ(validate_error("maxExperiments = 100\nexecDir = \"/nonexistent-dir\"\n"),
            "/s/scenario.txt: execDir '/nonexistent-dir' is not an existing directory");
  // A value of the command line is named with the file, since either may hold the culprit;
  // a flag given twice is named with its last value.
  Scenario s = parse_scenario("execDir = \"/tmp\"\nmaxExperiments = 100\n", "/s/scenario.txt");
  apply_overrides(s, {"--parallel", "2", "--max-experiments", "50", "--max-experiments=-1"});
  EXPECT_EQ(
      message_of([&] { s.validate(); }),
      "/s/scenario.txt with the command line's --max-experiments -1 --parallel 2: exactly one "
      "of maxExperiments (-1) and maxTime (0) must be > 0");
  Scenario bare;
  apply_override(bare, "--first-test", "0");
  EXPECT_EQ(message_of([&] { bare.validate(); }).find("the command line's --first-test 0: "), 0u);
}

TEST(Instances, FromFileWithCommentsAndDirectoryPrefix) {
  const fs::path dir = temp_dir();
  const std::string file = write(dir / "instances.txt",
                                 "# missions\n"
                                 "   aggregation.toml   # leading spaces go\n"
                                 "\n"
                                 "foraging.toml --time 120\n"
                                 "   \n");
  EXPECT_EQ(load_instances("/m", file),
            (std::vector<std::string>{"/m/aggregation.toml   ", "/m/foraging.toml --time 120"}));
  EXPECT_EQ(load_instances("", file),
            (std::vector<std::string>{"aggregation.toml   ", "foraging.toml --time 120"}));
  const std::string empty = write(dir / "empty.txt", "# nothing\n\n");
  EXPECT_EQ(message_of([&] { load_instances("", empty); }),
            empty + ": no instances in the instances file");
  const std::string missing = (dir / "missing.txt").string();
  EXPECT_EQ(message_of([&] { load_instances("", missing); }),
            missing + ": cannot open the list of instances (no such file)");
}

TEST(Instances, FromDirectoryRecursiveSorted) {
  const fs::path dir = temp_dir();
  write(dir / "b.txt", "");
  write(dir / "a" / "z.txt", "");
  write(dir / "a" / "c.txt", "");
  write(dir / "B.txt", "");
  const std::string d = dir.string();
  EXPECT_EQ(load_instances(d, ""),
            (std::vector<std::string>{d + "/B.txt", d + "/a/c.txt", d + "/a/z.txt", d + "/b.txt"}));
  fs::create_directories(dir / "empty");
  EXPECT_EQ(message_of([&] { load_instances((dir / "empty").string(), ""); }),
            "instances directory '" + (dir / "empty").string() + "' has no files");
  EXPECT_EQ(message_of([&] { load_instances((dir / "none").string(), ""); }),
            "instances directory '" + (dir / "none").string() + "' does not exist");
  EXPECT_EQ(message_of([] { load_instances("", ""); }),
            "no instances: set trainInstancesDir or trainInstancesFile");

  Scenario s;
  s.train_instances_dir = d + "/a";
  EXPECT_EQ(train_instances(s).size(), 2u);
  EXPECT_TRUE(test_instances(s).empty());
  s.test_instances_dir = d;
  EXPECT_EQ(test_instances(s).size(), 4u);
}

// R's constructs in scenario files (if / else if / else blocks, one-line if-else, NULL,
// file.path, paste, paste0, NA): each case of tests/data/race/scenario-r/cases.tsv gives the
// value irace 3.5's readScenario gives (r-values.tsv, written by make.R there).
std::vector<std::vector<std::string>> tsv_rows(const std::string& file) {
  std::ifstream in(std::string(AUTOMODE_SOURCE_DIR) + "/tests/data/race/scenario-r/" + file);
  std::vector<std::vector<std::string>> rows;
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::size_t start = 0, tab;
    while ((tab = line.find('\t', start)) != std::string::npos) {
      f.push_back(line.substr(start, tab - start));
      start = tab + 1;
    }
    f.push_back(line.substr(start));
    rows.push_back(f);
  }
  return rows;
}

// The option's value as the R table writes it ("NULL" where irace leaves it unset, i.e. ours
// is the default).
std::string option_text(const Scenario& s, const std::string& option) {
  const Scenario defaults;
  auto path = [](const std::string& p, const std::string& d) { return p == d ? "NULL" : p; };
  if (option == "maxExperiments") return std::to_string(s.max_experiments);
  if (option == "seed") return s.seed ? std::to_string(*s.seed) : "NA";
  if (option == "digits") return std::to_string(s.digits);
  if (option == "forbiddenFile") return path(s.forbidden_file, defaults.forbidden_file);
  if (option == "trainInstancesFile")
    return path(s.train_instances_file, defaults.train_instances_file);
  if (option == "targetRunner") return s.target_runner;
  if (option == "execDir") return s.exec_dir;
  return "(option not in the test's list: " + option + ")";
}

TEST(Scenario, RConstructsGiveIracesValues) {
  const auto cases = tsv_rows("cases.tsv");
  const auto r = tsv_rows("r-values.tsv");
  ASSERT_EQ(cases.size(), r.size());
  ASSERT_GE(cases.size(), 12u);
  for (std::size_t k = 0; k < cases.size(); ++k) {
    ASSERT_EQ(cases[k].size(), 3u);
    ASSERT_EQ(r[k].size(), 3u);
    ASSERT_EQ(cases[k][0], r[k][0]);
    std::string text;  // "\\n" in the table is a newline
    for (std::size_t i = 0; i < cases[k][2].size(); ++i) {
      if (cases[k][2].compare(i, 2, "\\n") == 0) {
        text.push_back('\n');
        ++i;
      } else {
        text.push_back(cases[k][2][i]);
      }
    }
    const fs::path dir = temp_dir() / cases[k][0];
    fs::create_directories(dir);
    const Scenario s = parse_scenario(text, (dir / "scenario.txt").string());
    std::string value = option_text(s, cases[k][1]);
    if (value.rfind(dir.string(), 0) == 0) value = "DIR" + value.substr(dir.string().size());
    EXPECT_EQ(value, r[k][2]) << cases[k][0];
  }
}

TEST(Scenario, MalformedIfIsAOneLineError) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"if (NA) seed = 1\n",
       "s.txt:1: the condition of 'if (NA)' must be one TRUE or FALSE, "
       "not NA"},
      {"if (TRUE) {\nseed = 1\n", "s.txt:3: missing '}' at the end of the file"},
      {"}\n", "s.txt:1: '}' without an open 'if (...) {'"},
      {"if (TRUE)\nseed = 2\n",
       "s.txt:1: write 'if (COND) name = value [else name = value]' "
       "on one line, or end the line with '{'"},
      {"if TRUE seed = 2\n", "s.txt:1: expected '(' after 'if', not: TRUE seed = 2"},
      {"if (TRUE {\n", "s.txt:1: unbalanced parentheses in: if (TRUE {"},
      {"if (TRUE) {\n} otherwise {\n}\n", "s.txt:2: expected 'else' or nothing after '}'"},
      {"if (c(TRUE, FALSE)) seed = 1\n",
       "s.txt:1: the condition of 'if (c(TRUE, FALSE))' must be one TRUE or FALSE, not TRUE FALSE"},
  };
  for (const auto& [text, error] : cases) {
    try {
      parse_scenario(text, "s.txt");
      ADD_FAILURE() << "accepted: " << text;
    } catch (const RaceError& e) {
      EXPECT_EQ(std::string(e.what()).rfind(error, 0), 0u) << e.what();
    }
  }
}

}  // namespace
}  // namespace automode::race
