// The race journal: append-only JSON lines, tolerant of a cut-short last line, strict about
// every other line, and the evaluator that answers finished experiments from it (I§6.4).
#include "race/journal.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "race/error.hpp"

namespace automode::race {
namespace {

namespace fs = std::filesystem;

fs::path temp_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path dir =
      fs::temp_directory_path() /
      (std::string("automode-journal-") + info->name() + "-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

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
        3, "--x 0.5 --algo \"c\"", 2, "/inst/2 extra", 123, {0.1 + 0.2, 1.25}, 1, 4});
    writer.write(JournalExperiment{4, "--x 1", 1, "i", 2147483647u, {inf, std::nullopt}, 1, 1});
    writer.write(JournalExperiment{5, "", 1, "i", 1, {-inf, std::nullopt}, 2, 1});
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
    writer.write(JournalExperiment{1, "--x 1", 1, "i", 5, {2.0, std::nullopt}, 1, 1});
    writer.write(JournalExperiment{2, "--x 2", 1, "i", 5, {3.0, std::nullopt}, 1, 1});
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
    writer.write(JournalExperiment{2, "--x 2", 1, "i", 5, {3.0, std::nullopt}, 1, 1});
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
  Journal gap = journal;
  gap.iterations[1].iteration = 3;
  EXPECT_THROW(check_journal_iterations(gap, "j.jsonl"), RaceError);
  Journal shrinking = journal;
  shrinking.iterations[1].experiments_used = 90;
  EXPECT_THROW(check_journal_iterations(shrinking, "j.jsonl"), RaceError);
  Journal means = journal;
  means.iterations[0].elite_means = {0.25};
  EXPECT_THROW(check_journal_iterations(means, "j.jsonl"), RaceError);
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

}  // namespace
}  // namespace automode::race
