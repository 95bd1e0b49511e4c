#include "runner/cli_support.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numeric>

#include "base/files.hpp"
#include "base/numbers.hpp"
#include "runner/numbers.hpp"
#include "sim/error.hpp"

namespace automode::runner {

bool parse_cli(CLI::App& app, std::vector<std::string> args) {
  std::reverse(args.begin(), args.end());
  try {
    app.parse(args);
  } catch (const CLI::CallForHelp&) {
    std::fputs(app.help().c_str(), stdout);
    return false;
  } catch (const CLI::ParseError& e) {
    throw Error(fmt::format("{}: {}", app.get_name(), e.what()));
  }
  return true;
}

std::pair<std::vector<std::string>, std::vector<std::string>> split_fsm(
    const std::vector<std::string>& args) {
  auto it = std::find(args.begin(), args.end(), "--fsm-config");
  if (it == args.end()) return {args, {}};
  return {std::vector<std::string>(args.begin(), it), std::vector<std::string>(it + 1, args.end())};
}

SeedRuns parse_seed_runs(const std::string& seed_text, const std::string& runs_text) {
  SeedRuns r;
  r.seed = parse_seed(seed_text, "--seed");
  r.runs = parse_count(runs_text, "--runs", 1000000);
  if (static_cast<std::uint64_t>(r.seed) + static_cast<std::uint64_t>(r.runs) - 1 > 4294967295ULL)
    throw Error("--runs: seeds beyond 4294967295");
  return r;
}

void print_score(double score, bool quiet) {
  std::fputs(fmt::format("{}{}\n", quiet ? "" : "Score ", format_number(score)).c_str(), stdout);
  std::fflush(stdout);
}

double mean_of(const std::vector<double>& scores) {
  return std::accumulate(scores.begin(), scores.end(), 0.0) / static_cast<double>(scores.size());
}

std::string summary_line(std::vector<double> v) {
  const double n = static_cast<double>(v.size());
  const double mean = mean_of(v);
  double ss = 0.0;
  for (double x : v) ss += (x - mean) * (x - mean);
  const double sd = v.size() > 1 ? std::sqrt(ss / (n - 1.0)) : 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  const double median = v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
  return fmt::format("n {} mean {} sd {} min {} median {} max {}\n", v.size(), human_number(mean),
                     human_number(sd), human_number(v.front()), human_number(median),
                     human_number(v.back()));
}

// irace prints the bound with as.character(): R's grammar (docs/numbers.md), "1e+05" included.
bool is_bare_number(const std::string& s) { return base::parse_r_number(s).has_value(); }

void write_file_atomically(const std::string& path, const std::string& content) {
  const std::string problem = base::write_file_atomically(path, content);
  if (!problem.empty()) throw Error(fmt::format("{}: {}", path, problem));
}

}  // namespace automode::runner
