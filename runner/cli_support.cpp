#include "runner/cli_support.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numeric>

#include "base/files.hpp"
#include "base/numbers.hpp"
#include "runner/numbers.hpp"
#include "sim/error.hpp"
#include "sim/model.hpp"

namespace automode::runner {

bool parse_cli(CLI::App& app, std::vector<std::string> args) {
  // "automode: run: --seed is required", as the commands' own errors ("automode run" is the
  // name the help shows).
  std::string name = app.get_name();
  if (name.starts_with("automode ")) name.erase(0, 9);
  std::reverse(args.begin(), args.end());
  try {
    app.parse(args);
  } catch (const CLI::CallForHelp&) {
    std::fputs(app.help().c_str(), stdout);
    return false;
  } catch (const CLI::ExtrasError&) {
    // CLI11 lists them from the reversed vector it was given: here in the order given.
    std::string extras;
    for (const std::string& a : app.remaining())
      extras += (extras.empty() ? "" : " ") + base::one_line(a);
    throw Error(fmt::format("{}: the following arguments were not expected: {}", name, extras));
  } catch (const CLI::ParseError& e) {
    throw Error(fmt::format("{}: {}", name, e.what()));
  }
  return true;
}

const CLI::Validator& path_value() {
  static const CLI::Validator check(
      [](const std::string& value) {
        if (value.empty()) return std::string("empty path");
        // "--mission --seed 1": the path is missing, not a file named "--seed".
        if (value.size() > 2 && value.starts_with("--") &&
            std::isalpha(static_cast<unsigned char>(value[2])))
          return "missing its path (" + value + " is the next flag)";
        return std::string();
      },
      "");
  return check;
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

std::string same_file_clash(const std::vector<NamedPath>& outputs,
                            const std::vector<NamedPath>& inputs) {
  for (std::size_t k = 0; k < outputs.size(); ++k) {
    for (std::size_t j = 0; j < k; ++j)
      if (base::same_file(outputs[j].path, outputs[k].path))
        return fmt::format("{} {} and {} {} are the same file: give each its own", outputs[j].name,
                           outputs[j].path, outputs[k].name, outputs[k].path);
    for (const NamedPath& input : inputs)
      if (base::same_file(input.path, outputs[k].path))
        return fmt::format("{} {} is the file {} reads: write it elsewhere", outputs[k].name,
                           outputs[k].path, input.name);
  }
  return "";
}

void refuse_same_files(std::string_view command, const std::vector<NamedPath>& outputs,
                       const std::vector<NamedPath>& inputs) {
  if (const std::string clash = same_file_clash(outputs, inputs); !clash.empty())
    throw Error(fmt::format("{}: {}", command, clash));
}

NamedPath model_input(const std::string& model_path) {
  if (model_path.empty())
    return {"the reference model (--model's default)", sim::reference_model_path()};
  return {"--model", model_path};
}

}  // namespace automode::runner
