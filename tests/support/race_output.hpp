#pragma once
// Checks the best configuration that `automode race` prints against the race it came from:
// its journal (every experiment: configuration, command line, instance, seed, cost) and its
// summary (the elites). Formats: docs/ (journal and summary files).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace automode::testing {

// The text of the value of "key" in a JSON text from `from` on: a string without its quotes
// (our values hold no escaped quotes), anything else up to the next , } ] or newline;
// nullopt when the key is absent.
inline std::optional<std::string> json_value(const std::string& text, const std::string& key,
                                             std::size_t from = 0) {
  const std::string pattern = "\"" + key + "\":";
  std::size_t at = text.find(pattern, from);
  if (at == std::string::npos) return std::nullopt;
  at += pattern.size();
  while (at < text.size() && text[at] == ' ') ++at;
  if (at < text.size() && text[at] == '"') {
    const std::size_t end = text.find('"', at + 1);
    if (end == std::string::npos) return std::nullopt;
    return text.substr(at + 1, end - at - 1);
  }
  const std::size_t end = text.find_first_of(",}]\n", at);
  return text.substr(at, end == std::string::npos ? std::string::npos : end - at);
}

// One "type":"experiment" line of a journal.
struct JournalRow {
  long id = 0;
  std::string command_line;
  long instance = 0, seed = 0;  // the row of the race: instance index and seed
  double cost = 0;
};

inline std::vector<JournalRow> journal_experiments(const std::string& journal) {
  std::vector<JournalRow> rows;
  std::istringstream in(journal);
  for (std::string line; std::getline(in, line);) {
    if (json_value(line, "type") != "experiment") continue;
    JournalRow row;
    row.id = std::strtol(json_value(line, "configuration_id").value_or("0").c_str(), nullptr, 10);
    row.command_line = json_value(line, "command_line").value_or("");
    row.instance = std::strtol(json_value(line, "instance_index").value_or("0").c_str(), nullptr, 10);
    row.seed = std::strtol(json_value(line, "seed").value_or("0").c_str(), nullptr, 10);
    row.cost = std::strtod(json_value(line, "cost").value_or("nan").c_str(), nullptr);
    rows.push_back(row);
  }
  return rows;
}

// The configuration ID and the PFSM of the first line after "# Best configurations as
// commandlines"; {0, ""} when there is none.
inline std::pair<long, std::string> printed_best(const std::string& out) {
  const std::size_t header = out.find("# Best configurations as commandlines");
  if (header == std::string::npos) return {0, ""};
  std::istringstream lines(out.substr(header));
  std::string line;
  std::getline(lines, line);
  if (!std::getline(lines, line)) return {0, ""};
  std::istringstream tokens(line);
  long id = 0;
  tokens >> id;
  std::string pfsm, token;
  while (tokens >> token) pfsm += (pfsm.empty() ? "" : " ") + token;
  return {id, pfsm};
}

// The printed best is a candidate the race had (its command line in the journal), the first
// elite of the summary and of the journal's last iteration record, with the number of
// experiments and the mean cost the journal gives it. With `frace` (a single race), also:
// it was evaluated on the most rows, and among the configurations evaluated on as many rows
// it has the lowest sum of ranks (ties: average ranks), F-Race's final order.
inline void expect_printed_best_is_the_races_best(const std::string& out,
                                                  const std::string& journal,
                                                  const std::string& summary, bool frace) {
  const auto [best, pfsm] = printed_best(out);
  ASSERT_GT(best, 0) << out;
  const std::vector<JournalRow> rows = journal_experiments(journal);
  ASSERT_FALSE(rows.empty()) << journal;
  std::map<long, std::vector<const JournalRow*>> of;
  for (const JournalRow& r : rows) of[r.id].push_back(&r);
  ASSERT_EQ(of.count(best), 1u) << "configuration " << best << " is not in the journal";
  double sum = 0;
  for (const JournalRow* r : of[best]) {
    EXPECT_EQ(r->command_line, pfsm) << "configuration " << best;
    sum += r->cost;
  }
  const double mean = sum / static_cast<double>(of[best].size());
  // The summary's first elite.
  const std::size_t elites = summary.find("\"elites\": [");
  ASSERT_NE(elites, std::string::npos) << summary;
  EXPECT_EQ(json_value(summary, "id", elites), std::to_string(best)) << summary;
  EXPECT_EQ(json_value(summary, "command_line", elites), pfsm) << summary;
  EXPECT_EQ(json_value(summary, "experiments", elites), std::to_string(of[best].size()));
  const double summary_mean =
      std::strtod(json_value(summary, "mean_cost", elites).value_or("nan").c_str(), nullptr);
  EXPECT_NEAR(summary_mean, mean, 1e-12 * std::max(1.0, std::abs(mean))) << summary;
  // The journal's last iteration record names it first.
  const std::size_t last = journal.rfind("\"type\":\"iteration\"");
  ASSERT_NE(last, std::string::npos) << journal;
  const std::size_t record = journal.rfind('\n', last) + 1;
  const std::string elite_list = json_value(journal, "elites", record).value_or("");
  EXPECT_EQ(elite_list.substr(elite_list.find('[') + 1), std::to_string(best))
      << journal.substr(record);
  if (!frace) return;
  std::size_t most = 0;
  for (const auto& [id, list] : of) most = std::max(most, list.size());
  EXPECT_EQ(of[best].size(), most) << "the best has fewer experiments than another";
  std::map<long, std::map<std::pair<long, long>, double>> cost_of;  // id -> row -> cost
  for (const auto& [id, list] : of)
    if (list.size() == most)
      for (const JournalRow* r : list) cost_of[id][{r->instance, r->seed}] = r->cost;
  std::map<long, double> rank_sum;
  for (const auto& [row, unused] : cost_of[best]) {
    std::vector<std::pair<double, long>> costs;
    for (const auto& [id, by_row] : cost_of) {
      ASSERT_EQ(by_row.count(row), 1u) << "configuration " << id << " lacks a row of " << best;
      costs.emplace_back(by_row.at(row), id);
    }
    std::sort(costs.begin(), costs.end());
    for (std::size_t i = 0; i < costs.size();) {
      std::size_t j = i;
      while (j + 1 < costs.size() && costs[j + 1].first == costs[i].first) ++j;
      for (std::size_t k = i; k <= j; ++k) rank_sum[costs[k].second] += (i + j) / 2.0 + 1.0;
      i = j + 1;
    }
  }
  for (const auto& [id, ranks] : rank_sum)
    EXPECT_LE(rank_sum[best], ranks) << "configuration " << id << " ranks better than " << best;
}

}  // namespace automode::testing
