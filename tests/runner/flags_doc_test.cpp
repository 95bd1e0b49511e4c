// docs/flags.md against the commands' --help, both ways, so neither can drift from the other.
// A section of the doc is headed "## automode [COMMAND [SUBCOMMAND]]" and holds one table; the
// backticked `--long` and `-x` names of its first column are the flags it documents. Every
// such flag must appear in that command's --help (as a whole word), except -h/--help and the
// top level's --version/-v, which are checked by running them; every flag that --help lists
// on an option line ("  -s,--scenario FILE ...") must be in the section's table. Every command
// that a "Commands:" block of a --help names must have its section.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cstddef>
#include <fstream>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "tests/support/cli.hpp"

namespace automode::runner {
namespace {

using testing::CliResult;
using testing::run_cli;

struct Section {
  std::vector<std::string> command;  // the words after "automode" ({} for the top level)
  std::string name;                  // "automode evostick run"
  int line = 0;                      // of its heading in docs/flags.md
  int tables = 0;
  bool header_ok = true;           // every table's first column is headed "flag"
  std::vector<std::string> flags;  // in table order
};

std::string join(const std::vector<std::string>& words) {
  std::string out;
  for (const std::string& w : words) {
    if (!out.empty()) out.append(" ");
    out.append(w);
  }
  return out;
}

std::string command_name(const std::vector<std::string>& command) {
  return command.empty() ? std::string("automode") : fmt::format("automode {}", join(command));
}

std::string trim(const std::string& s) {
  const std::size_t first = s.find_first_not_of(" \t");
  if (first == std::string::npos) return {};
  return s.substr(first, s.find_last_not_of(" \t") - first + 1);
}

bool name_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '-'; }

// "-x" or "--long-name".
bool is_flag_name(const std::string& s) {
  if (s.size() == 2) return s[0] == '-' && std::isalnum(static_cast<unsigned char>(s[1])) != 0;
  return s.size() > 2 && s[0] == '-' && s[1] == '-' &&
         std::isalnum(static_cast<unsigned char>(s[2])) != 0 &&
         std::all_of(s.begin() + 2, s.end(), name_char);
}

// The flag names among the backticked spans of a table cell.
std::vector<std::string> backticked_flags(const std::string& cell) {
  std::vector<std::string> out;
  std::size_t pos = 0;
  while (true) {
    const std::size_t open = cell.find('`', pos);
    if (open == std::string::npos) break;
    const std::size_t close = cell.find('`', open + 1);
    if (close == std::string::npos) break;
    const std::string span = cell.substr(open + 1, close - open - 1);
    if (is_flag_name(span)) out.push_back(span);
    pos = close + 1;
  }
  return out;
}

// A table's separator row: "|---|:--|".
bool is_separator(const std::string& row) {
  return row.find('-') != std::string::npos && row.find_first_not_of("|-: \t") == std::string::npos;
}

struct Doc {
  bool read = false;
  std::vector<Section> sections;
};

Doc read_doc() {
  Doc doc;
  std::ifstream in(std::string(AUTOMODE_SOURCE_DIR) + "/docs/flags.md");
  if (!in) return doc;
  doc.read = true;
  int current = -1;  // index of the section being read, -1 outside one
  bool in_table = false, in_code = false;
  int number = 0;
  for (std::string line; std::getline(in, line);) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.rfind("```", 0) == 0) in_code = !in_code;
    if (in_code || line.rfind("```", 0) == 0) {
      in_table = false;
      continue;
    }
    if (line.rfind("#", 0) == 0) {  // any heading ends the section; "## automode ..." starts one
      in_table = false;
      current = -1;
      std::vector<std::string> words = testing::words(line);
      if (words.size() >= 2 && words[0] == "##" && words[1] == "automode") {
        Section s;
        s.command.assign(words.begin() + 2, words.end());
        s.name = command_name(s.command);
        s.line = number;
        doc.sections.push_back(s);
        current = static_cast<int>(doc.sections.size()) - 1;
      }
      continue;
    }
    if (line.rfind("|", 0) != 0) {
      in_table = false;
      continue;
    }
    if (current < 0) continue;
    Section& s = doc.sections[static_cast<std::size_t>(current)];
    const std::size_t end = line.find('|', 1);
    const std::string first_cell = trim(line.substr(1, end == std::string::npos ? end : end - 1));
    if (!in_table) {  // the header row
      in_table = true;
      ++s.tables;
      s.header_ok = s.header_ok && first_cell == "flag";
      continue;
    }
    if (is_separator(line)) continue;
    for (const std::string& f : backticked_flags(first_cell)) s.flags.push_back(f);
  }
  return doc;
}

const Doc& doc() {
  static const Doc d = read_doc();
  return d;
}

// `automode COMMAND... --help`, run once per command.
const CliResult& help_of(const std::vector<std::string>& command) {
  static std::map<std::vector<std::string>, CliResult> cache;
  auto it = cache.find(command);
  if (it == cache.end()) {
    std::vector<std::string> args = command;
    args.push_back("--help");
    it = cache.emplace(command, run_cli(args)).first;
  }
  return it->second;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::size_t pos = 0;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    out.push_back(text.substr(pos, end - pos));
    pos = end + 1;
  }
  return out;
}

// The flags a --help lists: the names on its option lines, which start with exactly two
// spaces and a dash ("  -h,--help  ...", "  --mission TEXT REQUIRED ..."), split at commas.
std::vector<std::string> listed_flags(const std::string& help) {
  std::vector<std::string> out;
  for (const std::string& line : lines_of(help)) {
    if (line.size() < 4 || line.compare(0, 3, "  -") != 0) continue;
    const std::string names = line.substr(2, line.find_first_of(" \t", 2) - 2);
    std::size_t pos = 0;
    while (pos <= names.size()) {
      std::size_t comma = names.find(',', pos);
      if (comma == std::string::npos) comma = names.size();
      const std::string name = names.substr(pos, comma - pos);
      if (is_flag_name(name)) out.push_back(name);
      pos = comma + 1;
    }
  }
  return out;
}

// The commands a --help names in its "Commands:" block ("  run   simulate ...").
std::vector<std::string> listed_commands(const std::string& help) {
  std::vector<std::string> out;
  bool in_block = false;
  for (const std::string& line : lines_of(help)) {
    if (line == "Commands:") {
      in_block = true;
      continue;
    }
    if (!in_block) continue;
    if (trim(line).empty()) break;
    if (line.size() > 2 && line.compare(0, 2, "  ") == 0 &&
        std::islower(static_cast<unsigned char>(line[2])) != 0)
      out.push_back(testing::words(line).front());
  }
  return out;
}

// Whether `flag` occurs in `text` as a whole word: not inside a longer flag or word.
bool mentions(const std::string& text, const std::string& flag) {
  for (std::size_t pos = text.find(flag); pos != std::string::npos;
       pos = text.find(flag, pos + 1)) {
    const std::size_t end = pos + flag.size();
    if ((pos == 0 || !name_char(text[pos - 1])) && (end == text.size() || !name_char(text[end])))
      return true;
  }
  return false;
}

// The flags a --help need not name, checked by running them instead: -h and --help print the
// same help (every command takes them, the target-runners as their first argument), and the
// top level's --version and -v print the version line.
bool checked_by_running(const Section& s, const std::string& flag) {
  return flag == "-h" || flag == "--help" ||
         (s.command.empty() && (flag == "--version" || flag == "-v"));
}

::testing::AssertionResult works(const Section& s, const std::string& flag) {
  std::vector<std::string> args = s.command;
  args.push_back(flag);
  const CliResult r = run_cli(args);
  if (flag == "-h" || flag == "--help") {
    const CliResult& help = help_of(s.command);
    if (r.status == 0 && !r.out.empty() && r.out == help.out) return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure()
           << "`" << join(args) << "` (exit status " << r.status
           << ") does not print what --help prints; stderr: " << r.err;
  }
  if (r.status == 0 && r.out.rfind("automode ", 0) == 0 &&
      std::count(r.out.begin(), r.out.end(), '\n') == 1)
    return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "`automode " << flag << "` (exit status " << r.status
                                       << ") prints no version line: " << r.out << r.err;
}

const Section* find_section(const std::vector<std::string>& command) {
  for (const Section& s : doc().sections)
    if (s.command == command) return &s;
  return nullptr;
}

TEST(FlagsDoc, HasOneSectionWithOneTablePerCommand) {
  ASSERT_TRUE(doc().read) << "cannot read " << AUTOMODE_SOURCE_DIR << "/docs/flags.md";
  ASSERT_FALSE(doc().sections.empty()) << "docs/flags.md has no \"## automode ...\" section";
  std::set<std::vector<std::string>> seen;
  for (const Section& s : doc().sections) {
    EXPECT_TRUE(seen.insert(s.command).second)
        << "docs/flags.md:" << s.line << ": a second section \"## " << s.name << "\"";
    EXPECT_EQ(s.tables, 1) << "docs/flags.md:" << s.line << ": \"## " << s.name
                           << "\" must hold exactly one table";
    EXPECT_TRUE(s.header_ok) << "docs/flags.md:" << s.line << ": the table of \"## " << s.name
                             << "\" must have `flag` as its first column";
    EXPECT_FALSE(s.flags.empty()) << "docs/flags.md:" << s.line << ": \"## " << s.name
                                  << "\" documents no flag";
    const std::set<std::string> unique(s.flags.begin(), s.flags.end());
    EXPECT_EQ(unique.size(), s.flags.size())
        << "docs/flags.md: the table of \"## " << s.name << "\" lists a flag twice";
    const CliResult& help = help_of(s.command);
    EXPECT_EQ(help.status, 0) << "`" << s.name << " --help` fails (is \"## " << s.name
                              << "\" a command?): " << help.err;
  }
  // Every command the --help outputs name, and every subcommand those commands name.
  std::vector<std::vector<std::string>> commands{{}};
  for (const std::string& c : listed_commands(help_of({}).out)) {
    commands.push_back({c});
    for (const std::string& sub : listed_commands(help_of({c}).out)) commands.push_back({c, sub});
  }
  EXPECT_GT(commands.size(), 5u) << "`automode --help` lists no commands:\n" << help_of({}).out;
  for (const auto& command : commands)
    EXPECT_NE(find_section(command), nullptr)
        << "docs/flags.md has no section \"## " << command_name(command) << "\"";
}

TEST(FlagsDoc, EveryFlagOfATableIsInTheHelp) {
  ASSERT_TRUE(doc().read) << "cannot read " << AUTOMODE_SOURCE_DIR << "/docs/flags.md";
  for (const Section& s : doc().sections) {
    const CliResult& help = help_of(s.command);
    if (help.status != 0) continue;  // reported by HasOneSectionWithOneTablePerCommand
    for (const std::string& flag : s.flags) {
      if (checked_by_running(s, flag)) {
        EXPECT_TRUE(works(s, flag)) << s.name << ": " << flag << " (docs/flags.md)";
      } else {
        EXPECT_TRUE(mentions(help.out, flag)) << s.name << ": docs/flags.md documents " << flag
                                              << ", which `" << s.name << " --help` does not show";
      }
    }
  }
}

TEST(FlagsDoc, EveryFlagOfTheHelpIsInTheTable) {
  ASSERT_TRUE(doc().read) << "cannot read " << AUTOMODE_SOURCE_DIR << "/docs/flags.md";
  for (const Section& s : doc().sections) {
    const CliResult& help = help_of(s.command);
    if (help.status != 0) continue;  // reported by HasOneSectionWithOneTablePerCommand
    const std::set<std::string> documented(s.flags.begin(), s.flags.end());
    for (const std::string& flag : listed_flags(help.out))
      EXPECT_TRUE(documented.count(flag) > 0)
          << s.name << ": `" << s.name << " --help` lists " << flag
          << ", missing from the table of \"## " << s.name << "\" in docs/flags.md";
  }
}

}  // namespace
}  // namespace automode::runner
