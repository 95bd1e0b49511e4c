#pragma once
// The race journal: an append-only JSON-lines file of every finished experiment, so that an
// interrupted race (killed, SIGINT, a crashed runner) resumes losing nothing (a long irace run that
// dies loses its work). One JSON object per line, written with a single write() and flushed at once
// (docs/journals.md has the full format):
//
//   {"type":"header","version":1,"parameter_file":"/abs/parameters.txt",
//    "parameter_hash":"fnv1a64:...","seed":42,"max_experiments":2000,"max_time":0,
//    "mode":"irace","chain":"9c0e..."}
//   {"type":"experiment","configuration_id":3,"command_line":"--x 1","instance_index":2,
//    "instance":"/abs/inst2","seed":123,"cost":0.5,"time":null,"iteration":1,"step":4,
//    "chain":"51f2..."}
//   {"type":"iteration","iteration":1,"elites":[3,7],"elite_means":[0.41,0.52],
//    "experiments_used":120,"chain":"07aa..."}
//
// Every line ends with a checksum, a hash chain: "chain" holds 16 lower-case hex digits of
// FNV-1a 64 over the previous line's 16 digits (16 zeros for the first line) followed by this
// line without its ,"chain":"..." field. A resume refuses a journal whose lines do not match
// ("FILE:LINE: journal line does not match its checksum"): a changed cost, a changed ID, a
// removed or reordered line. The chain guards against accidents (an edit, a merge, a copy gone
// wrong), not against someone who recomputes it. A journal written before checksums (its first
// line has no "chain") is still read and continued without them; the caller warns.
//
// An iteration record is appended as soon as its iteration ends, so the journal shows how far
// a run got; a resumed run replays the race (the journal answers the finished experiments)
// and checks that every iteration the journal records ends the same way again.
//
// A cost of +-Inf (not representable in JSON) is written as the string "Inf" / "-Inf"; a NaN
// cost is never journaled (the race refuses it) and refused when read. Integers are checked
// against their type and meaning (IDs and instance indices from 1, seeds below 2^32, budgets
// not negative). Reading tolerates a last line cut short (a run killed mid-write: that
// experiment was not finished); any other malformed line is a RaceError "FILE:LINE: problem".
// A journal is a regular file of at most kMaxJournalBytes.
#include <cstddef>
#include <cstdint>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "race/evaluator.hpp"
#include "race/process_evaluator.hpp"
#include "race/scenario.hpp"

namespace automode::race {

// What a journal belongs to; --resume refuses a journal whose header differs.
struct JournalHeader {
  int version = 1;
  std::string parameter_file;  // absolute path
  std::string parameter_hash;  // "fnv1a64:<16 hex digits>" of the file's bytes
  std::optional<std::int64_t> seed;
  std::int64_t max_experiments = 0;
  std::int64_t max_time = 0;
  std::string mode;  // "irace" or "frace"
  // The caller's fingerprint of everything else that shapes the race (instances, race
  // settings, ...); "" = none (not written, not compared).
  std::string setup;

  bool operator==(const JournalHeader&) const = default;
};

struct JournalExperiment {
  int configuration_id = 0;
  std::string command_line;
  int instance_index = 0;  // irace's IID (1-based)
  std::string instance;
  std::uint32_t seed = 0;
  Result result;
  int iteration = 0;
  int step = 0;  // race step within the iteration (1-based instance position)
  std::optional<double> bound;  // capping: the BOUND the run had (irace's, not boundMax)
};

struct JournalIteration {
  int iteration = 0;
  std::vector<int> elites;            // configuration IDs, best first
  std::int64_t experiments_used = 0;  // total budget used at the end of the iteration
  std::vector<double> elite_means;    // the elites' mean costs (absent in older journals)

  bool operator==(const JournalIteration&) const = default;
};

struct Journal {
  std::optional<JournalHeader> header;
  std::vector<JournalExperiment> experiments;  // in file order
  std::vector<JournalIteration> iterations;    // in file order
  bool truncated_tail = false;                 // the last line was cut short and ignored
  bool checksums = true;  // false: written before checksums, its lines could not be checked
};

// The largest journal read (1 GiB): a journal line is well under 1 KiB for the Vanilla space,
// so this holds more than a million experiments, five times the paper's largest budget.
inline constexpr std::size_t kMaxJournalBytes = std::size_t{1} << 30;

// "fnv1a64:<hex>" of the bytes.
std::string content_hash(const std::string& bytes);
// The header of a scenario: reads and hashes its parameter file (RaceError if unreadable).
JournalHeader journal_header(const Scenario& scenario, const std::string& mode);
// Throws RaceError naming every field that differs ("journal X was written for a different
// setup: seed 1 in the journal, 2 now; ...").
void check_journal_header(const JournalHeader& expected, const Journal& journal,
                          const std::string& path);

// Checks the iteration records of a journal to resume: numbered 1, 2, ... in file order, the
// budget used never decreasing, one mean per elite when means are present (RaceError
// "FILE: ..." otherwise).
void check_journal_iterations(const Journal& journal, const std::string& path);
// Compares the record of an iteration that has just ended again in a resumed run with the
// journal's: true when the journal holds it and agrees (nothing to write), false when the
// journal has no record of that iteration (the run was interrupted in it: append it), and
// RaceError naming both when they differ (a target that is not deterministic, or a journal
// of another run). Means are compared exactly: the same costs give the same means.
bool check_journal_iteration(const Journal& journal, const JournalIteration& now,
                             const std::string& path);

// Reads a journal file. RaceError naming the file when it is missing, a directory, not a
// regular file (a device, fifo or socket), larger than kMaxJournalBytes, or when a line is
// malformed or does not match its checksum (then naming the line too).
Journal read_journal(const std::string& path);
// Same from text; `path` names it in messages.
Journal parse_journal(const std::string& text, const std::string& path);

// The CSV of every experiment that a journal holds, beside it (docs/journals.md, "The
// experiments table"): a header line, then one line per experiment in the journal's order,
//   iteration,step,configuration,instance_index,instance,seed,cost,time
// with costs and times at full precision (shortest round trip, "Inf"/"-Inf", "NA" for no
// time) and the instance quoted when it holds a comma, a quote or a line break. Each line is
// one write(), so an interrupted race leaves whole lines only.
class ExperimentTable {
 public:
  // Creates (or empties) `path` and writes the header; RaceError naming it otherwise.
  explicit ExperimentTable(const std::string& path);
  ~ExperimentTable();
  ExperimentTable(const ExperimentTable&) = delete;
  ExperimentTable& operator=(const ExperimentTable&) = delete;
  void write(const JournalExperiment& experiment);
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  int fd_ = -1;
};

// Where the experiments table of a journal goes: the journal's name with its extension
// replaced ("out/race.jsonl" -> "out/race.experiments.csv", "out/race" ->
// "out/race.experiments.csv").
std::string experiment_table_path(const std::string& journal_path);

// Appends records to a journal file, each line with its checksum. Thread-safe; each record
// is one write() of one line. The path must be a regular file or nothing (RaceError "PATH: is a
// directory, not a journal file" and the like otherwise).
class JournalWriter {
 public:
  enum class Mode {
    kCreate,    // a new file; RaceError if it exists
    kTruncate,  // a new file, replacing any existing one
    kAppend,    // continue an existing file (created if missing); a cut-short last line
                // is removed first so the next record starts on a line of its own, and the
                // chain goes on from the last line (a journal without checksums stays so)
  };
  // `sync` = fsync after every record (slower; survives a power loss, not just a kill).
  JournalWriter(const std::string& path, Mode mode, bool sync = false);
  ~JournalWriter();
  JournalWriter(const JournalWriter&) = delete;
  JournalWriter& operator=(const JournalWriter&) = delete;

  void write(const JournalHeader& header);
  void write(const JournalExperiment& experiment);
  void write(const JournalIteration& iteration);
  const std::string& path() const { return path_; }
  bool checksums() const { return checksums_; }
  // Every experiment written from now on also goes to `table` (null: none), in the same
  // order as in the journal. `table` must outlive the writer's use of it.
  void mirror_to(ExperimentTable* table) { mirror_ = table; }

 private:
  void continue_journal();  // kAppend: mends a cut-short last line, picks up the chain
  void write_line(const std::string& record, const JournalExperiment* mirrored = nullptr);
  std::string path_;
  ExperimentTable* mirror_ = nullptr;
  int fd_ = -1;
  bool sync_ = false;
  bool checksums_ = true;    // false: continuing a journal written before checksums
  std::uint64_t chain_ = 0;  // the checksum of the last line written
  std::mutex mutex_;
};

// Answers experiments already in a journal without running them (matched by command line,
// instance index, seed and, under capping, the bound); runs the others with the wrapped evaluator
// and appends each to the journal as soon as it finishes (at once when the wrapped evaluator
// streams results, e.g. ProcessEvaluator; after its batch otherwise). A NaN cost is passed on (the
// race stops on it) but not journaled, so a resume runs that experiment again. With an evaluator
// that scores a step's experiments again (a targetEvaluator: reevaluates()), every score is
// journaled with the iteration and step that gave it and answered only at that position, a
// step at a time: a step the journal holds in part runs again whole (docs/journals.md). Both
// references must outlive this.
class JournalEvaluator final : public StreamingEvaluator {
 public:
  JournalEvaluator(Evaluator& inner, JournalWriter& writer,
                   const std::vector<JournalExperiment>& known = {});

  // The iteration and race step written with the next experiments.
  void set_position(int iteration, int step) {
    iteration_ = iteration;
    step_ = step;
  }
  using StreamingEvaluator::evaluate;
  std::vector<Result> evaluate(const std::vector<Experiment>& batch,
                               const Listener& on_result) override;

  bool reevaluates() const override { return inner_.reevaluates(); }

  std::size_t answered_from_journal() const { return answered_; }
  std::size_t run() const { return run_; }

 private:
  // Command line, instance index, seed and (under capping) the bound; with an evaluator that
  // scores again (a targetEvaluator), first the iteration and step that scored it, 0 and 0
  // otherwise.
  using Key = std::tuple<int, int, std::string, int, std::uint32_t, std::optional<double>>;
  Key key(const std::string& command_line, int instance_index, std::uint32_t seed,
          std::optional<double> bound, int iteration, int step) const;
  Evaluator& inner_;
  JournalWriter& writer_;
  bool by_position_ = false;  // inner_.reevaluates()
  std::map<Key, Result> known_;
  int iteration_ = 0, step_ = 0;
  std::size_t answered_ = 0, run_ = 0;
};

}  // namespace automode::race
