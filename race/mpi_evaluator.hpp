#pragma once
// A race's experiments spread over the ranks of an MPI job (docs/mpi.md). Rank 0 runs the race
// with an MpiEvaluator; every other rank calls serve() with the evaluator it runs experiments
// with (the caller chooses it: this library knows nothing of what is evaluated). A batch goes
// out in chunks, one message each, the next chunk to the first idle worker; rank 0 evaluates
// chunks too, one at a time on a thread of its own, as one more worker. Results come back in
// batch order, so the race, and
// its journal, cannot tell who evaluated what. Built only when CMake finds MPI
// (AUTOMODE_HAVE_MPI).
#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

#include "race/evaluator.hpp"
#include "race/process_evaluator.hpp"

namespace automode::race::mpi {

// MPI for this process (MPI_COMM_WORLD). start() is idempotent; finish() calls MPI_Finalize
// once, when started.
void start();
bool started();
int rank();
int size();
void finish();
// Rank 0: tells every worker to return from serve(), once (for a rank 0 that ends without an
// MpiEvaluator too, e.g. after a failed set-up: `failed`, which serve() reports).
void release_workers(bool failed = false);

class MpiEvaluator final : public StreamingEvaluator {
 public:
  // `local` evaluates rank 0's share (called from a thread of this evaluator's, never two
  // calls at once); both must outlive this. When `stop` is raised,
  // evaluate() throws RaceError("interrupted ...") without waiting for the chunks in flight.
  explicit MpiEvaluator(Evaluator& local, const std::atomic<bool>* stop = nullptr);
  ~MpiEvaluator() override;
  using StreamingEvaluator::evaluate;
  // A worker's failure (its error text, after the retries its evaluator makes) ends the batch
  // once the other chunks in flight are back (their results are reported first), as a
  // RaceError naming the rank.
  std::vector<Result> evaluate(const std::vector<Experiment>& batch,
                               const Listener& on_result) override;
  bool reevaluates() const override { return local_.reevaluates(); }

  // Tells every worker to return from serve(), once the chunks in flight are back (at once
  // when interrupted). Idempotent; the destructor calls it. A plain stop: a failed set-up
  // has no MpiEvaluator, or releases the workers with release_workers(true) first.
  void stop_workers();
  // Experiments each rank evaluated (index = rank).
  const std::vector<std::uint64_t>& experiments_per_rank() const { return per_rank_; }
  // True when the last evaluate() ended (interrupted, or by an error) with chunks still on
  // workers: rank 0 then leaves without MPI_Finalize (which would wait for them), and mpirun
  // ends the job.
  bool abandoned_work() const { return in_flight_ > 0; }

 private:
  Evaluator& local_;
  const std::atomic<bool>* stop_;
  std::vector<std::uint64_t> per_rank_;
  std::uint64_t next_chunk_ = 0;
  int in_flight_ = 0;
  bool stopped_ = false;
};

// What a worker's serve() did.
struct Served {
  std::uint64_t experiments = 0;  // evaluated
  std::uint64_t refused = 0;      // chunks answered with the set-up error
  bool rank0_failed = false;      // rank 0 said stop after its own set-up failed (it prints that)
};

// A worker's loop (rank >= 1): evaluates each chunk rank 0 sends with `local` until rank 0
// says stop. With `local` null (its set-up failed), answers every chunk with `setup_error`.
// Returns early, without a message, when `stop` is raised (a signal: the job is being taken
// down).
Served serve(Evaluator* local, const std::string& setup_error,
             const std::atomic<bool>* stop = nullptr);

}  // namespace automode::race::mpi
