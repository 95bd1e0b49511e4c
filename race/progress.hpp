#pragma once
// How `automode race` shows time on its progress lines: elapsed time and the estimated time
// left (ETA), extrapolated from the experiments run so far.
#include <cstdint>
#include <string>

namespace automode::race {

// A duration for people: "4.2s" under 10 s, "42s" under a minute, "1m23s" under an hour,
// then "2h05m"; "?" when unknown (NaN, infinite or negative).
std::string duration_text(double seconds);

// Seconds left if the rest runs at the pace so far: elapsed / run * remaining, where `run`
// counts the experiments this process actually ran (not those answered from a journal,
// which take no time) and `remaining` the experiments of the budget still unused. NaN when
// nothing has run yet; 0 when nothing remains.
double eta_seconds(double elapsed, std::int64_t run, std::int64_t remaining);

}  // namespace automode::race
