// irace parameter files (docs/fuzzing.md lists every target) through race::parse_parameters,
// as `automode race` reads them. A space that parses must: order every parameter once in its
// hierarchy, after the parameters it depends on; sample a configuration (conditions and
// dependent domains evaluated) or refuse with RaceError; print that configuration as a command
// line; and write it to a configurations file that reads back to a configuration printing the same
// command line.
// race::RaceError is the expected rejection.
#include <algorithm>
#include <string>

#include "race/error.hpp"
#include "race/parameters.hpp"
#include "race/random.hpp"
#include "race/sampler.hpp"
#include "tests/fuzz/fuzz_support.hpp"
#include "tests/fuzz/race_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace automode;
  race::ParameterSpace space;
  try {
    space = race::parse_parameters(fuzz::text_of(data, size), "fuzz.txt");
  } catch (const race::RaceError&) {
    return 0;
  }
  const auto& order = space.hierarchy();
  fuzz::require(order.size() == space.size(), "parameters", "hierarchy size != parameter count");
  std::vector<bool> seen(space.size(), false);
  for (const std::size_t p : order) {
    fuzz::require(p < space.size() && !seen[p], "parameters", "hierarchy repeats a parameter");
    for (const std::size_t d : space[p].depends) {
      fuzz::require(d < space.size() && seen[d], "parameters",
                    "a parameter is sampled before one it depends on");
    }
    seen[p] = true;
  }
  for (std::size_t p = 0; p < space.size(); ++p) {
    fuzz::require(space.find(space[p].name) == p, "parameters", "find() misses " + space[p].name);
  }
  race::Configuration config;
  try {
    race::Random rng(1);
    config = race::sample_uniform(space, race::Forbidden{}, rng);
    (void)space.command_line(config);
  } catch (const race::RaceError&) {
    return 0;  // e.g. a dependent domain that is empty for this draw
  }
  // Known, not fixed (docs/fuzzing.md): a parameter whose condition holds but whose dependent
  // domain names an inactive parameter is sampled as NA, which parse_configurations refuses
  // ("is active but its value is NA"). Such spaces are skipped until the rule is settled.
  for (std::size_t p = 0; p < space.size(); ++p) {
    if (config[p].na && space.is_active(config, p)) return 0;
  }
  const auto text = fuzz::configurations_text(space, {config});
  if (!text) return 0;
  race::ConfigurationsFile file;
  try {
    file = race::parse_configurations(*text, "fuzz-configurations.txt", space);
  } catch (const race::RaceError& e) {
    fuzz::broken("parameters", "a sampled configuration does not read back: " +
                                   std::string(e.what()) + "\n" + *text);
  }
  fuzz::require(file.configurations.size() == 1 &&
                    fuzz::same_command_values(space, file.configurations[0], config),
                "parameters", "a sampled configuration reads back different:\n" + *text);
  return 0;
}
