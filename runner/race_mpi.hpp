#pragma once
// `automode race` and `automode evostick design` over MPI (docs/mpi.md): starting MPI, rank 0's evaluator, the workers' loop,
// the end of the job. The MPI transport itself is race/mpi_evaluator.hpp; in a build without
// MPI (AUTOMODE_HAVE_MPI unset) start_mpi() refuses with a message and nothing else is reached.
#include <cstdint>
#include <exception>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "race/evaluator.hpp"

namespace automode::runner {

// Rank 0's view of its MPI evaluator (empty functions without one).
struct MpiStats {
  std::function<std::vector<std::uint64_t>()> per_rank;  // experiments each rank evaluated
  std::function<bool()> abandoned;                       // interrupted with chunks still on workers
};

bool mpi_in_build();
// Starts MPI for `why` (the message's start: what asked for it, e.g. "race: mpi = 1") in
// `command` ("race", "evostick design"). Throws RaceError when this build has no MPI or when
// the process was not started by mpirun (or srun).
void start_mpi(const std::string& why, const std::string& command);
bool mpi_started();
int mpi_rank();
int mpi_size();

// Rank 0's evaluator: spreads batches over the workers and evaluates with `local` (which must
// outlive it) when they are all busy; fills `stats`.
std::unique_ptr<race::Evaluator> make_mpi_evaluator(race::Evaluator& local, MpiStats& stats);

// A worker's whole run: evaluates rank 0's chunks with `local` until told to stop (with
// `local` null, answers each with `setup_error`: its set-up failed), then ends MPI. Returns
// the exit status: 0, 1 after a failed set-up, a signal's status when interrupted.
int serve_mpi(race::Evaluator* local, const std::string& setup_error);

// Rank 0 leaves: tells the workers to stop (`failed`: rank 0's own set-up failed and it prints
// that, so a worker whose set-up failed the same way need not) and ends MPI; after a signal, or an
// error that left chunks on workers, ends nothing (MPI_Finalize would wait for them) and lets
// mpirun end the job.
void finish_mpi(const MpiStats& stats, bool failed = false);

// Rank 0 whose own set-up failed with `error`: prints the error line first (once the workers
// exit 1, mpirun may end this rank before main() would print it), then releases the workers
// (finish_mpi with `failed`; a failed stop message is ignored: mpirun ends the job anyway).
// Returns the exit status, 1.
int fail_mpi_setup(const std::exception& error, const MpiStats& stats);

// Rank 0's finish_mpi() when the scope ends, however it ends (a failed send at exit is
// ignored: mpirun ends the job when rank 0 leaves). Does nothing when `mpi` is false.
class MpiJobEnd {
 public:
  MpiJobEnd(const MpiStats& stats, bool mpi) : stats_(stats), mpi_(mpi) {}
  ~MpiJobEnd();
  MpiJobEnd(const MpiJobEnd&) = delete;
  MpiJobEnd& operator=(const MpiJobEnd&) = delete;

 private:
  const MpiStats& stats_;
  bool mpi_;
};

}  // namespace automode::runner
