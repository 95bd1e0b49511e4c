#pragma once
// Sampling configurations (docs/race.md, "Sampling"): uniform sampling for the first iteration and
// F-Race, and irace's model-based sampling from the elites for iterations >= 2, with the
// per-elite models, their update before each iteration and the soft restart.
#include <cstddef>
#include <map>
#include <vector>

#include "race/parameters.hpp"
#include "race/random.hpp"

namespace automode::race {

// A configuration with its irace ID and the ID of the elite it was sampled from (0 = none:
// uniform or from the configurations file).
struct Candidate {
  int id = 0;
  int parent = 0;
  Configuration configuration;
};

// One elite's model (irace's per-elite model), one entry per parameter of the space.
struct ElitesModel {
  std::vector<std::vector<double>> probabilities;  // c: one probability per value
  std::vector<double> sd;                          // i / r / o: the current standard deviation
  std::vector<Scalar> last_value;                  // i / r / o: last known non-NA value
};

// Uniform sampling (docs/race.md, "Sampling") in hierarchy order. Forbidden configurations are
// redrawn up to 100 times, then RaceError with irace's message. Throws RaceError when a dependent
// domain evaluates to lower > upper.
Configuration sample_uniform(const ParameterSpace& space, const Forbidden& forbidden,
                             Random& rng);

// True if every parameter has the same value (NA = NA; numbers equal; strings equal).
bool same_configuration(const Configuration& a, const Configuration& b);

// The models of the elites, keyed by configuration ID, and the sampling from them.
class Model {
 public:
  Model(const ParameterSpace& space, bool elitist);

  // The initial sd of numeric / ordinal parameter p (irace's initialiseModel).
  double initial_sd(std::size_t p) const;
  // A fresh model for `elite` (uniform probabilities, initial sd, its values as last values).
  ElitesModel initial_model(const Configuration& elite) const;
  // Sets the models of the elites of the race just finished: kept if the elite has one
  // already, copied from its parent (with its own values) if it was born in the race, else
  // a fresh one. Models of configurations no longer elite are dropped.
  void set_elites(const std::vector<const Candidate*>& elites);
  // The update before sampling in iteration j (N_iter possibly extended, N_new new ones).
  void update(int iteration, int n_iterations, int n_new,
              const std::vector<const Candidate*>& elites);
  // One configuration from the elites (ranked best first, rank weights of docs/race.md,
  // "Sampling"); forbidden ones are redrawn from a fresh parent up to 100 times. Sets
  // candidate.parent.
  Candidate sample(const std::vector<const Candidate*>& elites, const Forbidden& forbidden,
                   Random& rng) const;
  // The soft restart (docs/race.md, "Sampling"): if any two of elites + fresh are similar,
  // reinitialise in part the models involved and return true (the caller then resamples the fresh
  // ones once).
  bool soft_restart(const std::vector<const Candidate*>& elites,
                    const std::vector<Candidate>& fresh, int n_new, double threshold);

  const std::map<int, ElitesModel>& models() const { return models_; }

 private:
  bool similar(const Configuration& a, const Configuration& b, double threshold) const;
  void restart(ElitesModel& model, int n_new) const;
  Configuration sample_from(const ElitesModel& model, const Configuration& parent,
                            Random& rng) const;

  const ParameterSpace* space_;
  bool elitist_;
  std::map<int, ElitesModel> models_;
};

}  // namespace automode::race
