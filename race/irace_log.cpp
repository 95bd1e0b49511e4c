#include "race/irace_log.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <optional>

#include "race/error.hpp"
#include "race/race.hpp"

namespace automode::race {

namespace {

using RValue = rdata::Value;
using Names = std::vector<std::optional<std::string>>;

Names names_of(const ParameterSpace& space) {
  Names names;
  for (const Parameter& p : space.parameters()) names.push_back(p.name);
  return names;
}

RValue named(RValue v, const Names& names) {
  return std::move(v).with("names", rdata::strings(names));
}

RValue strings_of(const std::vector<std::string>& v) {
  return rdata::strings({v.begin(), v.end()});
}

double or_na(const std::optional<double>& x) { return x ? *x : rdata::na_real(); }

const char* type_letter(ParameterType t) {
  switch (t) {
    case ParameterType::kCategorical:
      return "c";
    case ParameterType::kOrdinal:
      return "o";
    case ParameterType::kInteger:
      return "i";
    case ParameterType::kReal:
      break;
  }
  return "r";
}

RValue bound_to_r(const Bound& b) {
  return b.expression ? b.expression->to_r() : rdata::real(b.value);
}

// irace's testType as checkScenario stores it.
std::string r_test_type(const std::string& name) {
  if (name == "t-test" || name == "t.none") return "t.none";
  if (name == "t-test-holm" || name == "t.holm") return "t.holm";
  if (name == "t-test-bonferroni" || name == "t.bonferroni") return "t.bonferroni";
  return "friedman";
}

RValue scenario_of_run(const Scenario& s, const std::vector<std::string>& instances,
                       std::uint64_t seed) {
  std::vector<std::pair<std::string, RValue>> items;
  items.emplace_back(
      "scenarioFile",
      rdata::string(s.scenario_file.empty() ? ""
                                            : std::filesystem::absolute(s.scenario_file).string()));
  for (const ScenarioValue& v : scenario_values(s)) {
    // irace keeps no NULL option: targetEvaluator only when set; forbiddenExps is internal.
    if (v.name == "forbiddenExps" || (v.name == "targetEvaluator" && v.text.empty())) continue;
    // Without capping irace drops a boundMax <= 0.
    if (v.name == "boundMax" && !s.capping && s.bound_max <= 0) continue;
    if (v.name == "seed") {
      items.emplace_back("seed", rdata::real(static_cast<double>(seed)));
    } else if (v.name == "softRestartThreshold") {
      items.emplace_back(v.name, rdata::real(s.effective_soft_restart_threshold()));
    } else if (v.name == "testType") {
      items.emplace_back("testType", rdata::string(r_test_type(v.text)));
    } else if (v.kind == ScenarioValue::Kind::kString) {
      items.emplace_back(v.name, rdata::string(v.text));
    } else if (v.kind == ScenarioValue::Kind::kLogical) {
      items.emplace_back(v.name, rdata::logical(v.logical));
    } else {
      items.emplace_back(v.name, rdata::real(v.na ? rdata::na_real() : v.number));
    }
  }
  items.emplace_back("targetRunnerData", rdata::string(""));
  items.emplace_back("instances", strings_of(instances));
  return rdata::named_list(std::move(items));
}

RValue configurations_frame(const ParameterSpace& space, const std::vector<Candidate>& all) {
  std::vector<std::pair<std::string, RValue>> columns;
  std::vector<double> ids, parents;
  for (const Candidate& c : all) {
    ids.push_back(c.id);
    parents.push_back(c.parent > 0 ? c.parent : rdata::na_real());
  }
  columns.emplace_back(".ID.", rdata::reals(ids));
  for (std::size_t p = 0; p < space.size(); ++p) {
    if (space[p].is_numeric()) {
      std::vector<double> v;
      for (const Candidate& c : all)
        v.push_back(c.configuration[p].na ? rdata::na_real() : c.configuration[p].number);
      columns.emplace_back(space[p].name, rdata::reals(v));
    } else {
      Names v;
      for (const Candidate& c : all)
        v.push_back(c.configuration[p].na ? std::nullopt
                                          : std::optional<std::string>(c.configuration[p].string));
      columns.emplace_back(space[p].name, rdata::strings(v));
    }
  }
  columns.emplace_back(".PARENT.", rdata::reals(parents));
  return rdata::data_frame(std::move(columns));
}

RValue experiments_matrix(const IteratedRaceResult& r) {
  const std::size_t rows = r.costs.size(), cols = r.configurations.size();
  std::vector<double> v(rows * cols, rdata::na_real());
  for (std::size_t p = 0; p < rows; ++p)
    for (std::size_t c = 0; c < cols && c < r.costs[p].size(); ++c)
      if (!std::isnan(r.costs[p][c])) v[c * rows + p] = r.costs[p][c];
  Names row_names, col_names;
  for (std::size_t p = 0; p < rows; ++p) row_names.push_back(std::to_string(p + 1));
  for (std::size_t c = 0; c < cols; ++c) col_names.push_back(std::to_string(c + 1));
  return rdata::matrix(rdata::reals(std::move(v)), static_cast<int>(rows), static_cast<int>(cols),
                       row_names, col_names);
}

RValue experiment_log(const Scenario& s, const IteratedRaceResult& r) {
  const std::vector<LoggedExperiment>& log = r.experiment_log;
  const std::size_t n = log.size();
  std::vector<double> v(n * 5);
  for (std::size_t k = 0; k < n; ++k) {
    const LoggedExperiment& e = log[k];
    v[k] = e.iteration;
    v[n + k] = static_cast<double>(e.pair + 1);
    v[2 * n + k] = e.configuration_id;
    v[3 * n + k] = or_na(e.time);
    v[4 * n + k] = e.bound           ? *e.bound
                   : s.bound_max > 0 ? static_cast<double>(s.bound_max)
                                     : rdata::na_real();
  }
  RValue m = rdata::reals(std::move(v)).with("dim", rdata::integers({static_cast<int>(n), 5}));
  return std::move(m).with(
      "dimnames", rdata::list({rdata::null(), rdata::strings({"iteration", "instance",
                                                              "configuration", "time", "bound"})}));
}

RValue state_list(const IraceLogInput& in) {
  const IteratedRaceResult& r = *in.result;
  double time_used = 0.0, bound_estimate = rdata::na_real();
  std::int64_t remaining = in.scenario->max_experiments - r.experiments;
  if (!r.iterations.empty() && in.scenario->max_time > 0) {
    time_used = r.iterations.back().time_used;
    bound_estimate = r.iterations.back().bound_estimate;
    remaining = r.iterations.back().remaining;
  }
  return rdata::named_list(
      {{"experimentsUsedSoFar", rdata::real(static_cast<double>(r.experiments))},
       {"indexIteration", rdata::real(static_cast<double>(r.iterations.size() + 1))},
       {"nbIterations", rdata::real(r.plan.n_iterations)},
       {"minSurvival", rdata::real(r.plan.min_survivors)},
       {"remainingBudget", rdata::real(static_cast<double>(remaining))},
       {"timeUsed", rdata::real(time_used)},
       {"boundEstimate", rdata::real(bound_estimate)},
       {"rejectedIDs",
        r.rejected.empty() ? rdata::null() : rdata::reals({r.rejected.begin(), r.rejected.end()})},
       {"completed", rdata::string(r.stop_reason)},
       {"elapsed", rdata::reals({rdata::na_real(), rdata::na_real(), in.elapsed})
                       .with("names", rdata::strings({"user", "system", "wallclock"}))}});
}

}  // namespace

RValue irace_scenario(const Scenario& scenario, const std::vector<std::string>& instances,
                      std::uint64_t seed) {
  return scenario_of_run(scenario, instances, seed);
}

RValue irace_configurations(const ParameterSpace& space, const std::vector<Candidate>& all) {
  return configurations_frame(space, all);
}

RValue irace_parameters(const ParameterSpace& space) {
  const Names names = names_of(space);
  std::vector<std::string> types, switches;
  std::vector<RValue> domain, transform, depends;
  std::vector<int> fixed, dependent;
  std::vector<double> hierarchy;
  int n_fixed = 0;
  for (const Parameter& p : space.parameters()) {
    types.push_back(type_letter(p.type));
    switches.push_back(p.label);
    if (!p.is_numeric()) {
      domain.push_back(strings_of(p.values));
    } else if (p.is_dependent()) {
      domain.push_back(rdata::expression({bound_to_r(p.lower), bound_to_r(p.upper)}));
    } else {
      domain.push_back(rdata::reals({p.lower.value, p.upper.value}));
    }
    if (p.log) {
      const double upper = p.type == ParameterType::kInteger ? p.upper.value + 1 : p.upper.value;
      transform.push_back(rdata::string("log")
                              .with("lower", rdata::real(std::log(p.lower.value)))
                              .with("upper", rdata::real(std::log(upper))));
    } else {
      transform.push_back(rdata::string(""));
    }
    fixed.push_back(p.fixed ? 1 : 0);
    n_fixed += p.fixed ? 1 : 0;
    dependent.push_back(p.is_dependent() ? 1 : 0);
    // irace: the domain's variables, then the condition's, without duplicates.
    std::vector<std::string> vars;
    auto add = [&](const std::vector<std::string>& more) {
      for (const std::string& v : more)
        if (std::find(vars.begin(), vars.end(), v) == vars.end()) vars.push_back(v);
    };
    if (p.lower.expression) add(p.lower.expression->variables());
    if (p.upper.expression) add(p.upper.expression->variables());
    if (p.condition) add(p.condition->variables());
    depends.push_back(strings_of(vars));
    hierarchy.push_back(p.level);
  }
  // Conditions in hierarchy order (irace's conditions[order(hierarchyLevel)]).
  std::vector<RValue> conditions;
  Names condition_names;
  for (std::size_t k : space.hierarchy()) {
    const Parameter& p = space[k];
    conditions.push_back(p.condition ? rdata::expression({p.condition->to_r()})
                                     : rdata::logical(true));
    condition_names.push_back(p.name);
  }
  const int n = static_cast<int>(space.size());
  return rdata::named_list(
      {{"names", rdata::strings(names)},
       {"types", named(strings_of(types), names)},
       {"switches", named(strings_of(switches), names)},
       {"domain", named(rdata::list(std::move(domain)), names)},
       {"conditions", named(rdata::list(std::move(conditions)), condition_names)},
       {"isFixed", named(rdata::logicals(fixed), names)},
       {"transform", named(rdata::list(std::move(transform)), names)},
       {"isDependent", named(rdata::logicals(dependent), names)},
       {"depends", named(rdata::list(std::move(depends)), names)},
       {"hierarchy", named(rdata::reals(hierarchy), names)},
       {"nbParameters", rdata::integers({n})},
       {"nbFixed", rdata::integers({n_fixed})},
       {"nbVariable", rdata::integers({n - n_fixed})}});
}

RValue irace_results(const IraceLogInput& in) {
  const IteratedRaceResult& r = *in.result;
  std::vector<RValue> all_elites;
  std::vector<double> iteration_elites;
  std::vector<int> soft_restarts;
  for (const IterationRecord& it : r.iterations) {
    all_elites.push_back(rdata::reals({it.elites.begin(), it.elites.end()}));
    iteration_elites.push_back(it.elites.empty() ? rdata::na_real() : it.elites.front());
    soft_restarts.push_back(it.soft_restart ? 1 : 0);
  }
  return rdata::named_list(
      {{"scenario", scenario_of_run(*in.scenario, *in.instances, in.seed)},
       {"irace.version", rdata::string("3.5")},
       {"parameters", irace_parameters(*in.space)},
       {"allElites", rdata::list(std::move(all_elites))},
       {"experiments", experiments_matrix(r)},
       {"experimentLog", experiment_log(*in.scenario, r)},
       {"state", state_list(in)},
       {"allConfigurations", configurations_frame(*in.space, r.configurations)},
       {"softRestart", rdata::logicals(soft_restarts)},
       {"iterationElites", rdata::reals(iteration_elites)}});
}

std::string irace_log_file(const IraceLogInput& input) {
  return rdata::rdata_file({{"iraceResults", irace_results(input)}});
}

namespace {

[[noreturn]] void log_error(const std::string& path, const std::string& what) {
  throw RaceError(path + ": " + what);
}

const RValue& field(const RValue& list, const std::string& name, const std::string& path,
                    const std::string& where) {
  const RValue* v = list.find(name);
  if (v == nullptr) log_error(path, where + " has no " + name + " (not an irace log?)");
  return *v;
}

// The text apply_override reads for one scenario value; nullopt for NULL or a value of
// another shape (several elements, a list).
std::optional<std::string> override_text(const RValue& v) {
  if (v.size() != 1) return std::nullopt;
  switch (v.type) {
    case rdata::Type::kString:
      return v.strings[0] ? *v.strings[0] : std::string("NA");
    case rdata::Type::kLogical:
      return v.ints[0] == rdata::kNaInteger ? "NA" : v.ints[0] != 0 ? "TRUE" : "FALSE";
    case rdata::Type::kInteger:
      return v.ints[0] == rdata::kNaInteger ? std::string("NA") : std::to_string(v.ints[0]);
    case rdata::Type::kReal:
      if (rdata::is_na_real(v.reals[0]) || std::isnan(v.reals[0])) return "NA";
      return rdata::deparse(v);
    default:
      return std::nullopt;
  }
}

// scenario files name testType as irace's documentation does; checkScenario stores R's names.
std::string scenario_test_type(const std::string& r_name) {
  if (r_name == "t.none") return "t-test";
  if (r_name == "t.holm") return "t-test-holm";
  if (r_name == "t.bonferroni") return "t-test-bonferroni";
  return "F-test";
}

Scenario scenario_of(const RValue& list, const std::string& path) {
  Scenario s;
  // Options R keeps as R objects, or that ablation sets itself.
  static const std::vector<std::string> kSkipped = {"logFile", "instances", "targetRunnerData",
                                                    "forbiddenExps", "recoveryFile"};
  for (const ScenarioFlag& f : scenario_flag_table()) {
    if (std::find(kSkipped.begin(), kSkipped.end(), f.name) != kSkipped.end()) continue;
    const RValue* v = list.find(f.name);
    if (v == nullptr || v->type == rdata::Type::kNull) continue;
    std::optional<std::string> text = override_text(*v);
    if (!text) log_error(path, "scenario$" + f.name + " is not one value");
    if (f.name == "testType") text = scenario_test_type(*text);
    try {
      apply_override(s, f.flag, *text);
    } catch (const RaceError& e) {
      log_error(path, "scenario$" + f.name + ": " + e.what());
    }
  }
  if (const RValue* file = list.find("scenarioFile");
      file != nullptr && file->size() == 1 && file->type == rdata::Type::kString)
    s.scenario_file = file->strings[0].value_or("");
  s.log_file.clear();
  s.overrides.clear();  // set from the log, not from a command line
  return s;
}

std::string quoted_text(const std::string& text) { return rdata::deparse(rdata::string(text)); }

// The parameters list as an irace parameter file: one `name "switch" type (domain) | condition`
// line per parameter, in the list's order.
std::string parameter_file_of(const RValue& p, const std::string& path) {
  const std::string where = "parameters";
  const RValue& names = field(p, "names", path, where);
  const RValue& types = field(p, "types", path, where);
  const RValue& switches = field(p, "switches", path, where);
  const RValue& domain = field(p, "domain", path, where);
  const RValue& conditions = field(p, "conditions", path, where);
  const RValue* transform = p.find("transform");
  if (names.type != rdata::Type::kString || types.type != rdata::Type::kString ||
      switches.type != rdata::Type::kString || domain.type != rdata::Type::kList ||
      conditions.type != rdata::Type::kList || types.size() != names.size() ||
      switches.size() != names.size() || domain.size() != names.size())
    log_error(path, "parameters: names, types, switches and domain do not match");
  std::string text;
  for (std::size_t k = 0; k < names.size(); ++k) {
    const std::string name = names.strings[k].value_or("");
    std::string type = types.strings[k].value_or("");
    if (transform != nullptr && transform->type == rdata::Type::kList) {
      const RValue* t = transform->find(name);
      if (t != nullptr && t->type == rdata::Type::kString && t->size() == 1 &&
          t->strings[0] == "log")
        type += ",log";
    }
    const RValue& d = domain.items[k];
    std::vector<std::string> bounds;
    for (std::size_t i = 0; i < d.size(); ++i) {
      if (d.type == rdata::Type::kString) {
        bounds.push_back(quoted_text(d.strings[i].value_or("NA")));
      } else if (d.type == rdata::Type::kReal || d.type == rdata::Type::kInteger) {
        bounds.push_back(rdata::deparse(
            d.type == rdata::Type::kReal ? rdata::real(d.reals[i]) : rdata::integers({d.ints[i]})));
      } else if (d.type == rdata::Type::kExpression || d.type == rdata::Type::kList) {
        const RValue& b = d.items[i];
        bounds.push_back(b.type == rdata::Type::kReal ? rdata::deparse(b)
                                                      : quoted_text(rdata::deparse(b)));
      } else {
        log_error(path, "parameters$domain$" + name + " is not a domain");
      }
    }
    std::string line = name + " " + quoted_text(switches.strings[k].value_or("")) + " " + type +
                       " (" + fmt::format("{}", fmt::join(bounds, ", ")) + ")";
    const RValue* c = conditions.find(name);
    if (c != nullptr && c->type == rdata::Type::kExpression && c->size() == 1)
      line += " | " + rdata::deparse(c->items[0]);
    else if (c != nullptr &&
             !(c->type == rdata::Type::kLogical && c->size() == 1 && c->ints[0] == 1))
      log_error(path, "parameters$conditions$" + name + " is not a condition");
    text += line + "\n";
  }
  return text;
}

// A configuration ID: a whole number from 1 up (RaceError otherwise, NA included).
int id_of(double x, bool na, const std::string& path, const std::string& where) {
  if (na || !(x >= 1 && x <= 2147483647.0) || std::trunc(x) != x)
    log_error(path, where + " holds something other than a configuration ID");
  return static_cast<int>(x);
}

std::vector<Candidate> configurations_of(const RValue& frame, const ParameterSpace& space,
                                         const std::string& path) {
  const RValue& ids = field(frame, ".ID.", path, "allConfigurations");
  const std::size_t rows = ids.size();
  const auto number = [&](const RValue& column, std::size_t row, bool* na) {
    if (column.type == rdata::Type::kReal) {
      *na = std::isnan(column.reals[row]);
      return column.reals[row];
    }
    if (column.type == rdata::Type::kInteger || column.type == rdata::Type::kLogical) {
      *na = column.ints[row] == rdata::kNaInteger;
      return static_cast<double>(column.ints[row]);
    }
    log_error(path, "allConfigurations: a column of numbers holds something else");
  };
  std::vector<Candidate> out(rows);
  for (std::size_t r = 0; r < rows; ++r) {
    bool na = false;
    const double id = number(ids, r, &na);
    out[r].id = id_of(id, na, path, "allConfigurations$.ID.");
    if (const RValue* parent = frame.find(".PARENT.");
        parent != nullptr && parent->size() == rows) {
      const double x = number(*parent, r, &na);
      out[r].parent = na ? 0 : id_of(x, false, path, "allConfigurations$.PARENT.");
    }
    out[r].configuration = space.empty_configuration();
  }
  for (std::size_t p = 0; p < space.size(); ++p) {
    const RValue& column = field(frame, space[p].name, path, "allConfigurations");
    if (column.size() != rows)
      log_error(path, "allConfigurations$" + space[p].name + ": wrong length");
    for (std::size_t r = 0; r < rows; ++r) {
      Scalar& x = out[r].configuration[p];
      if (column.type == rdata::Type::kString) {
        x.na = !column.strings[r].has_value();
        if (!x.na) x.string = *column.strings[r];
        if (!x.na && space[p].is_numeric()) {
          x.na = !r_parse_number(x.string, x.number);
          x.string.clear();
        }
      } else {
        bool na = false;
        const double v = number(column, r, &na);
        x.na = na;
        if (na) continue;
        if (space[p].is_numeric())
          x.number = v;
        else
          x.string = rdata::deparse(rdata::real(v));  // a categorical column R read as numbers
      }
    }
  }
  return out;
}

}  // namespace

namespace {

IraceLog read_log(const std::string& path) {
  std::vector<std::pair<std::string, RValue>> objects;
  try {
    objects = rdata::read_rdata_file(path);
  } catch (const std::runtime_error& e) {
    throw RaceError(e.what());
  }
  const RValue* results = nullptr;
  for (const auto& [name, value] : objects)
    if (name == "iraceResults") results = &value;
  if (results == nullptr || results->type != rdata::Type::kList)
    log_error(path, "holds no iraceResults list (not an irace log)");
  IraceLog log;
  const RValue& scenario = field(*results, "scenario", path, "iraceResults");
  log.scenario = scenario_of(scenario, path);
  const RValue& instances = field(scenario, "instances", path, "scenario");
  if (instances.type != rdata::Type::kString || instances.size() == 0)
    log_error(path, "scenario$instances is not a list of instances");
  for (const auto& i : instances.strings) log.instances.push_back(i.value_or("NA"));
  const std::string text =
      parameter_file_of(field(*results, "parameters", path, "iraceResults"), path);
  log.space = parse_parameters(text, path + " (parameters)", log.scenario.digits);
  log.configurations = configurations_of(field(*results, "allConfigurations", path, "iraceResults"),
                                         log.space, path);
  if (const RValue* elites = results->find("iterationElites"); elites != nullptr) {
    for (std::size_t k = 0; k < elites->size(); ++k) {
      if (elites->type == rdata::Type::kReal && !std::isnan(elites->reals[k]))
        log.iteration_elites.push_back(id_of(elites->reals[k], false, path, "iterationElites"));
      else if (elites->type == rdata::Type::kInteger && elites->ints[k] != rdata::kNaInteger)
        log.iteration_elites.push_back(id_of(elites->ints[k], false, path, "iterationElites"));
    }
  }
  return log;
}

}  // namespace

IraceLog read_irace_log(const std::string& path) {
  try {
    return read_log(path);
  } catch (const RaceError&) {
    throw;
  } catch (const std::exception& e) {
    // A value no parameter file or scenario option could hold (deparse, sizes, ...).
    throw RaceError(path + ": " + e.what());
  }
}

}  // namespace automode::race
