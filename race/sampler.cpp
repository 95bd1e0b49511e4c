#include "race/sampler.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "race/error.hpp"

namespace automode::race {

namespace {

constexpr int kForbiddenRetries = 100;

Scalar number(double x) {
  Scalar s;
  s.na = false;
  s.number = x;
  return s;
}

Scalar text(const std::string& x) {
  Scalar s;
  s.na = false;
  s.string = x;
  return s;
}

Domain checked_domain(const ParameterSpace& space, const Configuration& config, std::size_t p) {
  const Domain d = space.domain(config, p);
  if (!d.na && d.lower > d.upper)
    throw RaceError(fmt::format(
        "parameter '{}': the lower bound {} of its dependent domain is above the upper bound {}",
        space[p].name, d.lower, d.upper));
  return d;
}

// x in [lo, hi] (or hi + 1 for integers) mapped back from [0, 1] on a log scale.
double from_log_unit(double t, double lo, double hi) {
  return std::exp(std::log(lo) + t * (std::log(hi) - std::log(lo)));
}

// Integers: floor, with the open upper end hi + 1 mapped to hi.
double finish_integer(double x, double hi) { return std::min(std::floor(x), hi); }

Scalar uniform_numeric(const Parameter& par, const Domain& d, int digits, Random& rng) {
  const bool integer = par.type == ParameterType::kInteger;
  const double hi = integer ? d.upper + 1.0 : d.upper;
  double x;
  if (par.log) {
    x = from_log_unit(rng.uniform(), d.lower, hi);
  } else {
    x = rng.uniform(d.lower, hi);
  }
  x = integer ? finish_integer(x, d.upper) : std::clamp(r_round(x, digits), d.lower, d.upper);
  return number(x);
}

Scalar uniform_value(const ParameterSpace& space, const Configuration& config, std::size_t p,
                     Random& rng) {
  const Parameter& par = space[p];
  if (!space.is_active(config, p)) return Scalar{};
  if (par.fixed) return text(par.values.front());
  if (!par.is_numeric())
    return text(par.values[rng.uniform_int(static_cast<std::uint32_t>(par.values.size()))]);
  const Domain d = checked_domain(space, config, p);
  if (d.na) return Scalar{};
  return uniform_numeric(par, d, space.digits(), rng);
}

[[noreturn]] void too_many_forbidden() {
  throw RaceError(fmt::format(
      "irace tried {} times to sample from the model a configuration not forbidden without "
      "success, perhaps your constraints are too strict?",
      kForbiddenRetries));
}

void normalise(std::vector<double>& p) {
  double sum = 0.0;
  for (double x : p) sum += x;
  if (sum > 0.0)
    for (double& x : p) x /= sum;
}

std::size_t index_of(const std::vector<std::string>& values, const std::string& v) {
  return static_cast<std::size_t>(std::find(values.begin(), values.end(), v) - values.begin());
}

}  // namespace

Configuration sample_uniform(const ParameterSpace& space, const Forbidden& forbidden,
                             Random& rng) {
  for (int attempt = 0; attempt < kForbiddenRetries; ++attempt) {
    Configuration config = space.empty_configuration();
    for (std::size_t p : space.hierarchy()) config[p] = uniform_value(space, config, p, rng);
    if (forbidden.empty() || !forbidden.is_forbidden(space, config)) return config;
  }
  too_many_forbidden();
}

bool same_configuration(const Configuration& a, const Configuration& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].na != b[i].na) return false;
    if (a[i].na) continue;
    if (a[i].number != b[i].number || a[i].string != b[i].string) return false;
  }
  return true;
}

Model::Model(const ParameterSpace& space, bool elitist) : space_(&space), elitist_(elitist) {}

double Model::initial_sd(std::size_t p) const {
  const Parameter& par = (*space_)[p];
  if (par.type == ParameterType::kOrdinal)
    return (static_cast<double>(par.values.size()) - 1.0) / 2.0;
  if (!par.is_numeric()) return 0.0;
  if (par.log || par.is_dependent()) return 0.5;
  return (par.upper.value - par.lower.value) / 2.0;
}

ElitesModel Model::initial_model(const Configuration& elite) const {
  const std::size_t n = space_->size();
  ElitesModel m;
  m.probabilities.resize(n);
  m.sd.assign(n, 0.0);
  m.last_value = elite;
  for (std::size_t p = 0; p < n; ++p) {
    const Parameter& par = (*space_)[p];
    if (par.fixed) continue;
    if (par.type == ParameterType::kCategorical)
      m.probabilities[p].assign(par.values.size(), 1.0 / static_cast<double>(par.values.size()));
    else
      m.sd[p] = initial_sd(p);
  }
  return m;
}

void Model::set_elites(const std::vector<const Candidate*>& elites) {
  std::map<int, ElitesModel> next;
  for (const Candidate* e : elites) {
    if (auto it = models_.find(e->id); it != models_.end()) {
      next[e->id] = it->second;
    } else if (auto parent = models_.find(e->parent); parent != models_.end()) {
      ElitesModel m = parent->second;
      for (std::size_t p = 0; p < m.last_value.size(); ++p)
        if (!e->configuration[p].na) m.last_value[p] = e->configuration[p];
      next[e->id] = std::move(m);
    } else {
      next[e->id] = initial_model(e->configuration);
    }
  }
  models_ = std::move(next);
}

void Model::update(int iteration, int n_iterations, int n_new,
                   const std::vector<const Candidate*>& elites) {
  const double d = static_cast<double>(std::max<std::size_t>(1, space_->dimension()));
  const double shift = static_cast<double>(iteration - 1) / static_cast<double>(n_iterations);
  const double shrink = std::pow(1.0 / static_cast<double>(std::max(1, n_new)), 1.0 / d);
  const double cap = std::pow(0.2, 1.0 / d);
  for (const Candidate* e : elites) {
    ElitesModel& m = models_.at(e->id);
    for (std::size_t p = 0; p < space_->size(); ++p) {
      const Parameter& par = (*space_)[p];
      if (par.fixed) continue;
      if (par.type == ParameterType::kCategorical) {
        if (e->configuration[p].na) continue;
        std::vector<double>& prob = m.probabilities[p];
        for (double& x : prob) x *= 1.0 - shift;
        prob[index_of(par.values, e->configuration[p].string)] += shift;
        if (elitist_) {
          normalise(prob);
          for (double& x : prob) x = std::min(x, cap);
          normalise(prob);
        }
        normalise(prob);
      } else {
        m.sd[p] *= shrink;
      }
    }
  }
}

Configuration Model::sample_from(const ElitesModel& model, const Configuration& parent,
                                 Random& rng) const {
  const ParameterSpace& space = *space_;
  const int digits = space.digits();
  Configuration config = space.empty_configuration();
  for (std::size_t p : space.hierarchy()) {
    const Parameter& par = space[p];
    if (!space.is_active(config, p)) continue;
    if (par.fixed) {
      config[p] = text(par.values.front());
      continue;
    }
    if (par.type == ParameterType::kCategorical) {
      const std::vector<double>& prob = model.probabilities[p];
      double u = rng.uniform();
      std::size_t k = 0;
      for (; k + 1 < prob.size(); ++k) {
        if (u < prob[k]) break;
        u -= prob[k];
      }
      config[p] = text(par.values[k]);
      continue;
    }
    if (par.type == ParameterType::kOrdinal) {
      if (parent[p].na) {
        config[p] = uniform_value(space, config, p, rng);
        continue;
      }
      const double k = static_cast<double>(par.values.size());
      const double m = static_cast<double>(index_of(par.values, parent[p].string)) + 1.0;
      const double x = std::min(std::floor(rng.truncated_normal(m + 0.5, model.sd[p], 1.0, k + 1.0)), k);
      config[p] = text(par.values[static_cast<std::size_t>(x) - 1]);
      continue;
    }
    const Domain d = checked_domain(space, config, p);
    if (d.na) continue;
    const Scalar& mean_value = !parent[p].na ? parent[p] : model.last_value[p];
    if (mean_value.na || mean_value.number < d.lower || mean_value.number > d.upper) {
      config[p] = uniform_numeric(par, d, digits, rng);
      continue;
    }
    const bool integer = par.type == ParameterType::kInteger;
    const double hi = integer ? d.upper + 1.0 : d.upper;
    double sd = model.sd[p];
    if (par.is_dependent()) sd *= d.upper - d.lower;
    double x;
    if (par.log) {
      const double t = (std::log(mean_value.number) - std::log(d.lower)) /
                       (std::log(hi) - std::log(d.lower));
      x = from_log_unit(rng.truncated_normal(t, sd, 0.0, 1.0), d.lower, hi);
    } else {
      const double mean = integer ? mean_value.number + 0.5 : mean_value.number;
      x = rng.truncated_normal(mean, sd, d.lower, hi);
    }
    x = integer ? finish_integer(x, d.upper) : std::clamp(r_round(x, digits), d.lower, d.upper);
    config[p] = number(x);
  }
  return config;
}

Candidate Model::sample(const std::vector<const Candidate*>& elites, const Forbidden& forbidden,
                        Random& rng) const {
  const double e = static_cast<double>(elites.size());
  for (int attempt = 0; attempt < kForbiddenRetries; ++attempt) {
    // Rank weights (E - r + 1) / (E (E + 1) / 2), best first.
    double u = rng.uniform() * e * (e + 1.0) / 2.0;
    std::size_t r = 0;
    for (; r + 1 < elites.size(); ++r) {
      const double w = e - static_cast<double>(r);
      if (u < w) break;
      u -= w;
    }
    const Candidate& parent = *elites[r];
    Candidate c;
    c.parent = parent.id;
    c.configuration = sample_from(models_.at(parent.id), parent.configuration, rng);
    if (forbidden.empty() || !forbidden.is_forbidden(*space_, c.configuration)) return c;
  }
  too_many_forbidden();
}

bool Model::similar(const Configuration& a, const Configuration& b, double threshold) const {
  const ParameterSpace& space = *space_;
  // Categorical and ordinal parameters first: cheap and usually decisive.
  for (std::size_t p = 0; p < space.size(); ++p) {
    const Parameter& par = space[p];
    if (par.fixed || par.is_numeric()) continue;
    if (a[p].na != b[p].na) return false;
    if (!a[p].na && a[p].string != b[p].string) return false;
  }
  for (std::size_t p = 0; p < space.size(); ++p) {
    const Parameter& par = space[p];
    if (!par.is_numeric()) continue;
    if (a[p].na != b[p].na) return false;
    if (a[p].na) continue;
    double x = a[p].number, y = b[p].number;
    if (par.is_dependent()) {
      const Domain da = space.domain(a, p), db = space.domain(b, p);
      const double wa = da.upper - da.lower, wb = db.upper - db.lower;
      x = wa > 0 ? (x - da.lower) / wa : 0.0;
      y = wb > 0 ? (y - db.lower) / wb : 0.0;
      if (std::fabs(x - y) > threshold) return false;
    } else {
      if (std::fabs(x - y) / (par.upper.value - par.lower.value) > threshold) return false;
    }
  }
  return true;
}

void Model::restart(ElitesModel& model, int n_new) const {
  const double d = static_cast<double>(std::max<std::size_t>(1, space_->dimension()));
  const double n = static_cast<double>(std::max(1, n_new));
  for (std::size_t p = 0; p < space_->size(); ++p) {
    const Parameter& par = (*space_)[p];
    if (par.fixed) continue;
    if (par.type == ParameterType::kCategorical) {
      std::vector<double>& prob = model.probabilities[p];
      const double top = *std::max_element(prob.begin(), prob.end());
      for (double& x : prob) x = 0.9 * x + 0.1 * top;
      normalise(prob);
    } else {
      model.sd[p] = std::min(model.sd[p] * std::pow(n, 2.0 / d),
                             initial_sd(p) * std::pow(1.0 / n, 1.0 / d));
    }
  }
}

bool Model::soft_restart(const std::vector<const Candidate*>& elites,
                         const std::vector<Candidate>& fresh, int n_new, double threshold) {
  std::vector<const Candidate*> all = elites;
  for (const Candidate& c : fresh) all.push_back(&c);
  std::set<int> involved;  // IDs of the models to restart
  std::set<int> elite_ids;
  for (const Candidate* e : elites) elite_ids.insert(e->id);
  auto model_id = [&](const Candidate* c) { return elite_ids.count(c->id) ? c->id : c->parent; };
  for (std::size_t i = 0; i < all.size(); ++i)
    for (std::size_t k = i + 1; k < all.size(); ++k)
      if (similar(all[i]->configuration, all[k]->configuration, threshold)) {
        involved.insert(model_id(all[i]));
        involved.insert(model_id(all[k]));
      }
  for (int id : involved)
    if (auto it = models_.find(id); it != models_.end()) restart(it->second, n_new);
  return !involved.empty();
}

}  // namespace automode::race
