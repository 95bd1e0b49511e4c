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

double ResultStore::time(int id, std::size_t pair) const {
  auto it = times_.find(id);
  if (it == times_.end() || pair >= it->second.size()) return kNaN;
  return it->second[pair];
}

void ResultStore::set_time(int id, std::size_t pair, double time) {
  std::vector<double>& v = times_[id];
  if (v.size() <= pair) v.resize(pair + 1, kNaN);
  v[pair] = time;
}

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
  const CappingSettings& cap = settings.capping;
  const double bound_max = static_cast<double>(cap.bound_max);
  std::vector<bool> alive(n, true);
  RaceOutcome out;
  std::vector<Rejection> rejected;  // reported with the next step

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
  // Runs `cols` on the pair (all alive ones marked `known` when the evaluator re-evaluates).
  auto evaluate = [&](std::size_t pair, const std::vector<std::size_t>& cols,
                      const std::vector<bool>& known, const std::vector<double>* bounds) {
    std::vector<Experiment> batch;
    batch.reserve(cols.size());
    const InstanceSeed& is = (*context.pairs)[pair];
    for (std::size_t k = 0; k < cols.size(); ++k) {
      const Candidate& c = *candidates[cols[k]];
      Experiment e;
      e.known = known[k];
      e.configuration_id = c.id;
      e.instance_index = is.instance + 1;
      e.instance = (*context.instances)[static_cast<std::size_t>(is.instance)];
      e.seed = is.seed;
      e.configuration = &c.configuration;
      e.command_line = context.space->command_line(c.configuration);
      if (bounds) e.bound = (*bounds)[k];
      batch.push_back(std::move(e));
    }
    std::vector<Result> results = context.evaluator->evaluate(batch);
    if (results.size() != batch.size())
      throw RaceError(fmt::format("the evaluator returned {} results for {} experiments",
                                  results.size(), batch.size()));
    for (std::size_t k = 0; k < batch.size(); ++k) {
      if (std::isnan(results[k].cost))
        throw RaceError(fmt::format("configuration {} on instance {}: the cost is not a number",
                                    batch[k].configuration_id, batch[k].instance));
      if (cap.on && !results[k].time)
        throw RaceError(
            fmt::format("capping = 1: configuration {} on instance {} reported no "
                        "time (the target-runner prints 'cost time')",
                        batch[k].configuration_id, batch[k].instance));
      if (!batch[k].known) {
        if (results[k].time) out.times.push_back(*results[k].time);
        out.log.push_back({0, pair, batch[k].configuration_id, results[k].time, batch[k].bound});
      }
      if (std::isinf(results[k].cost)) {
        alive[cols[k]] = false;
        out.rejected.push_back(batch[k].configuration_id);
        rejected.push_back({batch[k].configuration_id, batch[k].instance_index, batch[k].instance,
                            batch[k].seed, results[k].cost});
      }
    }
    return results;
  };
  // The old pairs: those this race's configurations (its elites) have results on already.
  std::vector<std::size_t> old_rows;
  if (settings.elitist)
    for (std::size_t r : rows)
      for (const Candidate* c : candidates)
        if (store.has(c->id, r)) {
          old_rows.push_back(r);
          break;
        }
  // Capping: the times of this race's rows, by column (bounded by their bound, but for the
  // elites' runs with boundMax in this race, as irace keeps them).
  std::vector<std::vector<double>> race_time;
  if (cap.on) {
    race_time.assign(n, std::vector<double>(rows.size(), kNaN));
    for (std::size_t c = 0; c < n; ++c)
      for (std::size_t r = 0; r < rows.size(); ++r)
        race_time[c][r] = store.time(candidates[c]->id, rows[r]);
  }
  // Capping: the elites run with boundMax; their costs are penalised (boundPar).
  auto run_elites = [&](std::size_t t, const std::vector<std::size_t>& cols) {
    const std::size_t pair = rows[t];
    const std::vector<Result> results =
        evaluate(pair, cols, std::vector<bool>(cols.size(), false), nullptr);
    for (std::size_t k = 0; k < cols.size(); ++k) {
      const int id = candidates[cols[k]]->id;
      store.set(id, pair, apply_par(results[k].cost, cap));
      race_time[cols[k]][t] = *results[k].time;
      store.set_time(id, pair, std::min(*results[k].time, bound_max));
    }
    out.experiments += static_cast<std::int64_t>(cols.size());
  };

  // Capping: the elites run first on the new rows before the race (irace's "preliminary
  // execution"), each row until all of them are rejected.
  if (cap.on && settings.preliminary_rows > 0) {
    std::vector<std::size_t> pre;
    for (std::size_t c = 0; c < n; ++c)
      if (elite[c]) pre.push_back(c);
    for (std::size_t t = 0;
         !pre.empty() &&
         t < std::min(rows.size(), static_cast<std::size_t>(settings.preliminary_rows));
         ++t) {
      run_elites(t, pre);
      std::erase_if(pre, [&](std::size_t c) { return !alive[c]; });
    }
  }

  // Protection of elites: the number of this race's rows where they already have a result.
  std::vector<int> protection(n, 0);
  for (std::size_t c = 0; c < n; ++c)
    if (elite[c] && alive[c])
      for (std::size_t r : rows)
        if (store.has(candidates[c]->id, r)) ++protection[c];
  auto is_protected = [&](std::size_t c) { return elite[c] && protection[c] > 0; };
  // irace's is.elite: the rows still to come on which each elite has a result, counted down
  // also for elites no longer alive (only a rejection zeroes it). While any is positive, a row
  // where no alive configuration needs a run is a '.' row, before any stop rule.
  std::vector<int> elite_rows(n, 0);
  for (std::size_t c = 0; c < n; ++c)
    if (elite[c] && alive[c])
      for (std::size_t r : rows)
        if (store.has(candidates[c]->id, r)) ++elite_rows[c];
  int last_best = 0;  // the previous row's best, which irace's '.' rows print

  int no_elimination = 0;
  std::size_t t = 0;  // rows completed
  out.stop = "no more instances";
  for (; t < rows.size(); ++t) {
    const std::size_t step = t + 1;
    const std::size_t pair = rows[t];
    std::vector<std::size_t> cols = alive_columns();
    std::vector<std::size_t> to_run;
    for (std::size_t c : cols)
      if (!store.has(candidates[c]->id, pair)) to_run.push_back(c);

    const bool dot_row =
        settings.elitist && to_run.empty() &&
        std::any_of(elite_rows.begin(), elite_rows.end(), [](int k) { return k > 0; });
    if (step > static_cast<std::size_t>(settings.first_test) && !dot_row) {
      // In elitist races the stops wait until every old pair has a result of an alive
      // configuration (irace's all_elite_instances_evaluated).
      bool old_uncovered = false;
      for (std::size_t r : old_rows) {
        bool covered = false;
        for (std::size_t c : cols) covered = covered || store.has(candidates[c]->id, r);
        if (!covered) {
          old_uncovered = true;
          break;
        }
      }
      if (!old_uncovered) {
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

    RaceStep report;
    report.step = static_cast<int>(step);
    report.pair = pair;
    report.run = static_cast<int>(to_run.size());
    // Capping: the protected elites lacking a result here run first, with boundMax.
    std::vector<std::size_t> elites_run;
    if (cap.on) {
      for (std::size_t c : to_run)
        if (is_protected(c)) elites_run.push_back(c);
      if (!elites_run.empty()) {
        run_elites(t, elites_run);
        for (std::size_t c : elites_run)
          if (!alive[c]) protection[c] = 0;
        std::erase_if(to_run, [&](std::size_t c) {
          return std::find(elites_run.begin(), elites_run.end(), c) != elites_run.end();
        });
      }
    }
    auto ran = [&](std::size_t c) {
      return std::find(to_run.begin(), to_run.end(), c) != to_run.end() ||
             std::find(elites_run.begin(), elites_run.end(), c) != elites_run.end();
    };

    // Run the alive configurations lacking a result on this pair (with a re-evaluating
    // evaluator, all alive ones, when any lacks it); under capping each with its bound.
    bool nothing_run = to_run.empty();
    if (!nothing_run && !alive_columns().empty()) {
      const bool all_alive = context.evaluator->reevaluates();
      const std::vector<std::size_t>& batch_cols = all_alive ? cols : to_run;
      std::vector<bool> known(batch_cols.size(), false);
      if (all_alive)
        for (std::size_t k = 0; k < batch_cols.size(); ++k)
          known[k] = store.has(candidates[batch_cols[k]]->id, pair);
      StepBounds bounds;
      if (cap.on) {
        Columns elite_times, run_times;
        for (std::size_t c : alive_columns())
          if (is_protected(c))
            elite_times.emplace_back(race_time[c].begin(),
                                     race_time[c].begin() + static_cast<std::ptrdiff_t>(step));
        for (std::size_t c : to_run)
          run_times.emplace_back(race_time[c].begin(),
                                 race_time[c].begin() + static_cast<std::ptrdiff_t>(step));
        bounds = step_bounds(elite_times, run_times, cap);
        report.bound = bounds.elite_bound;
      }
      // irace 3.5 (and 4.4) records a run's time in the race's time matrix in the column
      // numbered by the configuration's position among the alive ones, not in its own, bounded
      // by that column's bound (race.R: experimentsTime[current.task, which.exps]); with some
      // configurations gone, later bounds follow from those misplaced times. Done the same so
      // that every BOUND is irace's. Across races the times are its own (the experiment log).
      const std::vector<std::size_t> alive_now = alive_columns();
      const std::vector<Result> results =
          evaluate(pair, batch_cols, known, bounds.computed ? &bounds.bounds : nullptr);
      for (std::size_t k = 0; k < batch_cols.size(); ++k) {
        const int id = candidates[batch_cols[k]]->id;
        double cost = results[k].cost;
        if (cap.on) {
          const double bound = bounds.bounds[k];
          cost = apply_par(cost, cap);
          if (cap.bound_as_timeout && cost >= bound && cost < bound_max) cost = bound_max;
          store.set_time(id, pair, std::min(*results[k].time, bound));
          const std::size_t column = static_cast<std::size_t>(
              std::find(alive_now.begin(), alive_now.end(), batch_cols[k]) - alive_now.begin());
          const auto at = std::find(to_run.begin(), to_run.end(), column);
          const double column_bound =
              at == to_run.end() ? bound_max
                                 : bounds.bounds[static_cast<std::size_t>(at - to_run.begin())];
          race_time[column][t] = std::min(*results[k].time, column_bound);
        }
        store.set(id, pair, cost);
      }
    }
    out.experiments += static_cast<std::int64_t>(to_run.size());
    report.run = static_cast<int>(to_run.size() + elites_run.size());
    for (std::size_t c : cols)
      if (is_protected(c) && !ran(c)) --protection[c];
    for (std::size_t c : cols)
      if (!alive[c]) protection[c] = 0;
    for (std::size_t c = 0; c < n; ++c) {
      if (elite_rows[c] > 0 && !ran(c)) --elite_rows[c];
      for (const Rejection& r : rejected)
        if (r.configuration_id == candidates[c]->id) elite_rows[c] = 0;
    }

    cols = alive_columns();
    report.rejected = std::move(rejected);
    rejected.clear();
    if (cols.empty()) {
      out.stop = "all configurations rejected";
      t = t + 1;
      report.experiments = out.experiments;
      if (on_step) on_step(report);
      break;
    }
    // Eliminations: capping's dominance (if on) and the test (if due); protected elites stay.
    const std::size_t before = cols.size();
    std::vector<bool> cap_keep(before, true), test_keep(before, true), prot(before);
    for (std::size_t k = 0; k < before; ++k) prot[k] = is_protected(cols[k]);
    bool cap_done = false, test_done = false;
    if (cap.on && !nothing_run && before > static_cast<std::size_t>(settings.min_survivors)) {
      Columns costs;
      for (std::size_t c : cols) {
        std::vector<double> v(step);
        for (std::size_t r = 0; r < step; ++r) v[r] = store.get(candidates[c]->id, rows[r]);
        costs.push_back(std::move(v));
      }
      cap_keep = dominance_survivors(costs, prot, settings.min_survivors, cap.type);
      cap_done = true;
    }
    const bool test_due = step >= static_cast<std::size_t>(settings.first_test) &&
                          step % static_cast<std::size_t>(settings.each_test) == 0;
    // A step that ran nothing (only protected elites alive) tests nothing, as in irace.
    if (test_due && before > 1 && !nothing_run) {
      std::fill(test_keep.begin(), test_keep.end(), false);
      for (std::size_t k : test_survivors(matrix(step, cols), settings)) test_keep[k] = true;
      test_done = true;
    }
    std::vector<bool> keep(before);
    for (std::size_t k = 0; k < before; ++k) keep[k] = (cap_keep[k] && test_keep[k]) || prot[k];
    // Capping and the test may discard every configuration together: capping's verdict stands.
    if (cap.on && std::none_of(keep.begin(), keep.end(), [](bool b) { return b; })) keep = cap_keep;
    for (std::size_t k = 0; k < before; ++k)
      if (!keep[k]) alive[cols[k]] = false;
    const auto count = [](const std::vector<bool>& v) {
      return std::count(v.begin(), v.end(), true);
    };
    const bool cap_dropped = count(cap_keep) < static_cast<std::ptrdiff_t>(before);
    const bool test_dropped = count(test_keep) < static_cast<std::ptrdiff_t>(before);
    const bool discarded = count(keep) < static_cast<std::ptrdiff_t>(before);
    if (cap_dropped && !test_dropped && discarded) {
      report.marker = 'c';
    } else if (cap_dropped || test_dropped) {
      report.marker = discarded ? '-' : '!';
    } else if (cap_done || test_done) {
      report.marker = '=';
    }
    if (nothing_run && report.marker == 'x') report.marker = '.';
    if (test_done || (cap.on && test_due && !nothing_run)) {
      const bool any_protected = std::any_of(cols.begin(), cols.end(), is_protected);
      if (discarded) {
        no_elimination = 0;
      } else if (step > static_cast<std::size_t>(settings.first_test) && !any_protected) {
        ++no_elimination;
      }
    }
    cols = alive_columns();
    const std::vector<std::size_t> order =
        final_order(matrix(step, cols), ranking_of(settings.test));
    std::size_t best = cols[order.front()];
    // irace's '.' row prints the previous row's best.
    if (dot_row && last_best > 0)
      for (std::size_t c = 0; c < n; ++c)
        if (candidates[c]->id == last_best) best = c;
    last_best = candidates[best]->id;
    double sum = 0.0;
    for (std::size_t r = 0; r <= t; ++r) sum += store.get(candidates[best]->id, rows[r]);
    if (step > 1 && cols.size() > 1) {
      const CostMatrix seen = matrix(step, cols);
      const Concordance c = concordance(seen);
      report.rho = c.spearman_rho;
      report.kendall_w = c.kendall_w;
      report.qvar = data_variance(seen);
    }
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
    // irace's footer: the best's mean over the race's rows that hold a result of any of its
    // configurations (NA when the best lacks one of them).
    const Candidate* best = candidates[cols[order.front()]];
    double sum = 0.0;
    std::size_t counted = 0;
    for (std::size_t r : rows) {
      bool any = false;
      for (const Candidate* c : candidates) any = any || store.has(c->id, r);
      if (!any) continue;
      sum += store.get(best->id, r);
      ++counted;
    }
    if (counted > 0) out.best_mean = sum / static_cast<double>(counted);
  }
  return out;
}

}  // namespace automode::race
