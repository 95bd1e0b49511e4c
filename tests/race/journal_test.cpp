// The race journal: append-only JSON lines, tolerant of a cut-short last line, strict about
// every other line (its checksum, its numbers), read only from a bounded regular file, and the
// evaluator that answers finished experiments from it (docs/journals.md).
#include "race/journal.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "race/error.hpp"
#include "tests/support/temp_dir.hpp"
#include "tests/support/text.hpp"

namespace automode::race {
namespace {

namespace fs = std::filesystem;
using testing::lines_of;

// The running test's own fresh folder (tests/support/temp_dir.hpp), removed when it ends.
fs::path temp_dir() { return testing::test_dir().path(); }

std::string read(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void write(const fs::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

// Counts its calls; cost = configuration ID + seed / 1000.
class CountingEvaluator final : public Evaluator {
 public:
  std::vector<Result> evaluate(const std::vector<Experiment>& batch) override {
    std::vector<Result> results;
    for (const auto& e : batch) {
      ++calls;
      results.push_back({e.configuration_id + e.seed / 1000.0, 0.5});
    }
    return results;
  }
  int calls = 0;
};

// Streams its results in reverse batch order.
class StreamingCounter final : public StreamingEvaluator {
 public:
  using StreamingEvaluator::evaluate;
  std::vector<Result> evaluate(const std::vector<Experiment>& batch,
                               const Listener& on_result) override {
    std::vector<Result> results(batch.size());
    for (std::size_t i = batch.size(); i-- > 0;) {
      ++calls;
      results[i] = {static_cast<double>(batch[i].configuration_id), std::nullopt};
      if (on_result) on_result(i, results[i]);
    }
    return results;
  }
  int calls = 0;
};

Experiment experiment(int id, int iid, std::uint32_t seed, std::string command_line) {
  Experiment e;
  e.configuration_id = id;
  e.instance_index = iid;
  e.instance = "/inst/" + std::to_string(iid) + " extra";
  e.seed = seed;
  e.command_line = std::move(command_line);
  return e;
}

JournalHeader header() {
  JournalHeader h;
  h.parameter_file = "/p/parameters.txt";
  h.parameter_hash = content_hash("a \"--a \" r (0, 1)\n");
  h.seed = 42;
  h.max_experiments = 300;
  h.mode = "irace";
  return h;
}

std::string error_of(const std::string& text) {
  try {
    parse_journal(text, "/j/journal.jsonl");
  } catch (const RaceError& e) {
    return e.what();
  }
  return "no error";
}

TEST(Journal, RoundTrip) {
  const fs::path path = temp_dir() / "journal.jsonl";
  const double inf = std::numeric_limits<double>::infinity();
  {
    JournalWriter writer(path.string(), JournalWriter::Mode::kCreate);
    writer.write(header());
    writer.write(JournalExperiment{
        3, "--x 0.5 --algo \"c\"", 2, "/inst/2 extra", 123, {0.1 + 0.2, 1.25}, 1, 4, 2.7});
    writer.write(JournalExperiment{
        4, "--x 1", 1, "i", 2147483647u, {inf, std::nullopt}, 1, 1, std::nullopt});
    writer.write(JournalExperiment{5, "", 1, "i", 1, {-inf, std::nullopt}, 2, 1, std::nullopt});
    writer.write(JournalIteration{1, {3, 7}, 120, {0.1 + 0.7, inf}});
  }
  const Journal j = read_journal(path.string());
  ASSERT_TRUE(j.header.has_value());
  EXPECT_EQ(*j.header, header());
  EXPECT_FALSE(j.truncated_tail);
  ASSERT_EQ(j.experiments.size(), 3u);
  const auto& e = j.experiments[0];
  EXPECT_EQ(e.configuration_id, 3);
  EXPECT_EQ(e.command_line, "--x 0.5 --algo \"c\"");
  EXPECT_EQ(e.instance_index, 2);
  EXPECT_EQ(e.instance, "/inst/2 extra");
  EXPECT_EQ(e.seed, 123u);
  EXPECT_EQ(e.result.cost, 0.1 + 0.2);  // exact: doubles round-trip
  EXPECT_EQ(e.result.time, 1.25);
  EXPECT_EQ(e.iteration, 1);
  EXPECT_EQ(e.step, 4);
  EXPECT_EQ(e.bound, 2.7);  // capping's bound, written only when there is one
  EXPECT_FALSE(j.experiments[1].bound.has_value());
  EXPECT_EQ(j.experiments[1].seed, 2147483647u);
  EXPECT_EQ(j.experiments[1].result.cost, inf);
  EXPECT_FALSE(j.experiments[1].result.time.has_value());
  EXPECT_EQ(j.experiments[2].result.cost, -inf);
  ASSERT_EQ(j.iterations.size(), 1u);
  EXPECT_EQ(j.iterations[0].elites, (std::vector<int>{3, 7}));
  EXPECT_EQ(j.iterations[0].experiments_used, 120);
  EXPECT_EQ(j.iterations[0].elite_means, (std::vector<double>{0.1 + 0.7, inf}));
  // One record per line, each ending in a newline.
  const std::string text = read(path);
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 5);
  EXPECT_EQ(text.back(), '\n');
}

TEST(Journal, CreateRefusesAnExistingFile) {
  const fs::path path = temp_dir() / "journal.jsonl";
  write(path, "");
  EXPECT_THROW(JournalWriter(path.string(), JournalWriter::Mode::kCreate), RaceError);
  EXPECT_NO_THROW(JournalWriter(path.string(), JournalWriter::Mode::kTruncate));
}

TEST(Journal, TruncatedLastLineIsTolerated) {
  const fs::path path = temp_dir() / "journal.jsonl";
  {
    JournalWriter writer(path.string(), JournalWriter::Mode::kCreate);
    writer.write(header());
    writer.write(JournalExperiment{1, "--x 1", 1, "i", 5, {2.0, std::nullopt}, 1, 1, std::nullopt});
    writer.write(JournalExperiment{2, "--x 2", 1, "i", 5, {3.0, std::nullopt}, 1, 1, std::nullopt});
  }
  // A kill in the middle of the last write.
  std::string text = read(path);
  text.resize(text.size() - 20);
  write(path, text);
  const Journal j = read_journal(path.string());
  EXPECT_TRUE(j.truncated_tail);
  ASSERT_EQ(j.experiments.size(), 1u);
  EXPECT_EQ(j.experiments[0].configuration_id, 1);

  // Appending drops the cut-short line so the file stays readable.
  {
    JournalWriter writer(path.string(), JournalWriter::Mode::kAppend);
    writer.write(JournalExperiment{2, "--x 2", 1, "i", 5, {3.0, std::nullopt}, 1, 1, std::nullopt});
  }
  const Journal again = read_journal(path.string());
  EXPECT_FALSE(again.truncated_tail);
  ASSERT_EQ(again.experiments.size(), 2u);
  EXPECT_EQ(again.experiments[1].result.cost, 3.0);
}

TEST(Journal, CompleteLastRecordWithoutNewlineIsKept) {
  const fs::path path = temp_dir() / "journal.jsonl";
  {
    JournalWriter writer(path.string(), JournalWriter::Mode::kCreate);
    writer.write(JournalIteration{1, {1}, 10, {0.5}});
  }
  std::string text = read(path);
  text.pop_back();
  write(path, text);
  EXPECT_EQ(read_journal(path.string()).iterations.size(), 1u);
  {
    JournalWriter writer(path.string(), JournalWriter::Mode::kAppend);
    writer.write(JournalIteration{2, {1}, 20, {0.5}});
  }
  EXPECT_EQ(read_journal(path.string()).iterations.size(), 2u);
}

TEST(Journal, MalformedLinesNameFileAndLine) {
  const std::string good =
      R"({"type":"iteration","iteration":1,"elites":[1],"experiments_used":10})";
  const std::string e1 = error_of(good + "\n{\"type\":\"iteration\",\n" + good + "\n");
  EXPECT_NE(e1.find("/j/journal.jsonl:2: malformed journal line (not JSON"), std::string::npos)
      << e1;
  // A cut-short line followed by a newline is not the end of a killed run.
  EXPECT_NE(error_of(good + "\n{\"type\":\"ite\n").find("journal.jsonl:2:"), std::string::npos);
  EXPECT_NE(error_of(good + "\n" + good + "\n[1,2]\n")
                .find("journal.jsonl:3: malformed "
                      "journal line: a record must be a "
                      "JSON object"),
            std::string::npos);
  EXPECT_NE(error_of("{\"type\":\"bogus\"}\n")
                .find(":1: malformed journal line: unknown record "
                      "type 'bogus'"),
            std::string::npos);
  const std::string missing =
      error_of(R"({"type":"experiment","configuration_id":1,"command_line":"","instance_index":1,)"
               R"("instance":"i","seed":1,"time":null,"iteration":1,"step":1})"
               "\n");
  EXPECT_NE(missing.find(":1: malformed journal line: missing field 'cost'"), std::string::npos)
      << missing;
  const std::string wrong_type = error_of(
      R"({"type":"experiment","configuration_id":"1","command_line":"","instance_index":1,)"
      R"("instance":"i","seed":1,"cost":1,"time":null,"iteration":1,"step":1})"
      "\n");
  EXPECT_NE(wrong_type.find("field 'configuration_id' must be an integer"), std::string::npos)
      << wrong_type;
  EXPECT_NE(error_of(good + "\n" +
                     R"({"type":"header","version":1,"parameter_file":"p",)"
                     R"("parameter_hash":"h","seed":null,"max_experiments":1,)"
                     R"("max_time":0,"mode":"irace"})"
                     "\n")
                .find(":2: malformed journal line: the header must be the first record"),
            std::string::npos);
  EXPECT_EQ(error_of(good + "\n\n" + good + "\n"), "no error");  // blank lines are skipped
}

TEST(Journal, HeaderMismatchIsExplained) {
  Journal journal;
  journal.header = header();
  EXPECT_NO_THROW(check_journal_header(header(), journal, "j.jsonl"));
  JournalHeader now = header();
  now.seed = 7;
  now.parameter_hash = content_hash("changed");
  now.mode = "frace";
  try {
    check_journal_header(now, journal, "j.jsonl");
    FAIL() << "accepted a journal of a different setup";
  } catch (const RaceError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("j.jsonl: cannot resume: the journal was written for a different "
                           "setup"),
              std::string::npos)
        << message;
    EXPECT_NE(message.find("seed 42 in the journal, 7 now"), std::string::npos) << message;
    EXPECT_NE(message.find("parameter file content"), std::string::npos) << message;
    EXPECT_NE(message.find("mode 'irace' in the journal, 'frace' now"), std::string::npos);
    EXPECT_EQ(message.find("maxExperiments"), std::string::npos) << message;
  }
  EXPECT_THROW(check_journal_header(header(), Journal{}, "j.jsonl"), RaceError);
}

TEST(Journal, HeaderOfAScenarioHashesTheParameterFile) {
  const fs::path dir = temp_dir();
  write(dir / "parameters.txt", "x \"--x \" r (0, 1)\n");
  Scenario scenario;
  scenario.parameter_file = (dir / "parameters.txt").string();
  scenario.seed = 3;
  scenario.max_experiments = 500;
  const JournalHeader h = journal_header(scenario, "irace");
  EXPECT_EQ(h.parameter_file, (dir / "parameters.txt").string());
  EXPECT_EQ(h.parameter_hash, content_hash("x \"--x \" r (0, 1)\n"));
  EXPECT_EQ(h.seed, 3);
  EXPECT_EQ(h.max_experiments, 500);
  EXPECT_EQ(h.mode, "irace");
  write(dir / "parameters.txt", "x \"--x \" r (0, 2)\n");
  EXPECT_NE(journal_header(scenario, "irace").parameter_hash, h.parameter_hash);
  scenario.parameter_file = (dir / "missing.txt").string();
  EXPECT_THROW(journal_header(scenario, "irace"), RaceError);
  EXPECT_EQ(content_hash(""), "fnv1a64:cbf29ce484222325");
}

TEST(Journal, IterationRecordsWithoutMeansStillRead) {
  // Journals written before the means were recorded.
  const std::string old =
      R"({"type":"iteration","iteration":1,"elites":[4,2],"experiments_used":10})";
  const Journal j = parse_journal(old + "\n", "old.jsonl");
  ASSERT_EQ(j.iterations.size(), 1u);
  EXPECT_EQ(j.iterations[0].elites, (std::vector<int>{4, 2}));
  EXPECT_TRUE(j.iterations[0].elite_means.empty());
  EXPECT_TRUE(check_journal_iteration(j, JournalIteration{1, {4, 2}, 10, {0.5, 0.7}}, "old"));
  const std::string bad = R"({"type":"iteration","iteration":1,"elites":[4],"elite_means":[true],)"
                          R"("experiments_used":10})";
  EXPECT_THROW(parse_journal(bad + "\n", "bad.jsonl"), RaceError);
}

TEST(Journal, ResumeChecksTheIterationRecords) {
  Journal journal;
  journal.iterations = {JournalIteration{1, {3, 7}, 100, {0.25, 0.5}},
                        JournalIteration{2, {7, 12}, 210, {0.375, 0.4}}};
  EXPECT_NO_THROW(check_journal_iterations(journal, "j.jsonl"));
  // Replayed iterations the journal holds: confirmed when they agree exactly.
  EXPECT_TRUE(
      check_journal_iteration(journal, JournalIteration{1, {3, 7}, 100, {0.25, 0.5}}, "j.jsonl"));
  EXPECT_TRUE(
      check_journal_iteration(journal, JournalIteration{2, {7, 12}, 210, {0.375, 0.4}}, "j.jsonl"));
  // The iteration that was interrupted: not in the journal, to be appended.
  EXPECT_FALSE(check_journal_iteration(journal, JournalIteration{3, {12}, 300, {0.3}}, "j.jsonl"));
  // A replay that differs (other elites, budget or means) is an error naming both records.
  for (const JournalIteration& other : {JournalIteration{2, {12, 7}, 210, {0.4, 0.375}},
                                        JournalIteration{2, {7, 12}, 211, {0.375, 0.4}},
                                        JournalIteration{2, {7, 12}, 210, {0.375, 0.41}}}) {
    try {
      check_journal_iteration(journal, other, "j.jsonl");
      FAIL() << "accepted a different iteration " << other.iteration;
    } catch (const RaceError& e) {
      const std::string message = e.what();
      EXPECT_NE(message.find("j.jsonl: the resumed run left the journal's path in iteration 2"),
                std::string::npos)
          << message;
      EXPECT_NE(message.find("elites [7 (mean 0.375), 12 (mean 0.4)] after 210 experiments"),
                std::string::npos)
          << message;
    }
  }
  // Records out of order, a budget that shrinks, or means that do not match the elites.
  const auto refusal = [](const Journal& j) -> std::string {
    try {
      check_journal_iterations(j, "j.jsonl");
    } catch (const RaceError& e) {
      return e.what();
    }
    return "no error";
  };
  // A gap is an iteration irace skipped (nbConfigurations); going back is not.
  Journal gap = journal;
  gap.iterations[1].iteration = 3;
  EXPECT_EQ(refusal(gap), "no error");
  Journal back = journal;
  back.iterations[1].iteration = 1;
  EXPECT_EQ(refusal(back),
            "j.jsonl: cannot resume: iteration record 2 is for iteration 1 (expected more than "
            "1)");
  Journal shrinking = journal;
  shrinking.iterations[1].experiments_used = 90;
  EXPECT_EQ(refusal(shrinking),
            "j.jsonl: cannot resume: iteration 2 used 90 experiments in all, fewer than the 100 "
            "before");
  Journal means = journal;
  means.iterations[0].elite_means = {0.25};
  EXPECT_EQ(refusal(means), "j.jsonl: cannot resume: iteration 1 has 2 elites but 1 means");
}

TEST(JournalEvaluator, SkipsFinishedExperiments) {
  const fs::path path = temp_dir() / "journal.jsonl";
  const std::vector<Experiment> batch{experiment(1, 1, 11, "--x 1"), experiment(2, 1, 11, "--x 2"),
                                      experiment(3, 1, 11, "--x 3")};
  std::vector<Result> first;
  {
    CountingEvaluator inner;
    JournalWriter writer(path.string(), JournalWriter::Mode::kCreate);
    writer.write(header());
    JournalEvaluator evaluator(inner, writer);
    evaluator.set_position(1, 1);
    first = evaluator.evaluate({batch[0], batch[1]});
    EXPECT_EQ(inner.calls, 2);
    // Asked again in the same run: answered from memory.
    evaluator.evaluate({batch[1]});
    EXPECT_EQ(inner.calls, 2);
  }
  // Resume: the journal answers 1 and 2, only 3 runs.
  const Journal journal = read_journal(path.string());
  ASSERT_EQ(journal.experiments.size(), 2u);
  EXPECT_EQ(journal.experiments[0].iteration, 1);
  EXPECT_EQ(journal.experiments[0].step, 1);
  CountingEvaluator inner;
  JournalWriter writer(path.string(), JournalWriter::Mode::kAppend);
  JournalEvaluator evaluator(inner, writer, journal.experiments);
  evaluator.set_position(1, 2);
  std::vector<std::size_t> reported;
  const auto results =
      evaluator.evaluate(batch, [&](std::size_t i, const Result&) { reported.push_back(i); });
  EXPECT_EQ(inner.calls, 1);
  EXPECT_EQ(evaluator.answered_from_journal(), 2u);
  EXPECT_EQ(evaluator.run(), 1u);
  ASSERT_EQ(results.size(), 3u);
  EXPECT_EQ(results[0].cost, first[0].cost);
  EXPECT_EQ(results[1].cost, first[1].cost);
  EXPECT_EQ(results[1].time, first[1].time);
  EXPECT_DOUBLE_EQ(results[2].cost, 3.011);
  EXPECT_EQ(reported.size(), 3u);
  // A different seed or instance is a different experiment; spacing of the command line is not.
  evaluator.evaluate({experiment(1, 1, 12, "--x 1"), experiment(1, 2, 11, "--x 1"),
                      experiment(9, 1, 11, " --x  1 ")});
  EXPECT_EQ(inner.calls, 3);
  const Journal after = read_journal(path.string());
  ASSERT_EQ(after.experiments.size(), 5u);
  EXPECT_EQ(after.experiments[2].configuration_id, 3);
  EXPECT_EQ(after.experiments[2].step, 2);
}

TEST(ExperimentTable, MirrorsEveryJournaledExperimentAsACsvRow) {
  const fs::path path = temp_dir() / "race.jsonl";
  const fs::path table_path = experiment_table_path(path.string());
  EXPECT_EQ(table_path, temp_dir() / "race.experiments.csv");
  {
    JournalWriter writer(path.string(), JournalWriter::Mode::kCreate);
    ExperimentTable table(table_path.string());
    writer.mirror_to(&table);
    writer.write(header());
    JournalExperiment e;
    e.configuration_id = 4;
    e.command_line = "--x 1";
    e.instance_index = 2;
    e.instance = "/inst/a,b \"c\"";
    e.seed = 77;
    e.result = {0.1 + 0.2, std::nullopt};
    e.iteration = 3;
    e.step = 5;
    writer.write(e);
    e.result = {-std::numeric_limits<double>::infinity(), 2.5};
    e.instance = "/inst/plain";
    writer.write(e);
    JournalIteration it;
    it.iteration = 1;
    it.elites = {4};
    writer.write(it);  // not an experiment: no row
  }
  EXPECT_EQ(read(table_path),
            "iteration,step,configuration,instance_index,instance,seed,cost,time\n"
            "3,5,4,2,\"/inst/a,b \"\"c\"\"\",77,0.30000000000000004,NA\n"
            "3,5,4,2,/inst/plain,77,-Inf,2.5\n");
  EXPECT_EQ(read_journal(path.string()).experiments.size(), 2u);
}

TEST(ExperimentTable, PathsAndRefusals) {
  EXPECT_EQ(experiment_table_path("out/race.jsonl"), "out/race.experiments.csv");
  EXPECT_EQ(experiment_table_path("out/race"), "out/race.experiments.csv");
  EXPECT_EQ(experiment_table_path("out.d/race"), "out.d/race.experiments.csv");
  EXPECT_EQ(experiment_table_path(".journal"), ".journal.experiments.csv");
  EXPECT_EQ(experiment_table_path("a/b.c.jsonl"), "a/b.c.experiments.csv");
  try {
    ExperimentTable table(temp_dir().string());
    ADD_FAILURE() << "a directory was accepted";
  } catch (const RaceError& e) {
    EXPECT_NE(std::string(e.what()).find("is a directory, not an experiments table"),
              std::string::npos)
        << e.what();
  }
}

TEST(JournalEvaluator, RecordsStreamedResultsAsTheyFinish) {
  const fs::path path = temp_dir() / "journal.jsonl";
  StreamingCounter inner;
  JournalWriter writer(path.string(), JournalWriter::Mode::kCreate);
  JournalEvaluator evaluator(inner, writer);
  std::vector<int> journal_sizes;
  const auto results = evaluator.evaluate(
      {experiment(1, 1, 1, "--x 1"), experiment(2, 1, 1, "--x 2")},
      [&](std::size_t, const Result&) {
        journal_sizes.push_back(static_cast<int>(read_journal(path.string()).experiments.size()));
      });
  // Each result is on disk before the listener hears of it.
  EXPECT_EQ(journal_sizes, (std::vector<int>{1, 2}));
  EXPECT_EQ(results[0].cost, 1.0);
  EXPECT_EQ(results[1].cost, 2.0);
  const Journal j = read_journal(path.string());
  ASSERT_EQ(j.experiments.size(), 2u);
  EXPECT_EQ(j.experiments[0].configuration_id, 2);  // completion order
  EXPECT_EQ(inner.calls, 2);
}

// ---------------------------------------------------------------------------------------------
// Checksums (issue 17, class 5): every line ends with "chain", a hash of the previous line's
// chain and this line, so an edited, removed or reordered line is refused, naming the line.

std::string text_of(const std::vector<std::string>& lines) {
  std::string text;
  for (const auto& line : lines) text += line + "\n";
  return text;
}

// Replaces the first `from` in `line` by `to` (the test fails if there is none).
std::string replaced(std::string line, const std::string& from, const std::string& to) {
  const std::size_t at = line.find(from);
  EXPECT_NE(at, std::string::npos) << from << " not in " << line;
  if (at != std::string::npos) line.replace(at, from.size(), to);
  return line;
}

// The line without its ,"chain":"..." field: what a journal written before checksums holds.
std::string unsealed(const std::string& line) {
  const std::size_t at = line.rfind(",\"chain\":\"");
  return at == std::string::npos ? line : line.substr(0, at) + "}";
}

// A journal of five lines: the header, three experiments (line 4 with cost 2.5, the last
// finished one of iteration 1), the record of iteration 1.
std::vector<std::string> sealed_journal() {
  const fs::path path = temp_dir() / "sealed.jsonl";
  {
    JournalWriter writer(path.string(), JournalWriter::Mode::kCreate);
    writer.write(header());
    writer.write(
        JournalExperiment{3, "--x 1", 1, "i1", 11, {1.5, std::nullopt}, 1, 1, std::nullopt});
    writer.write(
        JournalExperiment{4, "--x 2", 1, "i1", 11, {2.25, std::nullopt}, 1, 1, std::nullopt});
    writer.write(
        JournalExperiment{3, "--x 1", 2, "i2", 12, {2.5, std::nullopt}, 1, 2, std::nullopt});
    writer.write(JournalIteration{1, {3, 4}, 3, {2.0, 2.25}});
  }
  const std::vector<std::string> lines = lines_of(read(path));
  fs::remove(path);
  return lines;
}

TEST(JournalChecksums, EveryLineEndsWithItsChain) {
  const std::vector<std::string> lines = sealed_journal();
  ASSERT_EQ(lines.size(), 5u);
  for (const auto& line : lines) {
    // ,"chain":"<16 hex digits>"} closes every line.
    ASSERT_GE(line.size(), 28u);
    EXPECT_EQ(line.substr(line.size() - 28, 10), ",\"chain\":\"") << line;
    EXPECT_EQ(line.substr(line.size() - 18).find_first_not_of("0123456789abcdef"), 16u) << line;
  }
  // The documented definition (docs/journals.md): FNV-1a 64 of the previous line's digits
  // (16 zeros first) and the line without its chain field.
  std::string previous(16, '0');
  for (const auto& line : lines) {
    const std::string digits = line.substr(line.size() - 18, 16);
    EXPECT_EQ(content_hash(previous + unsealed(line)), "fnv1a64:" + digits) << line;
    previous = digits;
  }
  const Journal j = parse_journal(text_of(lines), "/j/journal.jsonl");
  EXPECT_TRUE(j.checksums);
  EXPECT_EQ(j.experiments.size(), 3u);
}

TEST(JournalChecksums, TamperedJournalsAreRefusedNamingTheLine) {
  using Lines = std::vector<std::string>;
  const struct Case {
    const char* name;
    std::function<Lines(Lines)> tamper;
    std::string expected;  // "" = accepted
  } cases[] = {
      // The issue's case: a cost changed after the last iteration record would resume to
      // another elite; here a cost of iteration 1 and one after its record.
      {"changed cost",
       [](Lines l) {
         l[3] = replaced(l[3], "\"cost\":2.5", "\"cost\":0.5");
         return l;
       },
       ":4: journal line does not match its checksum"},
      {"changed id",
       [](Lines l) {
         l[2] = replaced(l[2], "\"configuration_id\":4", "\"configuration_id\":5");
         return l;
       },
       ":3: journal line does not match its checksum"},
      {"changed elite",
       [](Lines l) {
         l[4] = replaced(l[4], "[3,4]", "[4,3]");
         return l;
       },
       ":5: journal line does not match its checksum"},
      {"changed header",
       [](Lines l) {
         l[0] = replaced(l[0], "\"seed\":42", "\"seed\":43");
         return l;
       },
       ":1: journal line does not match its checksum"},
      {"deleted line",
       [](Lines l) {
         l.erase(l.begin() + 2);
         return l;
       },
       ":3: journal line does not match its checksum"},
      {"deleted header",
       [](Lines l) {
         l.erase(l.begin());
         return l;
       },
       ":1: journal line does not match its checksum"},
      {"swapped lines",
       [](Lines l) {
         std::swap(l[1], l[2]);
         return l;
       },
       ":2: journal line does not match its checksum"},
      {"duplicated line",
       [](Lines l) {
         l.insert(l.begin() + 3, l[2]);
         return l;
       },
       ":4: journal line does not match its checksum"},
      {"checksum removed from one line",
       [](Lines l) {
         l[2] = unsealed(l[2]);
         return l;
       },
       ":3: journal line has no checksum (\"chain\"), but the journal's first line has one"},
      {"checksum not last",
       [](Lines l) {
         const std::string digits = l[1].substr(l[1].size() - 18, 16);
         l[1] = "{\"chain\":\"" + digits + "\"," + unsealed(l[1]).substr(1);
         return l;
       },
       ":2: malformed journal line: the checksum must be the last field"},
      {"checksum not hex",
       [](Lines l) {
         l[1][l[1].size() - 3] = 'G';
         return l;
       },
       ":2: malformed journal line: the checksum must be the last field"},
      // Still accepted: an intact journal, a last line cut short by a kill (the existing rule),
      // a journal written before checksums (read as such, see the next test).
      {"intact", [](Lines l) { return l; }, ""},
      {"cut-short last line",
       [](Lines l) {
         l.back().resize(l.back().size() - 9);
         return l;
       },
       ""},
      {"old format",
       [](Lines l) {
         for (auto& line : l) line = unsealed(line);
         return l;
       },
       ""},
  };
  const Lines lines = sealed_journal();
  for (const Case& c : cases) {
    std::string text = text_of(c.tamper(lines));
    if (std::string(c.name) == "cut-short last line") text.pop_back();  // no newline: cut short
    const std::string message = error_of(text);
    if (c.expected.empty()) {
      EXPECT_EQ(message, "no error") << c.name;
    } else {
      EXPECT_EQ(message.rfind("/j/journal.jsonl" + c.expected, 0), 0u) << c.name << ": " << message;
      EXPECT_EQ(message.find('\n'), std::string::npos) << c.name << ": " << message;
    }
  }
}

TEST(JournalChecksums, OldJournalsAreReadAndContinuedWithoutChecksums) {
  const fs::path path = temp_dir() / "old.jsonl";
  std::vector<std::string> lines = sealed_journal();
  for (auto& line : lines) line = unsealed(line);
  write(path, text_of(lines));
  const Journal old = read_journal(path.string());
  EXPECT_FALSE(old.checksums);
  EXPECT_EQ(old.experiments.size(), 3u);
  {
    JournalWriter writer(path.string(), JournalWriter::Mode::kAppend);
    EXPECT_FALSE(writer.checksums());
    writer.write(
        JournalExperiment{4, "--x 2", 2, "i2", 12, {3.0, std::nullopt}, 2, 1, std::nullopt});
  }
  const std::string text = read(path);
  EXPECT_EQ(text.find("\"chain\""), std::string::npos) << text;  // one format per file
  const Journal again = read_journal(path.string());
  EXPECT_FALSE(again.checksums);
  EXPECT_EQ(again.experiments.size(), 4u);
}

TEST(JournalChecksums, AppendingContinuesTheChain) {
  const fs::path path = temp_dir() / "journal.jsonl";
  std::vector<std::string> lines = sealed_journal();
  // Killed in the middle of a line: the resume drops it and the chain goes on from line 5.
  write(path, text_of(lines) + lines[3].substr(0, 30));
  {
    JournalWriter writer(path.string(), JournalWriter::Mode::kAppend);
    EXPECT_TRUE(writer.checksums());
    writer.write(
        JournalExperiment{4, "--x 2", 2, "i2", 12, {3.0, std::nullopt}, 2, 1, std::nullopt});
  }
  const Journal j = read_journal(path.string());
  EXPECT_TRUE(j.checksums);
  EXPECT_FALSE(j.truncated_tail);
  ASSERT_EQ(j.experiments.size(), 4u);
  EXPECT_EQ(j.experiments.back().result.cost, 3.0);
  // Appending to a journal whose last record lacks only its newline continues the chain too.
  std::string text = read(path);
  text.pop_back();
  write(path, text);
  {
    JournalWriter writer(path.string(), JournalWriter::Mode::kAppend);
    writer.write(JournalIteration{2, {4}, 5, {3.0}});
  }
  EXPECT_EQ(read_journal(path.string()).iterations.size(), 2u);
}

// ---------------------------------------------------------------------------------------------
// Numbers (issue 17, class 1 and 5): every integer within its type and meaning, no NaN cost;
// each a one-line error naming the file and the line. The lines have no checksums (an old
// journal) so that the decoding itself is what refuses them.

TEST(JournalNumbers, OutOfRangeIntegersAndNanCostsNameFileAndLine) {
  const std::string good =
      R"({"type":"iteration","iteration":1,"elites":[1],"experiments_used":10})";
  const auto experiment_with = [](const std::string& field, const std::string& value) {
    std::string line = R"({"type":"experiment","configuration_id":1,"command_line":"",)"
                       R"("instance_index":1,"instance":"i","seed":1,"cost":1,"time":null,)"
                       R"("iteration":1,"step":1})";
    const std::size_t at = line.find("\"" + field + "\":");
    const std::size_t from = at + field.size() + 3;
    const std::size_t to = line.find_first_of(",}", from);
    return line.replace(from, to - from, value);
  };
  const auto iteration_with = [](const std::string& elites, const std::string& rest) {
    return R"({"type":"iteration","iteration":1,"elites":)" + elites + rest + "}";
  };
  const struct {
    std::string line, expected;
  } cases[] = {
      // Elite IDs were read with get<int>(): beyond int they were truncated (2^32 became 0).
      {iteration_with("[4294967296]", R"(,"experiments_used":10)"),
       "field 'elites' holds 4294967296, not a configuration ID (expected 1 to 2147483647)"},
      {iteration_with("[2147483648]", R"(,"experiments_used":10)"),
       "field 'elites' holds 2147483648"},
      {iteration_with("[0]", R"(,"experiments_used":10)"), "field 'elites' holds 0"},
      {iteration_with("[-3]", R"(,"experiments_used":10)"), "field 'elites' holds -3"},
      {iteration_with("[1]", R"(,"experiments_used":-5)"),
       "field 'experiments_used' is out of range: -5"},
      {iteration_with("[1]", R"(,"elite_means":["NaN"],"experiments_used":10)"),
       "field 'elite_means' is NaN"},
      {experiment_with("cost", "\"NaN\""), "field 'cost' is NaN"},
      {experiment_with("configuration_id", "2147483648"),
       "field 'configuration_id' is out of range: 2147483648 (expected 1 to 2147483647)"},
      {experiment_with("configuration_id", "0"), "field 'configuration_id' is out of range: 0"},
      {experiment_with("instance_index", "0"), "field 'instance_index' is out of range: 0"},
      {experiment_with("seed", "4294967296"), "field 'seed' is out of range: 4294967296"},
      // Beyond int64: nlohmann keeps it unsigned, get<int64_t> wrapped it to -1.
      {experiment_with("step", "18446744073709551615"),
       "field 'step' is out of range: 18446744073709551615"},
      {R"({"type":"header","version":1,"parameter_file":"p","parameter_hash":"h","seed":null,)"
       R"("max_experiments":18446744073709551615,"max_time":0,"mode":"irace"})",
       "field 'max_experiments' is out of range: 18446744073709551615"},
  };
  for (const auto& c : cases) {
    const bool header_line = c.line.find("\"header\"") != std::string::npos;
    const std::string message =
        error_of(header_line ? c.line + "\n" + good + "\n" : good + "\n" + c.line + "\n");
    const std::string where = header_line ? "/j/journal.jsonl:1: " : "/j/journal.jsonl:2: ";
    EXPECT_EQ(message.rfind(where + "malformed journal line: " + c.expected, 0), 0u)
        << c.line << "\n"
        << message;
  }
  // A time may be NaN (it is not a cost); a cost may be infinite.
  EXPECT_EQ(error_of(good + "\n" + experiment_with("time", "\"NaN\"") + "\n"), "no error");
  EXPECT_EQ(error_of(good + "\n" + experiment_with("cost", "\"-Inf\"") + "\n"), "no error");
}

// An evaluator that returns NaN for configuration 2.
class NanEvaluator final : public Evaluator {
 public:
  std::vector<Result> evaluate(const std::vector<Experiment>& batch) override {
    std::vector<Result> results;
    for (const auto& e : batch)
      results.push_back({e.configuration_id == 2 ? std::nan("") : 1.0, std::nullopt});
    return results;
  }
};

TEST(JournalNumbers, ANanCostIsPassedOnButNotJournaled) {
  const fs::path path = temp_dir() / "journal.jsonl";
  NanEvaluator inner;
  {
    JournalWriter writer(path.string(), JournalWriter::Mode::kCreate);
    JournalEvaluator evaluator(inner, writer);
    evaluator.set_position(1, 1);
    const auto results =
        evaluator.evaluate({experiment(1, 1, 1, "--x 1"), experiment(2, 1, 1, "--x 2")});
    EXPECT_EQ(results[0].cost, 1.0);
    EXPECT_TRUE(std::isnan(results[1].cost));  // the race stops on it, naming the experiment
  }
  const Journal j = read_journal(path.string());
  ASSERT_EQ(j.experiments.size(), 1u);  // a resume runs configuration 2 again
  EXPECT_EQ(j.experiments[0].configuration_id, 1);
}

// ---------------------------------------------------------------------------------------------
// Journal files (issue 17, class 3): read only from a regular file of at most 1 GiB; written
// only to a regular file or a new one.

TEST(JournalFiles, ReadingRefusesWhatIsNotABoundedRegularFile) {
  const fs::path dir = temp_dir();
  const std::string fifo = (dir / "fifo.jsonl").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const std::string big = (dir / "big.jsonl").string();
  write(big, "");
  fs::resize_file(big, kMaxJournalBytes + 1);  // sparse: refused by its size, never read
  const std::string good = (dir / "good.jsonl").string();
  write(good, text_of(sealed_journal()));
  const std::string link = (dir / "link.jsonl").string();
  fs::create_symlink(good, link);
  const struct {
    std::string path, expected;  // "" = read
  } cases[] = {
      {(dir / "missing.jsonl").string(), "cannot open the journal (no such file)"},
      {dir.string(), "is a directory, not a journal"},
      {"/dev/null", "not a regular file (a character device), not a journal"},
      {"/dev/zero", "not a regular file (a character device), not a journal"},
      {fifo, "not a regular file (a fifo), not a journal"},
      {big, "larger than 1 GiB, the most a journal may be"},
      {link, ""},
  };
  for (const auto& c : cases) {
    std::string message = "no error";
    try {
      read_journal(c.path);
    } catch (const RaceError& e) {
      message = e.what();
    }
    if (c.expected.empty())
      EXPECT_EQ(message, "no error") << c.path;
    else
      EXPECT_EQ(message, c.path + ": " + c.expected) << c.path;
  }
  EXPECT_EQ(kMaxJournalBytes, std::size_t{1} << 30);
}

TEST(JournalFiles, WritingRefusesDirectoriesAndSpecialFiles) {
  const fs::path dir = temp_dir();
  const std::string fifo = (dir / "fifo.jsonl").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  // A copy of /dev/full of our own, so that nothing under /dev is at stake.
  const std::string full = (dir / "full").string();
  const bool have_full = ::mknod(full.c_str(), S_IFCHR | 0600, makedev(1, 7)) == 0;
  const std::string dangling = (dir / "dangling.jsonl").string();
  fs::create_symlink(dir / "nowhere.jsonl", dangling);
  const struct {
    std::string path;
    JournalWriter::Mode mode;
    std::string expected;
  } cases[] = {
      {dir.string(), JournalWriter::Mode::kCreate, "is a directory, not a journal file"},
      {dir.string(), JournalWriter::Mode::kAppend, "is a directory, not a journal file"},
      {fifo, JournalWriter::Mode::kTruncate, "is a fifo, not a journal file"},
      {fifo, JournalWriter::Mode::kAppend, "is a fifo, not a journal file"},
      {"/dev/null", JournalWriter::Mode::kTruncate, "is a character device, not a journal file"},
      {dangling, JournalWriter::Mode::kCreate, "is a symbolic link to a missing file"},
  };
  for (const auto& c : cases) {
    std::string message = "no error";
    try {
      JournalWriter writer(c.path, c.mode);
    } catch (const RaceError& e) {
      message = e.what();
    }
    EXPECT_EQ(message.rfind(c.path + ": " + c.expected, 0), 0u) << c.path << ": " << message;
  }
  if (have_full) {
    EXPECT_THROW(JournalWriter(full, JournalWriter::Mode::kAppend), RaceError);
    struct stat st {};
    ASSERT_EQ(::stat(full.c_str(), &st), 0);
    EXPECT_TRUE(S_ISCHR(st.st_mode));
  }
}

}  // namespace
}  // namespace automode::race
