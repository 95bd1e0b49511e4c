// Race journals (docs/journals.md) through race::parse_journal, as `automode race --resume`
// reads them: JSON lines, with or without the hash chain. A journal that parses is written
// again with race::JournalWriter (new checksums) into a per-process scratch folder and read
// back with race::read_journal: the header, every experiment and every iteration record must
// come back equal. race::RaceError is the expected rejection.
#include <cmath>
#include <string>

#include "race/error.hpp"
#include "race/journal.hpp"
#include "tests/fuzz/fuzz_support.hpp"

namespace {

bool same_cost(double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); }

bool same(const automode::race::JournalExperiment& a, const automode::race::JournalExperiment& b) {
  return a.configuration_id == b.configuration_id && a.command_line == b.command_line &&
         a.instance_index == b.instance_index && a.instance == b.instance && a.seed == b.seed &&
         same_cost(a.result.cost, b.result.cost) && a.result.time.has_value() == b.result.time.has_value() &&
         (!a.result.time || same_cost(*a.result.time, *b.result.time)) &&
         a.iteration == b.iteration && a.step == b.step;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace automode;
  race::Journal journal;
  try {
    journal = race::parse_journal(std::string(fuzz::text_of(data, size)), "fuzz.journal");
  } catch (const race::RaceError&) {
    return 0;
  }
  for (const race::JournalExperiment& e : journal.experiments) {
    fuzz::require(!std::isnan(e.result.cost), "journal", "a NaN cost was read");
  }
  static const std::string path = fuzz::scratch_dir() + "/again.journal";
  try {
    race::JournalWriter writer(path, race::JournalWriter::Mode::kTruncate);
    if (journal.header) writer.write(*journal.header);
    for (const auto& e : journal.experiments) writer.write(e);
    for (const auto& i : journal.iterations) writer.write(i);
  } catch (const race::RaceError& e) {
    fuzz::broken("journal", "a journal that was read cannot be written: " + std::string(e.what()));
  }
  race::Journal again;
  try {
    again = race::read_journal(path);
  } catch (const race::RaceError& e) {
    fuzz::broken("journal", "a journal written again does not read: " + std::string(e.what()));
  }
  fuzz::require(again.checksums && !again.truncated_tail, "journal", "rewritten without chain");
  fuzz::require(again.header == journal.header, "journal", "the header changed");
  fuzz::require(again.iterations.size() == journal.iterations.size(), "journal", "iterations");
  for (std::size_t i = 0; i < journal.iterations.size(); ++i) {
    const auto& a = journal.iterations[i];
    const auto& b = again.iterations[i];
    bool means = a.elite_means.size() == b.elite_means.size();
    for (std::size_t k = 0; means && k < a.elite_means.size(); ++k) {
      means = same_cost(a.elite_means[k], b.elite_means[k]);
    }
    fuzz::require(a.iteration == b.iteration && a.elites == b.elites &&
                      a.experiments_used == b.experiments_used && means,
                  "journal", "iteration record " + std::to_string(i + 1) + " changed");
  }
  fuzz::require(again.experiments.size() == journal.experiments.size(), "journal", "experiments");
  for (std::size_t i = 0; i < journal.experiments.size(); ++i) {
    fuzz::require(same(journal.experiments[i], again.experiments[i]), "journal",
                  "experiment record " + std::to_string(i + 1) + " changed");
  }
  return 0;
}
