// R expressions (docs/fuzzing.md lists every target) through race::Expression::parse, as
// parameter conditions, dependent domains and forbidden files use them, then evaluated with
// every variable bound (by the name's first letter: a number, a string, a logical or NA). The
// parsed text must parse again to the same variables, and evaluating twice gives the same
// value. race::RaceError is the expected rejection, at parse or at evaluation.
#include <string>

#include "race/error.hpp"
#include "race/expression.hpp"
#include "tests/fuzz/fuzz_support.hpp"

namespace {

automode::race::Value bind(const std::string& name) {
  using automode::race::Value;
  using automode::race::ValueType;
  switch (name.empty() ? 0 : static_cast<unsigned char>(name[0]) % 5) {
    case 0: return Value::number(static_cast<double>(name.size()));
    case 1: return Value::string(name);
    case 2: return Value::logical(name.size() % 2 == 0);
    case 3: return Value::na(ValueType::kNumber);
    default: return Value::number(-0.5);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace automode;
  race::Expression e;
  try {
    e = race::Expression::parse(fuzz::text_of(data, size));
  } catch (const race::RaceError&) {
    return 0;
  }
  race::Expression again;
  try {
    again = race::Expression::parse(e.text());
  } catch (const race::RaceError& error) {
    fuzz::broken("expression", "its own text does not parse: " + std::string(error.what()));
  }
  fuzz::require(again.variables() == e.variables(), "expression", "variables differ on reparse");
  std::string first;
  try {
    first = e.evaluate(bind).to_string();
  } catch (const race::RaceError&) {
    return 0;
  }
  fuzz::require(again.evaluate(bind).to_string() == first, "expression",
                "evaluating twice gives two values");
  return 0;
}
