#pragma once
// What the subcommands of `automode` share: option parsing, the `--runs` summary line, the
// target-runner's BOUND test and atomic file writes (the signals that stop long jobs:
// runner/stop_signals.hpp).
#include <CLI/CLI.hpp>
#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace automode::runner {

// Parses `args` (without the subcommand) with CLI11; returns false when help was printed.
// A parse error becomes an Error naming the subcommand.
bool parse_cli(CLI::App& app, std::vector<std::string> args);

// The check of a path option: an empty value ("--model ''") is refused as "--model: empty
// path", never read as the option's default; a value that is the next flag ("--mission --seed
// 1") as "--mission: missing its path (--seed is the next flag)".
const CLI::Validator& path_value();

// Splits `args` at the first "--fsm-config": the options before it, the PFSM tokens after it
// (`run`, `view`: --fsm-config ends the options).
std::pair<std::vector<std::string>, std::vector<std::string>> split_fsm(
    const std::vector<std::string>& args);

// The summary line `automode run --runs K` prints on stderr:
// "n K mean M sd S min A median B max C\n" (numbers for people: human_number).
std::string summary_line(std::vector<double> scores);

// `run` and `evostick run`: --seed S and --runs K (seeds S..S+K-1, all below 2^32). Throws
// Error naming the flag.
struct SeedRuns {
  std::uint32_t seed = 0;
  int runs = 1;
};
SeedRuns parse_seed_runs(const std::string& seed_text, const std::string& runs_text);

// One score on stdout: "Score <value>", or the bare number with --quiet; flushed.
void print_score(double score, bool quiet);

// Mean of `scores` (the benchmark's figure).
double mean_of(const std::vector<double>& scores);

// True when `s` is one number of R's grammar (irace's BOUND, docs/numbers.md), not an option
// like "--s0".
bool is_bare_number(const std::string& s);

// Writes `content` to `path` as base::write_file_atomically does (docs/outputs.md): a regular
// file is replaced through a temporary file and a rename, so no half-written file is ever
// left; a symbolic link is written through to its target; /dev/stdout, /dev/stderr, a
// character device or a fifo is written directly; a directory or a block device is refused.
// Throws Error "PATH: problem".
void write_file_atomically(const std::string& path, const std::string& content);

// A file a command reads or writes, with what names it in an error ("--out", "logFile").
struct NamedPath {
  std::string name;
  std::string path;
};
// Outputs that would destroy each other or an input (docs/outputs.md, "One file, one role"):
// "" when no output is the same file (base::same_file) as another output or as an input; else
// "--out g.txt and --checkpoint g.txt are the same file: give each its own" or "--out m.toml
// is the file --mission reads: write it elsewhere", for the first such pair in order.
std::string same_file_clash(const std::vector<NamedPath>& outputs,
                            const std::vector<NamedPath>& inputs);
// Throws Error "COMMAND: <the clash>" when there is one. model_input: the --model given, or
// the reference model's file when none is (an input of every command that takes --model).
void refuse_same_files(std::string_view command, const std::vector<NamedPath>& outputs,
                       const std::vector<NamedPath>& inputs);
NamedPath model_input(const std::string& model_path);

}  // namespace automode::runner
