#include "runner/race_mpi.hpp"

#include <fmt/format.h>

#include <cstdlib>
#include <exception>

#include "race/error.hpp"
#include "runner/log.hpp"
#include "runner/stop_signals.hpp"

#ifdef AUTOMODE_HAVE_MPI
#include "race/mpi_evaluator.hpp"
#endif

namespace automode::runner {

int fail_mpi_setup(const std::exception& error, const MpiStats& stats) {
  log_failure(error);
  try {
    finish_mpi(stats, /*failed=*/true);
  } catch (const std::exception&) {
    // A failed stop message: mpirun ends the job anyway.
  }
  return 1;
}

MpiJobEnd::~MpiJobEnd() {
  if (!mpi_) return;
  try {
    finish_mpi(stats_);
  } catch (const std::exception&) {
    // A send failed at exit: mpirun ends the job when rank 0 leaves.
  }
}

#ifdef AUTOMODE_HAVE_MPI

namespace {
// Whether an MPI launcher started this process: Open MPI's mpirun, or a PMI/PMIx launcher
// (MPICH's mpiexec, Slurm's srun).
bool started_by_launcher() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"})
    if (std::getenv(name) != nullptr) return true;
  return false;
}
}  // namespace

bool mpi_in_build() { return true; }

void start_mpi(const std::string& why, const std::string& command) {
  if (!started_by_launcher())
    throw race::RaceError(fmt::format(
        "{}: this process was not started by mpirun: run `mpirun -np N automode {} ...` (or "
        "srun), or use --parallel N for threads on one machine",
        why, command));
  race::mpi::start();
}

bool mpi_started() { return race::mpi::started(); }
int mpi_rank() { return race::mpi::rank(); }
int mpi_size() { return race::mpi::size(); }

std::unique_ptr<race::Evaluator> make_mpi_evaluator(race::Evaluator& local, MpiStats& stats) {
  auto mpi = std::make_unique<race::mpi::MpiEvaluator>(local, &StopSignals::stop_flag());
  race::mpi::MpiEvaluator* raw = mpi.get();
  stats.per_rank = [raw] { return raw->experiments_per_rank(); };
  stats.abandoned = [raw] { return raw->abandoned_work(); };
  return mpi;
}

int serve_mpi(race::Evaluator* local, const std::string& setup_error) {
  const race::mpi::Served served = race::mpi::serve(local, setup_error, &StopSignals::stop_flag());
  if (StopSignals::stop_flag().load()) return StopSignals::exit_status(StopSignals::received());
  // A failed set-up reaches rank 0 in the answer to a chunk; with none sent here, and rank 0
  // not failed itself (it would have said so), this rank says it.
  if (local == nullptr && served.refused == 0 && !served.rank0_failed)
    log_error(fmt::format("automode: {} (on MPI rank {}, which was sent no experiment)",
                          setup_error, race::mpi::rank()));
  race::mpi::finish();
  return local == nullptr ? 1 : 0;
}

void finish_mpi(const MpiStats& stats, bool failed) {
  if (!race::mpi::started()) return;
  // After a signal the workers leave without MPI_Finalize (mpirun or srun is ending the job),
  // so rank 0 does not wait in it for them either.
  if (StopSignals::stop_flag().load()) return;
  if (stats.abandoned && stats.abandoned()) return;
  race::mpi::release_workers(failed);
  race::mpi::finish();
}

#else

bool mpi_in_build() { return false; }

void start_mpi(const std::string& why, const std::string&) {
  throw race::RaceError(fmt::format(
      "{}: this build of automode has no MPI (configure it where MPI is installed: "
      "scripts/setup installs openmpi-bin and libopenmpi-dev); use --parallel N for threads",
      why));
}

bool mpi_started() { return false; }
int mpi_rank() { return 0; }
int mpi_size() { return 1; }

std::unique_ptr<race::Evaluator> make_mpi_evaluator(race::Evaluator&, MpiStats&) {
  throw race::RaceError("race: this build of automode has no MPI");
}

int serve_mpi(race::Evaluator*, const std::string&) { return 1; }

void finish_mpi(const MpiStats&, bool) {}

#endif

}  // namespace automode::runner
