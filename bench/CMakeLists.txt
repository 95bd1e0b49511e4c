# Whole-run benches. `automode bench` times the reference PFSMs; sim_bench the simulator
# with a scripted controller. Figures of each machine go to bench/results/<machine>.csv.
add_executable(sim_bench sim_bench.cpp)
target_link_libraries(sim_bench PRIVATE automode_sim)
target_compile_definitions(sim_bench PRIVATE AUTOMODE_SOURCE_DIR="${AUTOMODE_SOURCE_DIR}")

# race_bench: the race's own overhead per experiment (no-op targets), next to R irace's.
if(TARGET automode_race)
  add_executable(race_bench race_bench.cpp)
  target_link_libraries(race_bench PRIVATE automode_race)
  target_include_directories(race_bench PRIVATE ${AUTOMODE_SOURCE_DIR})
  target_compile_definitions(race_bench PRIVATE AUTOMODE_SOURCE_DIR="${AUTOMODE_SOURCE_DIR}")
endif()
