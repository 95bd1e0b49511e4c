#include "race/mpi_evaluator.hpp"

#include <fmt/format.h>
#include <mpi.h>

#include <algorithm>
#include <chrono>
#include <deque>
#include <exception>
#include <future>
#include <map>
#include <optional>
#include <thread>

#include "race/error.hpp"
#include "race/mpi_wire.hpp"

namespace automode::race::mpi {
namespace {

enum Tag : int { kWork = 1, kResults = 2, kFailed = 3, kStop = 4 };

bool g_started = false;
bool g_finished = false;
bool g_released = false;

void check(int rc, const char* what) {
  if (rc == MPI_SUCCESS) return;
  char text[MPI_MAX_ERROR_STRING];
  int length = 0;
  MPI_Error_string(rc, text, &length);
  throw RaceError(fmt::format("MPI: {} failed: {}", what, std::string(text, length)));
}

void send(int to, int tag, const std::vector<char>& bytes) {
  check(MPI_Send(bytes.data(), static_cast<int>(bytes.size()), MPI_BYTE, to, tag, MPI_COMM_WORLD),
        "MPI_Send");
}

// The next message when one has arrived (its source, tag and bytes). Polling with a short
// sleep between calls rather than a blocking receive: Open MPI's blocking calls spin, and an
// idle rank would take a core from the busy ones.
bool poll(int& source, int& tag, std::vector<char>& bytes) {
  int flag = 0;
  MPI_Status status;
  check(MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status), "MPI_Iprobe");
  if (flag == 0) return false;
  int count = 0;
  check(MPI_Get_count(&status, MPI_BYTE, &count), "MPI_Get_count");
  bytes.resize(static_cast<std::size_t>(count));
  check(MPI_Recv(bytes.data(), count, MPI_BYTE, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD,
                 MPI_STATUS_IGNORE),
        "MPI_Recv");
  source = status.MPI_SOURCE;
  tag = status.MPI_TAG;
  return true;
}

void nap() { std::this_thread::sleep_for(std::chrono::microseconds(200)); }

bool raised(const std::atomic<bool>* stop) { return stop != nullptr && stop->load(); }

}  // namespace

void start() {
  if (g_started) return;
  int provided = 0;
  // Only the thread that called start() calls MPI; evaluators may run threads of their own.
  check(MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided), "MPI_Init_thread");
  g_started = true;
  if (provided < MPI_THREAD_FUNNELED)
    throw RaceError("MPI: this MPI library gives no thread support (MPI_THREAD_FUNNELED)");
}

bool started() { return g_started && !g_finished; }

int rank() {
  int r = 0;
  if (started()) check(MPI_Comm_rank(MPI_COMM_WORLD, &r), "MPI_Comm_rank");
  return r;
}

int size() {
  int n = 1;
  if (started()) check(MPI_Comm_size(MPI_COMM_WORLD, &n), "MPI_Comm_size");
  return n;
}

void finish() {
  if (!started()) return;
  g_finished = true;
  MPI_Finalize();
}

MpiEvaluator::MpiEvaluator(Evaluator& local, const std::atomic<bool>* stop)
    : local_(local), stop_(stop), per_rank_(static_cast<std::size_t>(size()), 0) {}

MpiEvaluator::~MpiEvaluator() {
  try {
    stop_workers();
  } catch (const std::exception&) {
    // A failed send at exit: mpirun ends the job when rank 0 leaves.
  }
}

std::vector<Result> MpiEvaluator::evaluate(const std::vector<Experiment>& batch,
                                           const Listener& on_result) {
  std::vector<Result> results(batch.size());
  auto* streaming = dynamic_cast<StreamingEvaluator*>(&local_);
  const auto run_locally = [&](std::size_t first, std::size_t count) {
    const std::vector<Experiment> part(batch.begin() + static_cast<std::ptrdiff_t>(first),
                                       batch.begin() + static_cast<std::ptrdiff_t>(first + count));
    Listener relay;
    if (on_result) relay = [&](std::size_t k, const Result& r) { on_result(first + k, r); };
    const std::vector<Result> got =
        streaming ? streaming->evaluate(part, relay) : local_.evaluate(part);
    if (got.size() != count)
      throw RaceError(fmt::format("MPI: rank 0's evaluator returned {} results for {} experiments",
                                  got.size(), count));
    for (std::size_t k = 0; k < count; ++k) {
      results[first + k] = got[k];
      if (!streaming && on_result) on_result(first + k, got[k]);
    }
    per_rank_[0] += count;
  };
  const int ranks = size();
  if (ranks == 1 || batch.empty()) {
    run_locally(0, batch.size());
    return results;
  }

  // Chunks of about a quarter of an equal share, so a slow chunk can be balanced by others.
  // Rank 0's own share runs on a thread of its own, one chunk at a time, as one more worker:
  // this thread only sends, receives and reports, so a result that arrives is handed on and
  // the next chunk sent at once (a rank 0 that evaluated in this thread would leave a worker
  // idle for as long as its own chunk takes).
  const std::size_t n = batch.size();
  const std::size_t chunk = std::max<std::size_t>(1, n / (4 * static_cast<std::size_t>(ranks)));
  struct Sent {
    int rank;
    std::size_t first, count;
  };
  std::map<std::uint64_t, Sent> sent;
  std::deque<int> idle;
  for (int r = 1; r < ranks; ++r) idle.push_back(r);
  std::size_t next = 0;
  std::optional<std::string> failure;
  // Rank 0's chunk in flight: its range and its results (or error) to come.
  std::size_t local_first = 0, local_count = 0;
  std::future<std::vector<Result>> local;
  const auto start_local = [&] {
    local_first = next;
    local_count = std::min(chunk, n - next);
    next += local_count;
    std::vector<Experiment> part(
        batch.begin() + static_cast<std::ptrdiff_t>(local_first),
        batch.begin() + static_cast<std::ptrdiff_t>(local_first + local_count));
    local = std::async(std::launch::async,
                       [this, part = std::move(part)] { return local_.evaluate(part); });
  };
  // However the batch ends (an interrupt, a failed journal write in on_result, a bad message),
  // the chunks still on workers are counted: rank 0 must then not wait for them at the end.
  struct CountInFlight {
    int& in_flight;
    const std::map<std::uint64_t, Sent>& sent;
    ~CountInFlight() { in_flight = static_cast<int>(sent.size()); }
  } count_in_flight{in_flight_, sent};
  while (true) {
    if (raised(stop_))
      throw RaceError(fmt::format("interrupted ({} chunk{} in flight on other MPI ranks)",
                                  sent.size(), sent.size() == 1 ? "" : "s"));
    while (!failure && next < n && !idle.empty()) {
      const int to = idle.front();
      idle.pop_front();
      const std::size_t count = std::min(chunk, n - next);
      const std::uint64_t id = next_chunk_++;
      send(to, kWork, encode_experiments(id, batch, next, count));
      sent[id] = Sent{to, next, count};
      next += count;
    }
    if (!failure && next < n && !local.valid()) start_local();
    bool received = false;
    int source = 0, tag = 0;
    std::vector<char> bytes;
    while (poll(source, tag, bytes)) {
      received = true;
      if (tag != kResults && tag != kFailed)
        throw RaceError(fmt::format("MPI: unexpected message (tag {}) from rank {}", tag, source));
      std::uint64_t id = 0;
      std::vector<Result> got;
      std::string message;
      if (tag == kResults)
        got = decode_results(bytes, id);
      else
        message = decode_failure(bytes, id);
      const auto at = sent.find(id);
      if (at == sent.end() || at->second.rank != source)
        throw RaceError(
            fmt::format("MPI: rank {} answered chunk {}, which it was not given", source, id));
      if (tag == kResults && got.size() != at->second.count)
        throw RaceError(
            fmt::format("MPI: rank {} returned {} results for the {} experiments of chunk {}",
                        source, got.size(), at->second.count, id));
      const Sent s = at->second;
      sent.erase(at);
      idle.push_back(source);
      if (tag == kFailed) {
        if (!failure) failure = fmt::format("{} (on MPI rank {})", message, source);
        continue;
      }
      for (std::size_t k = 0; k < s.count; ++k) {
        results[s.first + k] = got[k];
        if (on_result) on_result(s.first + k, got[k]);
      }
      per_rank_[static_cast<std::size_t>(source)] += s.count;
    }
    if (local.valid() && local.wait_for(std::chrono::seconds(0)) == std::future_status::ready) {
      received = true;
      try {
        const std::vector<Result> got = local.get();
        if (got.size() != local_count)
          throw RaceError(
              fmt::format("MPI: rank 0's evaluator returned {} results for {} experiments",
                          got.size(), local_count));
        for (std::size_t k = 0; k < local_count; ++k) {
          results[local_first + k] = got[k];
          if (on_result) on_result(local_first + k, got[k]);
        }
        per_rank_[0] += local_count;
      } catch (const std::exception& error) {
        if (raised(stop_)) throw;
        if (!failure) failure = fmt::format("{} (on MPI rank 0)", error.what());
      }
    }
    if (sent.empty() && !local.valid() && (failure || next >= n)) break;
    if (!received) nap();
  }
  if (failure) throw RaceError(*failure);
  return results;
}

void MpiEvaluator::stop_workers() {
  if (stopped_ || !started()) return;
  stopped_ = true;
  release_workers();
}

void release_workers(bool failed) {
  if (!started() || g_released) return;
  g_released = true;
  for (int r = 1; r < size(); ++r) send(r, kStop, std::vector<char>(failed ? 1 : 0, 'F'));
}

Served serve(Evaluator* local, const std::string& setup_error, const std::atomic<bool>* stop) {
  Served served;
  std::vector<char> bytes;
  while (!raised(stop)) {
    int source = 0, tag = 0;
    if (!poll(source, tag, bytes)) {
      nap();
      continue;
    }
    if (tag == kStop) {
      served.rank0_failed = !bytes.empty();
      return served;
    }
    if (tag != kWork || source != 0)
      throw RaceError(fmt::format("MPI: unexpected message (tag {}) from rank {}", tag, source));
    std::uint64_t id = 0;
    const std::vector<WireExperiment> wire = decode_experiments(bytes, id);
    if (local == nullptr) {
      send(0, kFailed, encode_failure(id, setup_error));
      ++served.refused;
      continue;
    }
    std::vector<Experiment> batch;
    batch.reserve(wire.size());
    for (const WireExperiment& w : wire) batch.push_back(w.experiment);
    std::vector<Result> results;
    try {
      results = local->evaluate(batch);
    } catch (const std::exception& error) {
      if (raised(stop)) return served;
      send(0, kFailed, encode_failure(id, error.what()));
      continue;
    }
    send(0, kResults, encode_results(id, results));
    served.experiments += batch.size();
  }
  return served;
}

}  // namespace automode::race::mpi
