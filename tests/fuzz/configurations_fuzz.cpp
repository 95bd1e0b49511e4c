// irace configurations files through race::parse_configurations, against the Vanilla space
// (grammar/vanilla.txt) and a forbidden rule. Every row that reads must be a configuration of
// the space (each active parameter set, each inactive one NA, numbers within their domains),
// and writing the rows again gives a file that reads back to rows printing the same command
// lines. race::RaceError is the expected rejection. docs/fuzzing.md lists every target.
#include <string>

#include "race/error.hpp"
#include "race/parameters.hpp"
#include "race/sampler.hpp"
#include "tests/fuzz/fuzz_support.hpp"
#include "tests/fuzz/race_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace automode;
  static const race::ParameterSpace space =
      race::read_parameters(std::string(AUTOMODE_SOURCE_DIR) + "/grammar/vanilla.txt");
  static const race::Forbidden forbidden =
      race::parse_forbidden("NumStates == 1 & S0 == \"5\"\n", "forbidden.txt", space);
  race::ConfigurationsFile file;
  try {
    file = race::parse_configurations(fuzz::text_of(data, size), "fuzz-configurations.txt",
                                      space, forbidden);
  } catch (const race::RaceError&) {
    return 0;
  }
  fuzz::require(file.lines.size() == file.configurations.size(), "configurations",
                "one line number per row");
  for (const race::Configuration& c : file.configurations) {
    fuzz::require(c.size() == space.size(), "configurations", "a row of the wrong width");
    for (std::size_t p = 0; p < space.size(); ++p) {
      const bool active = space.is_active(c, p);
      fuzz::require(active != c[p].na, "configurations",
                    space[p].name + (active ? " is active but NA" : " is inactive but set"));
      if (active && space[p].is_numeric()) {
        const race::Domain d = space.domain(c, p);
        fuzz::require(!d.na && d.lower <= c[p].number && c[p].number <= d.upper,
                      "configurations", space[p].name + " outside its domain");
      }
    }
  }
  const auto text = fuzz::configurations_text(space, file.configurations);
  if (!text) return 0;
  race::ConfigurationsFile again;
  try {
    again = race::parse_configurations(*text, "again.txt", space, forbidden);
  } catch (const race::RaceError& e) {
    fuzz::broken("configurations", "rows written again do not read: " + std::string(e.what()));
  }
  fuzz::require(again.configurations.size() == file.configurations.size() &&
                    again.forbidden == file.forbidden,
                "configurations", "rows written again read back differently");
  for (std::size_t i = 0; i < file.configurations.size(); ++i) {
    fuzz::require(fuzz::same_command_values(space, again.configurations[i], file.configurations[i]),
                  "configurations", "row " + std::to_string(i + 1) + " reads back different");
  }
  return 0;
}
