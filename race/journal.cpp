#include "race/journal.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "base/files.hpp"
#include "race/error.hpp"
#include "race/parameters.hpp"

namespace automode::race {
namespace {

using nlohmann::json;

// Thrown while decoding one record; the caller adds "FILE:LINE: ".
struct RecordError {
  std::string message;
};

std::string normalize_command_line(const std::string& command_line) {
  std::string out;
  for (const auto& word : split_words(command_line)) {
    if (!out.empty()) out += ' ';
    out += word;
  }
  return out;
}

json cost_to_json(double cost) {
  if (std::isfinite(cost)) return cost;
  if (std::isnan(cost)) return "NaN";
  return cost > 0 ? "Inf" : "-Inf";
}

const json& field(const json& record, const char* name) {
  const auto it = record.find(name);
  if (it == record.end()) throw RecordError{fmt::format("missing field '{}'", name)};
  return *it;
}

// An integer field in [lo, hi]; the message names the field, its value and the range.
std::int64_t integer_field(const json& record, const char* name,
                           std::int64_t lo = std::numeric_limits<std::int64_t>::min(),
                           std::int64_t hi = std::numeric_limits<std::int64_t>::max()) {
  const json& value = field(record, name);
  if (!value.is_number_integer()) {
    throw RecordError{fmt::format("field '{}' must be an integer", name)};
  }
  // nlohmann keeps integers beyond int64 as unsigned: get<int64_t> would wrap them.
  const bool too_big = value.is_number_unsigned() &&
                       value.get<std::uint64_t>() >
                           static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max());
  const std::int64_t v = too_big ? 0 : value.get<std::int64_t>();
  if (too_big || v < lo || v > hi) {
    throw RecordError{fmt::format("field '{}' is out of range: {} (expected {} to {})", name,
                                  value.dump(), lo, hi)};
  }
  return v;
}

constexpr std::int64_t kIntMax = std::numeric_limits<int>::max();

// An int field in [lo, INT_MAX].
int int_field(const json& record, const char* name, int lo) {
  return static_cast<int>(integer_field(record, name, lo, kIntMax));
}

std::string string_field(const json& record, const char* name) {
  const json& value = field(record, name);
  if (!value.is_string()) throw RecordError{fmt::format("field '{}' must be a string", name)};
  return value.get<std::string>();
}

// A cost (or a mean cost, or a time): a JSON number, or "Inf", "-Inf", "NaN"; `name` is for
// messages. A cost is never NaN: the race refuses one, so a journal holding it cannot be
// replayed.
double cost_value(const json& value, const char* name, bool nan_allowed) {
  if (value.is_number()) return value.get<double>();
  if (value.is_string()) {
    const std::string text = value.get<std::string>();
    if (text == "Inf") return std::numeric_limits<double>::infinity();
    if (text == "-Inf") return -std::numeric_limits<double>::infinity();
    if (text == "NaN") {
      if (!nan_allowed)
        throw RecordError{
            fmt::format("field '{}' is NaN: a finished experiment has a cost (a number, \"Inf\" or "
                        "\"-Inf\")",
                        name)};
      return std::numeric_limits<double>::quiet_NaN();
    }
  }
  throw RecordError{fmt::format("field '{}' must be a number, \"Inf\" or \"-Inf\"", name)};
}

double cost_field(const json& record, const char* name, bool nan_allowed = false) {
  return cost_value(field(record, name), name, nan_allowed);
}

JournalHeader decode_header(const json& r) {
  JournalHeader h;
  h.version = int_field(r, "version", 0);
  if (h.version != 1) throw RecordError{fmt::format("unsupported journal version {}", h.version)};
  h.parameter_file = string_field(r, "parameter_file");
  h.parameter_hash = string_field(r, "parameter_hash");
  if (!field(r, "seed").is_null()) h.seed = integer_field(r, "seed");
  h.max_experiments = integer_field(r, "max_experiments", 0);
  h.max_time = integer_field(r, "max_time", 0);
  h.mode = string_field(r, "mode");
  if (r.contains("setup")) h.setup = string_field(r, "setup");
  return h;
}

// Configuration IDs and instance indices count from 1 (irace's), iterations and race steps
// from 1 (0 when a JournalEvaluator was never given a position).
JournalExperiment decode_experiment(const json& r) {
  JournalExperiment e;
  e.configuration_id = int_field(r, "configuration_id", 1);
  e.command_line = string_field(r, "command_line");
  e.instance_index = int_field(r, "instance_index", 1);
  e.instance = string_field(r, "instance");
  e.seed = static_cast<std::uint32_t>(
      integer_field(r, "seed", 0, std::numeric_limits<std::uint32_t>::max()));
  e.result.cost = cost_field(r, "cost");
  if (!field(r, "time").is_null()) e.result.time = cost_field(r, "time", true);
  e.iteration = int_field(r, "iteration", 0);
  e.step = int_field(r, "step", 0);
  if (r.contains("bound")) e.bound = cost_field(r, "bound");
  return e;
}

JournalIteration decode_iteration(const json& r) {
  JournalIteration it;
  it.iteration = int_field(r, "iteration", 0);
  const json& elites = field(r, "elites");
  if (!elites.is_array()) throw RecordError{"field 'elites' must be an array"};
  for (const auto& id : elites) {
    if (!id.is_number_integer()) throw RecordError{"field 'elites' must hold integers"};
    // Not get<int>(): it would truncate an ID beyond int silently.
    const bool beyond =
        id.is_number_unsigned() && id.get<std::uint64_t>() > static_cast<std::uint64_t>(kIntMax);
    const std::int64_t v = beyond ? 0 : id.get<std::int64_t>();
    if (beyond || v < 1 || v > kIntMax)
      throw RecordError{
          fmt::format("field 'elites' holds {}, not a configuration ID (expected 1 to {})",
                      id.dump(), kIntMax)};
    it.elites.push_back(static_cast<int>(v));
  }
  if (r.contains("elite_means")) {
    const json& means = r["elite_means"];
    if (!means.is_array()) throw RecordError{"field 'elite_means' must be an array"};
    for (const auto& m : means) it.elite_means.push_back(cost_value(m, "elite_means", false));
  }
  it.experiments_used = integer_field(r, "experiments_used", 0);
  return it;
}

// Parses one line; nullopt when it is not JSON at all (a cut-short line looks like that).
std::optional<json> parse_line(const std::string& line, std::string* problem) {
  try {
    return json::parse(line);
  } catch (const json::exception& error) {  // parse_error, or out_of_range for 1e400
    if (problem) *problem = error.what();
    return std::nullopt;
  }
}

void write_all(int fd, const std::string& data, const std::string& path,
               const char* what = "the journal") {
  std::size_t done = 0;
  while (done < data.size()) {
    const ssize_t n = ::write(fd, data.data() + done, data.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      throw RaceError(fmt::format("{}: cannot write {}: {}", path, what, std::strerror(errno)));
    }
    done += static_cast<std::size_t>(n);
  }
}

// A journal file: regular, at most kMaxJournalBytes.
std::string read_journal_file(const std::string& path) {
  base::FileText file = base::read_regular_file(path, kMaxJournalBytes);
  using Problem = base::FileText::Problem;
  switch (file.problem) {
    case Problem::kNone:
      return std::move(file.text);
    case Problem::kMissing:
      throw RaceError(fmt::format("{}: cannot open the journal (no such file)", path));
    case Problem::kDirectory:
      throw RaceError(fmt::format("{}: is a directory, not a journal", path));
    case Problem::kNotRegular:
      throw RaceError(fmt::format("{}: not a regular file ({}), not a journal", path, file.detail));
    case Problem::kTooLarge:
      throw RaceError(fmt::format("{}: larger than {} GiB, the most a journal may be", path,
                                  kMaxJournalBytes >> 30));
    case Problem::kUnreadable:
      break;
  }
  throw RaceError(fmt::format("{}: cannot read the journal ({})", path, file.detail));
}

// The checksum that ends every journal line (docs/journals.md): the line is
//   <record without its last '}'>,"chain":"<16 hex digits>"}
// and the digits are FNV-1a 64 of the previous line's 16 digits (16 zeros for the first line)
// followed by the record, the line with its ,"chain":"..." field removed. Each line so vouches
// for every line before it: a changed, removed or reordered line breaks the chain there.
constexpr std::string_view kChainField = ",\"chain\":\"";
constexpr std::size_t kChainDigits = 16;
constexpr std::size_t kChainSuffix = kChainField.size() + kChainDigits + 2;  // + "}

std::uint64_t fnv1a64(std::uint64_t h, std::string_view bytes) {
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

std::uint64_t chain_of(std::uint64_t previous, std::string_view record) {
  const std::string digits = fmt::format("{:016x}", previous);
  return fnv1a64(fnv1a64(14695981039346656037ull, digits), record);
}

// The line for `record` (a JSON object's text) after the line whose checksum is `previous`.
std::string sealed_line(std::uint64_t previous, const std::string& record, std::uint64_t* chain) {
  *chain = chain_of(previous, record);
  return fmt::format("{}{}{:016x}\"}}", std::string_view(record).substr(0, record.size() - 1),
                     kChainField, *chain);
}

// Splits a sealed line into its record and its checksum; false when the line does not end
// with a well-formed "chain" field.
bool unseal(std::string_view line, std::string* record, std::uint64_t* chain) {
  if (line.size() < kChainSuffix + 1 || !line.ends_with("\"}")) return false;
  const std::size_t at = line.size() - kChainSuffix;
  if (line.substr(at, kChainField.size()) != kChainField) return false;
  const std::string_view digits = line.substr(at + kChainField.size(), kChainDigits);
  std::uint64_t value = 0;
  for (char c : digits) {
    int d = 0;
    if (c >= '0' && c <= '9') {
      d = c - '0';
    } else if (c >= 'a' && c <= 'f') {
      d = c - 'a' + 10;
    } else {
      return false;
    }
    value = value << 4 | static_cast<std::uint64_t>(d);
  }
  *record = std::string(line.substr(0, at)) + "}";
  *chain = value;
  return true;
}

}  // namespace

std::string content_hash(const std::string& bytes) {
  std::uint64_t h = 14695981039346656037ull;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return fmt::format("fnv1a64:{:016x}", h);
}

JournalHeader journal_header(const Scenario& scenario, const std::string& mode) {
  JournalHeader h;
  std::error_code ec;
  const auto path = std::filesystem::absolute(scenario.parameter_file, ec);
  h.parameter_file =
      (ec ? std::filesystem::path(scenario.parameter_file) : path).lexically_normal().string();
  h.parameter_hash = content_hash(read_text_file(h.parameter_file, "parameter file"));
  h.seed = scenario.seed;
  h.max_experiments = scenario.max_experiments;
  h.max_time = scenario.max_time;
  h.mode = mode;
  return h;
}

void check_journal_header(const JournalHeader& expected, const Journal& journal,
                          const std::string& path) {
  if (!journal.header) {
    throw RaceError(fmt::format("{}: not a resumable journal: it has no header record", path));
  }
  const JournalHeader& found = *journal.header;
  std::vector<std::string> differences;
  const auto seed_text = [](const std::optional<std::int64_t>& s) {
    return s ? std::to_string(*s) : std::string("NA");
  };
  if (found.parameter_file != expected.parameter_file) {
    differences.push_back(fmt::format("parameter file '{}' in the journal, '{}' now",
                                      found.parameter_file, expected.parameter_file));
  }
  if (found.parameter_hash != expected.parameter_hash) {
    differences.push_back(fmt::format("parameter file content {} in the journal, {} now",
                                      found.parameter_hash, expected.parameter_hash));
  }
  if (found.seed != expected.seed) {
    differences.push_back(fmt::format("seed {} in the journal, {} now", seed_text(found.seed),
                                      seed_text(expected.seed)));
  }
  if (found.max_experiments != expected.max_experiments) {
    differences.push_back(fmt::format("maxExperiments {} in the journal, {} now",
                                      found.max_experiments, expected.max_experiments));
  }
  if (found.max_time != expected.max_time) {
    differences.push_back(
        fmt::format("maxTime {} in the journal, {} now", found.max_time, expected.max_time));
  }
  if (found.mode != expected.mode) {
    differences.push_back(
        fmt::format("mode '{}' in the journal, '{}' now", found.mode, expected.mode));
  }
  if (found.setup != expected.setup) {
    differences.push_back(fmt::format("scenario settings {} in the journal, {} now",
                                      found.setup.empty() ? "(none)" : found.setup,
                                      expected.setup.empty() ? "(none)" : expected.setup));
  }
  if (differences.empty()) return;
  std::string message =
      fmt::format("{}: cannot resume: the journal was written for a different setup:", path);
  for (const auto& d : differences) message += " " + d + ";";
  message.pop_back();
  throw RaceError(message);
}

Journal parse_journal(const std::string& text, const std::string& path) {
  Journal journal;
  std::size_t pos = 0;
  int line_number = 0;
  bool any_record = false;
  std::uint64_t chain = 0;  // the checksum of the last record line
  while (pos < text.size()) {
    ++line_number;
    const std::size_t nl = text.find('\n', pos);
    const bool complete = nl != std::string::npos;
    const std::string line = text.substr(pos, complete ? nl - pos : std::string::npos);
    pos = complete ? nl + 1 : text.size();
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;

    std::string problem;
    const auto record = parse_line(line, &problem);
    if (!record) {
      // Only the last line can be cut short by a kill; it held no finished experiment.
      if (!complete) {
        journal.truncated_tail = true;
        break;
      }
      throw RaceError(
          fmt::format("{}:{}: malformed journal line (not JSON: {})", path, line_number, problem));
    }
    // The checksum first: a line that was edited is reported as such, whatever it now says.
    const bool sealed = record->is_object() && record->contains("chain");
    if (!any_record) journal.checksums = sealed;
    if (sealed && !journal.checksums)
      throw RaceError(
          fmt::format("{}:{}: journal line has a checksum, but the journal's first line has none",
                      path, line_number));
    if (!sealed && journal.checksums)
      throw RaceError(fmt::format(
          "{}:{}: journal line has no checksum (\"chain\"), but the journal's first line has "
          "one: every line must",
          path, line_number));
    if (sealed) {
      std::string unsealed;
      std::uint64_t found = 0;
      if (!unseal(line, &unsealed, &found))
        throw RaceError(
            fmt::format("{}:{}: malformed journal line: the checksum must be the last field, "
                        "\"chain\":\"<16 lower-case hex digits>\"",
                        path, line_number));
      if (found != chain_of(chain, unsealed))
        throw RaceError(fmt::format(
            "{}:{}: journal line does not match its checksum: this line, or one before it, was "
            "changed, removed or reordered since it was written; not resuming from it",
            path, line_number));
      chain = found;
    }
    try {
      if (!record->is_object()) throw RecordError{"a record must be a JSON object"};
      const std::string type = string_field(*record, "type");
      if (type == "header") {
        if (any_record) throw RecordError{"the header must be the first record"};
        journal.header = decode_header(*record);
      } else if (type == "experiment") {
        journal.experiments.push_back(decode_experiment(*record));
      } else if (type == "iteration") {
        journal.iterations.push_back(decode_iteration(*record));
      } else {
        throw RecordError{fmt::format("unknown record type '{}'", type)};
      }
    } catch (const RecordError& error) {
      throw RaceError(
          fmt::format("{}:{}: malformed journal line: {}", path, line_number, error.message));
    } catch (const json::exception& error) {
      throw RaceError(
          fmt::format("{}:{}: malformed journal line: {}", path, line_number, error.what()));
    }
    any_record = true;
  }
  return journal;
}

namespace {

std::string iteration_text(const JournalIteration& it) {
  std::string elites;
  for (std::size_t k = 0; k < it.elites.size(); ++k) {
    if (k > 0) elites += ", ";
    elites += std::to_string(it.elites[k]);
    if (k < it.elite_means.size()) elites += fmt::format(" (mean {})", it.elite_means[k]);
  }
  return fmt::format("elites [{}] after {} experiments", elites, it.experiments_used);
}

}  // namespace

void check_journal_iterations(const Journal& journal, const std::string& path) {
  std::int64_t used = 0;
  int previous = 0;
  for (std::size_t k = 0; k < journal.iterations.size(); ++k) {
    const JournalIteration& it = journal.iterations[k];
    // Increasing, with gaps: irace skips an iteration that cannot race nbConfigurations.
    if (it.iteration <= previous)
      throw RaceError(fmt::format(
          "{}: cannot resume: iteration record {} is for iteration {} (expected more than {})",
          path, k + 1, it.iteration, previous));
    previous = it.iteration;
    if (it.experiments_used < used)
      throw RaceError(fmt::format(
          "{}: cannot resume: iteration {} used {} experiments in all, fewer than the {} before",
          path, it.iteration, it.experiments_used, used));
    if (!it.elite_means.empty() && it.elite_means.size() != it.elites.size())
      throw RaceError(fmt::format("{}: cannot resume: iteration {} has {} elites but {} means",
                                  path, it.iteration, it.elites.size(), it.elite_means.size()));
    used = it.experiments_used;
  }
}

bool check_journal_iteration(const Journal& journal, const JournalIteration& now,
                             const std::string& path) {
  for (const JournalIteration& old : journal.iterations) {
    if (old.iteration != now.iteration) continue;
    // Journals without means are compared on what they have.
    const bool same = old.elites == now.elites && old.experiments_used == now.experiments_used &&
                      (old.elite_means.empty() || old.elite_means == now.elite_means);
    if (same) return true;
    throw RaceError(fmt::format(
        "{}: the resumed run left the journal's path in iteration {}: the journal has {}, the "
        "replay {} (is the target-runner deterministic for a given seed?)",
        path, now.iteration, iteration_text(old), iteration_text(now)));
  }
  return false;
}

Journal read_journal(const std::string& path) {
  return parse_journal(read_journal_file(path), path);
}

JournalWriter::JournalWriter(const std::string& path, Mode mode, bool sync)
    : path_(path), sync_(sync) {
  // Only a regular file holds a journal: a directory, a device or a fifo is refused before it
  // is opened (opening a fifo would block, writing to /dev/full would fail later).
  const base::FileKind kind = base::file_kind(path);
  if (kind != base::FileKind::kMissing && kind != base::FileKind::kRegular)
    throw RaceError(fmt::format("{}: is {}, not a journal file", path, base::file_kind_name(kind)));
  int flags = O_WRONLY | O_APPEND | O_CLOEXEC | O_CREAT | O_NOCTTY;
  if (mode == Mode::kCreate) flags |= O_EXCL;
  if (mode == Mode::kTruncate) flags |= O_TRUNC;
  if (mode == Mode::kAppend) flags = (flags & ~O_WRONLY) | O_RDWR;
  fd_ = ::open(path.c_str(), flags, 0644);
  if (fd_ < 0) {
    const int error = errno;
    std::error_code ec;
    if (error == EEXIST && kind == base::FileKind::kMissing &&
        std::filesystem::is_symlink(path, ec))
      throw RaceError(fmt::format(
          "{}: is a symbolic link to a missing file, not a journal file (give the path of the "
          "journal itself)",
          path));
    throw RaceError(
        fmt::format("{}: cannot open the journal for writing: {}", path, std::strerror(error)));
  }
  if (mode != Mode::kAppend) return;
  try {
    continue_journal();
  } catch (...) {
    ::close(fd_);
    fd_ = -1;
    throw;
  }
}

void JournalWriter::continue_journal() {
  std::string text = read_journal_file(path_);
  // A line cut short by a kill: drop it so the next record starts on its own line; a complete
  // record that only lacks its newline gets the newline.
  const std::size_t last_nl = text.rfind('\n');
  const std::size_t tail_start = last_nl == std::string::npos ? 0 : last_nl + 1;
  if (tail_start != text.size()) {
    if (parse_line(text.substr(tail_start), nullptr)) {
      write_all(fd_, "\n", path_);
    } else if (::ftruncate(fd_, static_cast<off_t>(tail_start)) != 0) {
      throw RaceError(
          fmt::format("{}: cannot truncate the journal: {}", path_, std::strerror(errno)));
    } else {
      text.resize(tail_start);
    }
  }
  // The chain goes on from the last record line. A journal whose first record has no checksum
  // was written before checksums existed: it is continued as it was, without them.
  std::vector<std::string_view> records;
  for (std::size_t pos = 0; pos < text.size();) {
    const std::size_t nl = std::min(text.find('\n', pos), text.size());
    const std::string_view line(text.data() + pos, nl - pos);
    if (line.find_first_not_of(" \t\r") != std::string_view::npos) records.push_back(line);
    pos = nl + 1;
  }
  if (records.empty()) return;
  std::string record;
  std::uint64_t chain = 0;
  checksums_ = unseal(records.front(), &record, &chain);
  if (!checksums_) return;
  if (!unseal(records.back(), &record, &chain))
    throw RaceError(
        fmt::format("{}: cannot continue the journal: its last line has no checksum", path_));
  chain_ = chain;
}

JournalWriter::~JournalWriter() {
  if (fd_ >= 0) ::close(fd_);
}

void JournalWriter::write_line(const std::string& record, const JournalExperiment* mirrored) {
  const std::lock_guard lock(mutex_);
  if (!checksums_) {
    write_all(fd_, record + "\n", path_);
  } else {
    std::uint64_t chain = 0;
    write_all(fd_, sealed_line(chain_, record, &chain) + "\n", path_);
    chain_ = chain;
  }
  if (sync_) ::fsync(fd_);
  if (mirror_ != nullptr && mirrored != nullptr) mirror_->write(*mirrored);
}

void JournalWriter::write(const JournalHeader& h) {
  json r = {{"type", "header"},
            {"version", h.version},
            {"parameter_file", h.parameter_file},
            {"parameter_hash", h.parameter_hash},
            {"seed", h.seed ? json(*h.seed) : json(nullptr)},
            {"max_experiments", h.max_experiments},
            {"max_time", h.max_time},
            {"mode", h.mode}};
  if (!h.setup.empty()) r["setup"] = h.setup;
  write_line(r.dump());
}

void JournalWriter::write(const JournalExperiment& e) {
  json r = {{"type", "experiment"},
            {"configuration_id", e.configuration_id},
            {"command_line", e.command_line},
            {"instance_index", e.instance_index},
            {"instance", e.instance},
            {"seed", e.seed},
            {"cost", cost_to_json(e.result.cost)},
            {"time", e.result.time ? cost_to_json(*e.result.time) : json(nullptr)},
            {"iteration", e.iteration},
            {"step", e.step}};
  if (e.bound) r["bound"] = cost_to_json(*e.bound);
  // Invalid UTF-8 in a path or a value is replaced rather than aborting the race.
  write_line(r.dump(-1, ' ', false, json::error_handler_t::replace), &e);
}

void JournalWriter::write(const JournalIteration& it) {
  json means = json::array();
  for (double m : it.elite_means) means.push_back(cost_to_json(m));
  json r = {{"type", "iteration"},
            {"iteration", it.iteration},
            {"elites", it.elites},
            {"elite_means", means},
            {"experiments_used", it.experiments_used}};
  write_line(r.dump());
}

// --- the experiments table

namespace {

std::string table_number(double v) {
  if (std::isinf(v)) return v > 0 ? "Inf" : "-Inf";
  if (std::isnan(v)) return "NA";
  return fmt::format("{}", v);
}

std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string out = "\"";
  for (char c : text) {
    if (c == '"') out.push_back('"');
    out.push_back(c);
  }
  return out + "\"";
}

}  // namespace

ExperimentTable::ExperimentTable(const std::string& path) : path_(path) {
  const base::FileKind kind = base::file_kind(path);
  if (kind != base::FileKind::kMissing && kind != base::FileKind::kRegular)
    throw RaceError(
        fmt::format("{}: is {}, not an experiments table", path, base::file_kind_name(kind)));
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC | O_NOCTTY, 0644);
  if (fd_ < 0) {
    throw RaceError(fmt::format("{}: cannot open the experiments table for writing: {}", path,
                                std::strerror(errno)));
  }
  try {
    write_all(fd_, "iteration,step,configuration,instance_index,instance,seed,cost,time\n", path_,
              "the experiments table");
  } catch (...) {
    ::close(fd_);
    throw;
  }
}

ExperimentTable::~ExperimentTable() {
  if (fd_ >= 0) ::close(fd_);
}

void ExperimentTable::write(const JournalExperiment& e) {
  write_all(
      fd_,
      fmt::format("{},{},{},{},{},{},{},{}\n", e.iteration, e.step, e.configuration_id,
                  e.instance_index, csv_field(e.instance), e.seed, table_number(e.result.cost),
                  e.result.time ? table_number(*e.result.time) : std::string("NA")),
      path_);
}

std::string experiment_table_path(const std::string& journal_path) {
  const std::size_t slash = journal_path.rfind('/');
  const std::size_t name = slash == std::string::npos ? 0 : slash + 1;
  const std::size_t dot = journal_path.rfind('.');
  const bool has_extension = dot != std::string::npos && dot > name;
  return (has_extension ? journal_path.substr(0, dot) : journal_path) + ".experiments.csv";
}

JournalEvaluator::JournalEvaluator(Evaluator& inner, JournalWriter& writer,
                                   const std::vector<JournalExperiment>& known)
    : inner_(inner), writer_(writer), by_position_(inner.reevaluates()) {
  for (const auto& e : known)
    known_[key(e.command_line, e.instance_index, e.seed, e.bound, e.iteration, e.step)] = e.result;
}

JournalEvaluator::Key JournalEvaluator::key(const std::string& command_line, int instance_index,
                                            std::uint32_t seed, std::optional<double> bound,
                                            int iteration, int step) const {
  return Key{by_position_ ? iteration : 0,
             by_position_ ? step : 0,
             normalize_command_line(command_line),
             instance_index,
             seed,
             bound};
}

std::vector<Result> JournalEvaluator::evaluate(const std::vector<Experiment>& batch,
                                               const Listener& on_result) {
  std::vector<Result> results(batch.size());
  std::vector<std::size_t> todo;
  std::vector<Experiment> to_run;
  std::vector<bool> found(batch.size(), false);
  for (std::size_t i = 0; i < batch.size(); ++i) {
    const Experiment& e = batch[i];
    const auto at =
        known_.find(key(e.command_line, e.instance_index, e.seed, e.bound, iteration_, step_));
    if (at != known_.end()) {
      results[i] = at->second;
      found[i] = true;
    } else {
      todo.push_back(i);
      to_run.push_back(e);
    }
  }
  // A targetEvaluator scores a step's experiments together: a step the journal holds only in
  // part (a run killed while writing it) runs again whole.
  if (by_position_ && !todo.empty() && todo.size() < batch.size()) {
    todo.clear();
    to_run = batch;
    for (std::size_t i = 0; i < batch.size(); ++i) todo.push_back(i);
  } else {
    // Counted as answered (and as run, below): the experiments the target-runner runs, not
    // those a targetEvaluator only scores again.
    for (std::size_t i = 0; i < batch.size(); ++i)
      if (found[i]) {
        if (!batch[i].known) ++answered_;
        if (on_result) on_result(i, results[i]);
      }
  }
  if (to_run.empty()) return results;

  std::vector<bool> recorded(to_run.size(), false);
  const auto record = [&](std::size_t k, const Result& result) {
    const Experiment& e = to_run[k];
    JournalExperiment entry{e.configuration_id, e.command_line, e.instance_index,
                            e.instance,         e.seed,         result,
                            iteration_,         step_,          e.bound};
    // The race refuses a NaN cost: a journal holding one could not be resumed. A step run
    // again whole writes only what the journal lacks.
    if (!std::isnan(result.cost) && !found[todo[k]]) {
      writer_.write(entry);
      known_[key(e.command_line, e.instance_index, e.seed, e.bound, iteration_, step_)] = result;
    }
    results[todo[k]] = result;
    recorded[k] = true;
    if (!e.known) ++run_;
    if (on_result) on_result(todo[k], result);
  };
  std::vector<Result> ran;
  if (auto* streaming = dynamic_cast<StreamingEvaluator*>(&inner_)) {
    ran = streaming->evaluate(to_run, record);
  } else {
    ran = inner_.evaluate(to_run);
  }
  if (ran.size() != to_run.size()) {
    throw RaceError(fmt::format("the evaluator returned {} results for {} experiments", ran.size(),
                                to_run.size()));
  }
  for (std::size_t k = 0; k < ran.size(); ++k) {
    if (!recorded[k]) record(k, ran[k]);
  }
  return results;
}

}  // namespace automode::race
