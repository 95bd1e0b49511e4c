# Whole-run benches. `automode bench` times the reference PFSMs; sim_bench the simulator
# with a scripted controller. Figures of each machine go to bench/results/<machine>.csv.
add_executable(sim_bench sim_bench.cpp)
target_link_libraries(sim_bench PRIVATE automode_sim)
target_compile_definitions(sim_bench PRIVATE AUTOMODE_SOURCE_DIR="${AUTOMODE_SOURCE_DIR}")
