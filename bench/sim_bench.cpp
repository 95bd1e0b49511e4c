// Whole-run bench of the simulator (issue "Foundation"): 250-s runs of a scripted wandering
// controller, per mission and physics engine, and the planar engine with 100 and 1,000
// robots in a proportionally larger arena. Each configuration runs in a child process so
// its peak memory is its own. Prints CSV; `--out FILE` also writes it.
//   bench/sim_bench [--runs N] [--out bench/results/<machine>.csv]
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "sim/wanderer.hpp"
#include "sim/world.hpp"

using namespace automode::sim;

namespace {

struct Config {
  std::string mission;
  PhysicsEngine engine;
  int robots;
  int runs;
};

// Scales the arena and the placement disc so robot density stays that of 20 robots.
Mission scaled(Mission m, int robots) {
  const double f = std::sqrt(robots / 20.0);
  m.robot_count = robots;
  m.arena_side *= f;
  m.placement_radius *= f;
  for (Wall& w : m.walls) {
    w.a *= f;
    w.b *= f;
  }
  return m;
}

std::string measure(const Config& c) {
  Model model = reference_model();
  model.physics = c.engine;
  const Mission mission =
      scaled(load_mission(std::string(AUTOMODE_SOURCE_DIR) + "/irace_scenarios/missions/" +
                          c.mission + ".toml"),
             c.robots);
  std::vector<double> ms;
  Profile total;
  for (int k = 0; k < c.runs; ++k) {
    RunOptions clean;
    const auto t0 = std::chrono::steady_clock::now();
    run(mission, model, wanderer_factory(), static_cast<std::uint32_t>(k + 1), clean);
    const auto t1 = std::chrono::steady_clock::now();
    ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
    if (k < 5) {  // a few profiled runs for the breakdown
      RunOptions prof;
      prof.profile = true;
      const RunResult r = run(mission, model, wanderer_factory(), static_cast<std::uint32_t>(k + 1), prof);
      total += r.profile;
    }
  }
  std::sort(ms.begin(), ms.end());
  const double median = ms.size() % 2 ? ms[ms.size() / 2]
                                      : 0.5 * (ms[ms.size() / 2 - 1] + ms[ms.size() / 2]);
  const double steps = mission.duration / model.control_step;
  const double robot_steps_per_s = c.robots * steps / (median / 1000.0);
  const double parts = static_cast<double>(total.total().count());
  auto pct = [&](std::chrono::nanoseconds v) { return 100.0 * static_cast<double>(v.count()) / parts; };
  char line[512];
  std::snprintf(line, sizeof line, "%s,%s,%d,%d,%.3f,%.0f,%.3f,%.1f,%.1f,%.1f,%.1f,%.1f,%.1f,%.1f",
                c.mission.c_str(), c.engine == PhysicsEngine::kPlanar ? "planar" : "bullet",
                c.robots, c.runs, median, robot_steps_per_s,
                1e6 * median / 1000.0 / (c.robots * steps), pct(total.physics),
                pct(total.neighbours), pct(total.proximity), pct(total.light), pct(total.ground),
                pct(total.messages), pct(total.controllers + total.wheels));
  return line;
}

}  // namespace

int main(int argc, char** argv) {
  int runs = 20;
  std::string out;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--runs") && i + 1 < argc) {
      runs = std::max(1, std::atoi(argv[++i]));
    } else if (!std::strcmp(argv[i], "--out") && i + 1 < argc) {
      out = argv[++i];
    } else {
      std::fprintf(stderr, "usage: sim_bench [--runs N] [--out FILE]\n");
      return 1;
    }
  }
  const std::vector<Config> configs = {
      {"aggregation", PhysicsEngine::kPlanar, 20, runs},
      {"foraging", PhysicsEngine::kPlanar, 20, runs},
      {"aggregation", PhysicsEngine::kBullet, 20, runs},
      {"foraging", PhysicsEngine::kBullet, 20, runs},
      {"aggregation", PhysicsEngine::kPlanar, 100, std::max(1, runs / 4)},
      {"aggregation", PhysicsEngine::kPlanar, 1000, std::max(1, runs / 20)},
  };
  std::string csv =
      "mission,physics,robots,runs,median_ms_per_run,robot_steps_per_s,us_per_robot_step,"
      "physics_pct,neighbours_pct,proximity_pct,light_pct,ground_pct,messages_pct,"
      "controllers_pct,peak_rss_mib\n";
  std::fputs(csv.c_str(), stdout);
  for (const Config& c : configs) {
    int fds[2];
    if (pipe(fds) != 0) return 1;
    const pid_t pid = fork();
    if (pid == 0) {
      close(fds[0]);
      const std::string line = measure(c);
      if (write(fds[1], line.data(), line.size()) < 0) _exit(1);
      _exit(0);
    }
    close(fds[1]);
    std::string line;
    char buf[512];
    for (ssize_t n; (n = read(fds[0], buf, sizeof buf)) > 0;) line.append(buf, static_cast<std::size_t>(n));
    close(fds[0]);
    int status = 0;
    rusage usage{};
    wait4(pid, &status, 0, &usage);
    char mem[64];
    std::snprintf(mem, sizeof mem, ",%.1f\n", usage.ru_maxrss / 1024.0);
    line += mem;
    std::fputs(line.c_str(), stdout);
    std::fflush(stdout);
    csv += line;
  }
  if (!out.empty()) std::ofstream(out) << csv;
  return 0;
}
