add_library(automode_race
  budget.cpp
  statistics.cpp
  expression.cpp
  parameters.cpp
  scenario.cpp
  random.cpp
  evaluator.cpp
  sampler.cpp
  race.cpp
  capping.cpp
  r_data.cpp
  irace_log.cpp
  testing.cpp
  postselection.cpp
  iterated_race.cpp
  process_evaluator.cpp
  journal.cpp
  progress.cpp
  r_print.cpp
  ablation.cpp
  mpi_wire.cpp
)
target_include_directories(automode_race PUBLIC ${AUTOMODE_SOURCE_DIR})
target_link_libraries(automode_race PUBLIC fmt::fmt Boost::boost Threads::Threads)
target_link_libraries(automode_race PUBLIC nlohmann_json::nlohmann_json PRIVATE automode_base)
# Gzip-compressed R data files (race/r_data.cpp: irace logs as R's save() writes them).
find_package(ZLIB REQUIRED)
target_link_libraries(automode_race PRIVATE ZLIB::ZLIB)

# The MPI evaluator (race/mpi_evaluator.hpp, docs/mpi.md): a target of its own, built when CMake
# finds MPI, so every other target builds without it.
if(AUTOMODE_HAVE_MPI)
  add_library(automode_race_mpi mpi_evaluator.cpp)
  target_link_libraries(automode_race_mpi PUBLIC automode_race MPI::MPI_CXX)
  target_compile_definitions(automode_race_mpi PUBLIC AUTOMODE_HAVE_MPI=1
                             PRIVATE OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)
endif()
