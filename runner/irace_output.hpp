#pragma once
// `automode race --irace-output`: standard output laid out as R irace 3.5 lays out its own
// (banner aside), so that scripts written for irace's output keep working (docs/race.md,
// "irace's standard output"): the lines irace prints before its loop, the Initialization block,
// each iteration's header, race table and elites, the "Stopped because" block and the CPU-time
// line before the final sections, and the testing's notes. Dated lines carry the local time as
// irace's irace.note() prints it.
#include <chrono>
#include <string>

#include "race/iterated_race.hpp"
#include "race/postselection.hpp"
#include "race/testing.hpp"
#include "runner/race_setup.hpp"

namespace automode::runner {

class IraceOutput {
 public:
  explicit IraceOutput(const RaceSetup& setup);

  // What irace prints while it reads the scenario and the configurations file (before the
  // time estimation, if any).
  void preamble() const;
  // The time estimation's two notes (maxTime only).
  void estimation(const race::TimeEstimation& e) const;
  // irace's loop: the Initialization block before its first event, then an iteration's header
  // and race table header (kStart), the skip note or the "Stopped because" block.
  void loop(const race::LoopState& state);
  // One row of the race table.
  void step(const race::RaceStep& step) const;
  // A race ended: the table's footer, the best configuration and the iteration's elites
  // (`so_far` is the result after that iteration).
  void race_end(const race::IteratedRaceResult& so_far) const;
  // The post-selection race: irace's settings and table header, its rows, and its footer and
  // elite (irace's psRace, with the capping column off as psRace turns capping off).
  void postselection_start(const race::IteratedRaceResult& result, std::int64_t budget);
  void postselection_step(const race::RaceStep& step) const;
  void postselection_end(const race::PostselectionResult& ps,
                         const race::IteratedRaceResult& result) const;
  // Before the final sections: irace's CPU and wall-clock times.
  void total_time() const;
  // After the final sections (and the post-selection): irace's testing notes, with `report`
  // (race::testing_report) when there are test instances.
  void testing(const std::string* report) const;

 private:
  std::string footer(const race::IteratedRaceResult& result, int best_id, double best_mean) const;

  const RaceSetup& setup_;
  race::RacePlan plan_;
  bool initialized_ = false;
  bool capping_ = false;  // the race table in progress has the Bound column
  std::chrono::steady_clock::time_point started_ = std::chrono::steady_clock::now();
  std::chrono::steady_clock::time_point race_started_ = started_;
};

}  // namespace automode::runner
