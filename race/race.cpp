#include "race/race.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "race/error.hpp"

namespace automode::race {

TestType parse_test_type(const std::string& name) {
  if (name.empty() || name == "F-test" || name == "friedman") return TestType::kFriedman;
  if (name == "t-test" || name == "t.none") return TestType::kTTest;
  if (name == "t-test-holm" || name == "t.holm") return TestType::kTTestHolm;
  if (name == "t-test-bonferroni" || name == "t.bonferroni") return TestType::kTTestBonferroni;
  throw RaceError(fmt::format("testType '{}' is not one of F-test, t-test, t-test-holm, "
                              "t-test-bonferroni",
                              name));
}

double ResultStore::get(int id, std::size_t pair) const {
  auto it = costs_.find(id);
  if (it == costs_.end() || pair >= it->second.size()) return kNaN;
  return it->second[pair];
}

bool ResultStore::has(int id, std::size_t pair) const { return !std::isnan(get(id, pair)); }

void ResultStore::set(int id, std::size_t pair, double cost) {
  std::vector<double>& v = costs_[id];
  if (v.size() <= pair) v.resize(pair + 1, kNaN);
  v[pair] = cost;
  pairs_used_ = std::max(pairs_used_, pair + 1);
}

double ResultStore::mean(int id, int* n) const {
  double sum = 0.0;
  int count = 0;
  if (auto it = costs_.find(id); it != costs_.end())
    for (double c : it->second)
      if (!std::isnan(c)) {
        sum += c;
        ++count;
      }
  if (n) *n = count;
  return count ? sum / count : kNaN;
}

namespace {

RankingTest ranking_of(TestType t) {
  return t == TestType::kFriedman ? RankingTest::kFriedman : RankingTest::kTTest;
}

PAdjust adjust_of(TestType t) {
  if (t == TestType::kTTestHolm) return PAdjust::kHolm;
  if (t == TestType::kTTestBonferroni) return PAdjust::kBonferroni;
  return PAdjust::kNone;
}

// Columns (indices into `alive`) kept by the test on a complete matrix.
std::vector<std::size_t> test_survivors(const CostMatrix& m, const RaceSettings& s) {
  const double alpha = 1.0 - s.confidence;
  if (s.test == TestType::kFriedman) {
    if (m.cols() == 2) {
      const TwoColumnResult r = compare_two(m.column(0), m.column(1), alpha);
      if (r.discarded < 0) return {0, 1};
      return {static_cast<std::size_t>(1 - r.discarded)};
    }
    return friedman_test(m, alpha).survivors;
  }
  return t_test_race(m, alpha, adjust_of(s.test)).survivors;
}

}  // namespace

RaceOutcome run_race(const RaceSettings& settings, const std::vector<std::size_t>& rows,
                     const std::vector<const Candidate*>& candidates,
                     const std::vector<bool>& elite, ResultStore& store,
                     const RaceContext& context,
                     const std::function<void(const RaceStep&)>& on_step) {
  const std::size_t n = candidates.size();
  std::vector<bool> alive(n, true);
  // Protection of elites: the number of this race's rows where they already have a result.
  std::vector<int> protection(n, 0);
  for (std::size_t c = 0; c < n; ++c)
    if (elite[c])
      for (std::size_t r : rows)
        if (store.has(candidates[c]->id, r)) ++protection[c];

  RaceOutcome out;
  int no_elimination = 0;
  auto alive_columns = [&] {
    std::vector<std::size_t> cols;
    for (std::size_t c = 0; c < n; ++c)
      if (alive[c]) cols.push_back(c);
    return cols;
  };
  auto matrix = [&](std::size_t n_rows, const std::vector<std::size_t>& cols) {
    CostMatrix m(n_rows, cols.size());
    for (std::size_t r = 0; r < n_rows; ++r)
      for (std::size_t k = 0; k < cols.size(); ++k)
        m(r, k) = store.get(candidates[cols[k]]->id, rows[r]);
    return m;
  };

  std::size_t t = 0;  // rows completed
  out.stop = "no more instances";
  for (; t < rows.size(); ++t) {
    const std::size_t step = t + 1;
    const std::size_t pair = rows[t];
    std::vector<std::size_t> cols = alive_columns();
    std::vector<std::size_t> to_run;
    for (std::size_t c : cols)
      if (!store.has(candidates[c]->id, pair)) to_run.push_back(c);

    if (step > static_cast<std::size_t>(settings.first_test)) {
      // In elitist races the stops wait until the old pairs have all been reached.
      bool old_ahead = false;
      for (std::size_t r = t; r < rows.size() && !old_ahead; ++r)
        for (std::size_t c : cols)
          if (elite[c] && store.has(candidates[c]->id, rows[r]) && protection[c] > 0) {
            old_ahead = true;
            break;
          }
      if (!old_ahead) {
        if (cols.size() <= static_cast<std::size_t>(settings.min_survivors)) {
          out.stop = "minimum survivors reached";
          break;
        }
        if ((step - 1) % static_cast<std::size_t>(settings.each_test) == 0 &&
            out.experiments + static_cast<std::int64_t>(to_run.size()) * settings.each_test >
                settings.max_experiments) {
          out.stop = "budget of the race reached";
          break;
        }
        if (settings.elitist && settings.elitist_limit > 0 &&
            no_elimination >= settings.elitist_limit) {
          out.stop = "elitist limit reached";
          break;
        }
      }
    }
    // Never exceed the budget, whatever the settings.
    if (out.experiments + static_cast<std::int64_t>(to_run.size()) > settings.max_experiments) {
      out.stop = "budget of the race reached";
      break;
    }

    // Run the alive configurations lacking a result on this pair (with a re-evaluating
    // evaluator, all alive ones, when any lacks it).
    std::vector<Experiment> batch;
    std::vector<Rejection> rejected;
    const bool all_alive = context.evaluator->reevaluates() && !to_run.empty();
    const std::vector<std::size_t>& batch_cols = all_alive ? cols : to_run;
    batch.reserve(batch_cols.size());
    const InstanceSeed& is = (*context.pairs)[pair];
    for (std::size_t c : batch_cols) {
      Experiment e;
      e.known = all_alive && store.has(candidates[c]->id, pair);
      e.configuration_id = candidates[c]->id;
      e.instance_index = is.instance + 1;
      e.instance = (*context.instances)[static_cast<std::size_t>(is.instance)];
      e.seed = is.seed;
      e.configuration = &candidates[c]->configuration;
      e.command_line = context.space->command_line(candidates[c]->configuration);
      batch.push_back(std::move(e));
    }
    if (!batch.empty()) {
      const std::vector<Result> results = context.evaluator->evaluate(batch);
      if (results.size() != batch.size())
        throw RaceError(fmt::format("the evaluator returned {} results for {} experiments",
                                    results.size(), batch.size()));
      for (std::size_t k = 0; k < batch.size(); ++k) {
        const double cost = results[k].cost;
        if (std::isnan(cost))
          throw RaceError(fmt::format("configuration {} on instance {}: the cost is not a number",
                                      batch[k].configuration_id, batch[k].instance));
        store.set(batch[k].configuration_id, pair, cost);
        if (!batch[k].known && results[k].time) out.times.push_back(*results[k].time);
        if (std::isinf(cost)) {
          alive[batch_cols[k]] = false;
          out.rejected.push_back(batch[k].configuration_id);
          rejected.push_back({batch[k].configuration_id, batch[k].instance_index, batch[k].instance,
                              batch[k].seed, cost});
        }
      }
    }
    out.experiments += static_cast<std::int64_t>(to_run.size());
    for (std::size_t c : cols)
      if (elite[c] && protection[c] > 0 &&
          std::find(to_run.begin(), to_run.end(), c) == to_run.end())
        --protection[c];

    cols = alive_columns();
    RaceStep report;
    report.step = static_cast<int>(step);
    report.pair = pair;
    report.run = static_cast<int>(to_run.size());
    report.rejected = std::move(rejected);
    if (cols.empty()) {
      out.stop = "all configurations rejected";
      t = t + 1;
      report.experiments = out.experiments;
      if (on_step) on_step(report);
      break;
    }
    const bool all_elites_known = batch.empty();
    if (step >= static_cast<std::size_t>(settings.first_test) &&
        step % static_cast<std::size_t>(settings.each_test) == 0 && cols.size() > 1) {
      const std::vector<std::size_t> kept = test_survivors(matrix(step, cols), settings);
      std::vector<bool> keep(cols.size(), false);
      for (std::size_t k : kept) keep[k] = true;
      bool discarded = false, saved = false, any_protected = false;
      for (std::size_t k = 0; k < cols.size(); ++k) {
        const bool prot = elite[cols[k]] && protection[cols[k]] > 0;
        any_protected = any_protected || prot;
        if (keep[k]) continue;
        if (prot) {
          saved = true;
        } else {
          alive[cols[k]] = false;
          discarded = true;
        }
      }
      report.marker = discarded ? '-' : saved ? '!' : '=';
      if (discarded) {
        no_elimination = 0;
      } else if (step > static_cast<std::size_t>(settings.first_test) && !any_protected) {
        ++no_elimination;
      }
    }
    if (all_elites_known && report.marker == 'x') report.marker = '.';
    cols = alive_columns();
    const std::vector<std::size_t> order =
        final_order(matrix(step, cols), ranking_of(settings.test));
    const std::size_t best = cols[order.front()];
    double sum = 0.0;
    for (std::size_t r = 0; r <= t; ++r) sum += store.get(candidates[best]->id, rows[r]);
    report.alive = static_cast<int>(cols.size());
    report.best_id = candidates[best]->id;
    report.best_mean = sum / static_cast<double>(step);
    report.experiments = out.experiments;
    if (on_step) on_step(report);
  }
  out.steps = static_cast<int>(t);

  // Final ranking of the survivors over the rows that have any of their results.
  const std::vector<std::size_t> cols = alive_columns();
  if (!cols.empty()) {
    std::vector<std::size_t> used_rows;
    for (std::size_t r = 0; r < rows.size(); ++r)
      for (std::size_t c : cols)
        if (store.has(candidates[c]->id, rows[r])) {
          used_rows.push_back(r);
          break;
        }
    CostMatrix m(used_rows.size(), cols.size());
    for (std::size_t r = 0; r < used_rows.size(); ++r)
      for (std::size_t k = 0; k < cols.size(); ++k)
        m(r, k) = store.get(candidates[cols[k]]->id, rows[used_rows[r]]);
    std::vector<std::size_t> order(cols.size());
    for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
    if (m.rows() > 0) order = final_order(m, ranking_of(settings.test));
    for (std::size_t k : order) out.alive.push_back(candidates[cols[k]]->id);
  }
  return out;
}

}  // namespace automode::race
