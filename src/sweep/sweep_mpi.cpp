// The MPI engine of run_sweep_mpi() (compiled only when CMake finds MPI: COOP_WITH_MPI).
// Rank 0 hands out points one at a time, keeping two queued per worker rank (dynamic
// assignment: a slow point holds only its own rank), evaluates points on a second thread as
// well, and alone writes the records file and the final files. Only rank 0's main thread calls MPI
// (MPI_THREAD_FUNNELED).

// The C API only: OpenMPI's deprecated C++ bindings do not compile cleanly with -Wextra.
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <fmt/format.h>
#include <mpi.h>

#include <chrono>
#include <cstdlib>
#include <exception>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include "coop/io/scenario.hpp"
#include "coop/sim/simulator.hpp"
#include "coop/sweep/sweep_runner.hpp"
#include "sweep_session.hpp"

namespace coop {

namespace {

constexpr int kTagResult = 1;       // worker → 0: record lines of its last point (or none)
constexpr int kTagInterrupted = 2;  // worker → 0: stopped by a signal
constexpr int kTagError = 3;        // worker → 0: an exception's message
constexpr int kTagWork = 4;         // 0 → worker: the index of a point
constexpr int kTagStop = 5;         // 0 → worker: no more points

enum Failure : long { kNone = 0, kFolder = 1, kOther = 2 };

// How often rank 0 looks for a worker's message; a worker has its next point queued meanwhile.
constexpr std::chrono::milliseconds kPollPeriod{1};

}  // namespace

bool mpi_launched() {
  return std::getenv("OMPI_COMM_WORLD_SIZE") != nullptr || std::getenv("PMI_SIZE") != nullptr ||
         std::getenv("PMIX_RANK") != nullptr;
}

void mpi_initialize(int* argc, char*** argv) {
  if (!mpi_launched()) return;
  int provided = 0;
  MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided);
}

void mpi_finalize() {
  int initialized = 0;
  int finalized = 0;
  MPI_Initialized(&initialized);
  MPI_Finalized(&finalized);
  if (initialized != 0 && finalized == 0) MPI_Finalize();
}

int mpi_rank() {
  int initialized = 0;
  MPI_Initialized(&initialized);
  if (initialized == 0) return 0;
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  return rank;
}

SweepOutcome run_sweep_mpi(const SweepSpec& spec, const std::filesystem::path& dir,
                           const SweepOptions& options) {
  using Clock = std::chrono::steady_clock;
  const Clock::time_point t0 = Clock::now();
  int rank = 0;
  int size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  const std::filesystem::path keep = options.keep_runs ? dir / "runs" : std::filesystem::path();
  // [failure, total, resumed, ran, interrupted, assembled], broadcast from rank 0 at the end.
  long result[6] = {kNone, 0, 0, 0, 0, 0};
  std::string message;
  if (rank == 0) {
    std::unique_ptr<internal::SweepSession> session;
    try {
      session = std::make_unique<internal::SweepSession>(spec, dir, options,
                                                         internal::writer_name(options.shard));
    } catch (const SweepFolderError& e) {
      result[0] = kFolder;
      message = e.what();
    } catch (const std::exception& e) {
      result[0] = kOther;
      message = e.what();
    }
    std::mutex mutex;
    std::size_t next = 0;
    bool interrupted = false;
    bool failed = result[0] != kNone;
    const auto take = [&](std::size_t* index) {
      const std::lock_guard<std::mutex> lock(mutex);
      if (failed || interrupted || (options.stop != nullptr && options.stop->load()) || !session ||
          next >= session->pending().size()) {
        return false;
      }
      *index = session->pending()[next++];
      return true;
    };
    const auto fail = [&](long kind, const std::string& what) {
      const std::lock_guard<std::mutex> lock(mutex);
      if (!failed) {
        result[0] = kind;
        message = what;
      }
      failed = true;
    };
    if (session && options.progress) {
      options.progress(session->resumed(), session->total(), session->resumed());
    }
    std::thread local([&] {
      std::size_t index = 0;
      std::optional<ScenarioDocument> document;
      while (take(&index)) {
        try {
          if (!document) document.emplace(spec.scenario_text, spec.scenario_path);
          session->record(
              internal::record_lines(evaluate_point(spec, *document, index, options.stop, keep)));
        } catch (const SimulationInterrupted&) {
          const std::lock_guard<std::mutex> lock(mutex);
          interrupted = true;
        } catch (const std::exception& e) {
          fail(kOther, e.what());
        }
      }
    });
    // Each worker holds up to two assignments: the next point is already waiting when it sends
    // a result, so it never idles for rank 0's reply.
    std::vector<int> in_flight(static_cast<std::size_t>(size), 0);
    std::vector<char> greeted(static_cast<std::size_t>(size), 0);
    std::vector<char> stop_sent(static_cast<std::size_t>(size), 0);
    const auto assign = [&](int worker) {  // one more point, or the stop
      const auto w = static_cast<std::size_t>(worker);
      std::size_t index = 0;
      if (take(&index)) {
        const unsigned long long i = index;
        MPI_Send(&i, 1, MPI_UNSIGNED_LONG_LONG, worker, kTagWork, MPI_COMM_WORLD);
        ++in_flight[w];
      } else {
        const unsigned long long none = 0;
        MPI_Send(&none, 1, MPI_UNSIGNED_LONG_LONG, worker, kTagStop, MPI_COMM_WORLD);
        stop_sent[w] = 1;
      }
    };
    int active = size - 1;
    std::string buffer;
    while (active > 0) {
      MPI_Status status;
      // Not MPI_Probe: OpenMPI's blocking calls spin, and this rank's worker thread needs the
      // core (on 2 cores, 2 ranks with a spinning coordinator ran 1.6x slower than 2 threads).
      for (int arrived = 0;;) {
        MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &arrived, &status);
        if (arrived != 0) break;
        std::this_thread::sleep_for(kPollPeriod);
      }
      int count = 0;
      MPI_Get_count(&status, MPI_CHAR, &count);
      buffer.assign(static_cast<std::size_t>(count), '\0');
      MPI_Recv(buffer.data(), count, MPI_CHAR, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD,
               MPI_STATUS_IGNORE);
      const int worker = status.MPI_SOURCE;
      const auto w = static_cast<std::size_t>(worker);
      if (status.MPI_TAG == kTagInterrupted || status.MPI_TAG == kTagError) {
        if (status.MPI_TAG == kTagError) {
          fail(kOther, buffer);
        } else {
          const std::lock_guard<std::mutex> lock(mutex);
          interrupted = true;
        }
        --active;
        continue;
      }
      if (greeted[w] == 0) {  // its first message, empty: two assignments
        greeted[w] = 1;
        assign(worker);
        if (stop_sent[w] == 0) assign(worker);
      } else {
        --in_flight[w];
        try {
          session->record(buffer);
        } catch (const std::exception& e) {
          fail(kOther, e.what());
        }
        if (stop_sent[w] == 0) assign(worker);
      }
      if (stop_sent[w] != 0 && in_flight[w] == 0) --active;
    }
    local.join();
    if (session) {
      result[1] = static_cast<long>(session->total());
      result[2] = static_cast<long>(session->resumed());
      result[3] = static_cast<long>(session->ran());
      const bool stopped = interrupted || (options.stop != nullptr && options.stop->load() &&
                                           session->resumed() + session->ran() < session->total());
      result[4] = stopped ? 1 : 0;
      if (result[0] == kNone && !stopped && options.shard.count == 1) {
        try {
          result[5] = internal::assemble(spec, dir) == 0 ? 1 : 0;
        } catch (const std::exception& e) {
          result[0] = kOther;
          message = e.what();
        }
      }
    }
  } else {
    std::string lines;
    MPI_Send(lines.data(), 0, MPI_CHAR, 0, kTagResult, MPI_COMM_WORLD);
    std::optional<ScenarioDocument> document;
    for (;;) {
      unsigned long long index = 0;
      MPI_Status status;
      MPI_Recv(&index, 1, MPI_UNSIGNED_LONG_LONG, 0, MPI_ANY_TAG, MPI_COMM_WORLD, &status);
      if (status.MPI_TAG == kTagStop) break;
      try {
        if (!document) document.emplace(spec.scenario_text, spec.scenario_path);
        lines = internal::record_lines(
            evaluate_point(spec, *document, static_cast<std::size_t>(index), options.stop, keep));
        MPI_Send(lines.data(), static_cast<int>(lines.size()), MPI_CHAR, 0, kTagResult,
                 MPI_COMM_WORLD);
      } catch (const SimulationInterrupted&) {
        MPI_Send(lines.data(), 0, MPI_CHAR, 0, kTagInterrupted, MPI_COMM_WORLD);
        break;
      } catch (const std::exception& e) {
        const std::string what = fmt::format("rank {}: {}", rank, e.what());
        MPI_Send(what.data(), static_cast<int>(what.size()), MPI_CHAR, 0, kTagError,
                 MPI_COMM_WORLD);
        break;
      }
    }
  }
  MPI_Bcast(result, 6, MPI_LONG, 0, MPI_COMM_WORLD);
  if (result[0] != kNone) {
    if (rank != 0) message = "the sweep failed on rank 0";
    if (result[0] == kFolder) throw SweepFolderError(message);
    throw std::runtime_error(message);
  }
  SweepOutcome outcome;
  outcome.total = static_cast<std::size_t>(result[1]);
  outcome.resumed = static_cast<std::size_t>(result[2]);
  outcome.ran = static_cast<std::size_t>(result[3]);
  outcome.interrupted = result[4] != 0;
  outcome.assembled = result[5] != 0;
  outcome.wall_time_s = std::chrono::duration<double>(Clock::now() - t0).count();
  return outcome;
}

}  // namespace coop
