#include "cluster/mpi_job.h"

#include <signal.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>
#include <thread>

#include <fmt/format.h>
#include <mpi.h>

#include "cluster/flight_wire.h"

namespace quadtune {

namespace {

enum Tag : int {
  kTagFly = 1,      // Rank 0 to a rank: the threads (int32), then encode_flights' bytes.
  kTagResults = 2,  // Back: a status byte (1 ok), its flying time (double), results or the error.
  kTagEnd = 3,      // Rank 0 to a rank: no more batches.
};

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// Waits for a message without spinning: OpenMPI's blocking calls poll at full speed, which takes
// a core from the ranks that fly (measured: the CPU time of a 2-rank tune doubled, the
// evaluations per second halved on a shared machine). Sleeps from 20 us up to 1 ms between
// looks, a delay small against a batch (tens of milliseconds and up).
MPI_Status wait_for(int source, int tag) {
  MPI_Status status;
  int arrived = 0;
  for (auto pause = std::chrono::microseconds(20);;
       pause = std::min(2 * pause, std::chrono::microseconds(1000))) {
    MPI_Iprobe(source, tag, MPI_COMM_WORLD, &arrived, &status);
    if (arrived) return status;
    std::this_thread::sleep_for(pause);
  }
}

// The next message from `source` with `tag`, whole.
std::vector<char> receive(int source, int tag, MPI_Status* status_out = nullptr) {
  MPI_Status status = wait_for(source, tag);
  int bytes = 0;
  MPI_Get_count(&status, MPI_BYTE, &bytes);
  std::vector<char> message(static_cast<std::size_t>(bytes));
  MPI_Recv(message.data(), bytes, MPI_BYTE, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD,
           MPI_STATUS_IGNORE);
  if (status_out) *status_out = status;
  return message;
}

}  // namespace

class MpiJob::Runner : public FlightRunner {
 public:
  explicit Runner(int size) : size_(size) {}

  void fly(const RolloutInputs* const* inputs, std::size_t count, RolloutResult* results,
           int threads) override {
    if (count == 0) return;
    const auto start = std::chrono::steady_clock::now();
    // Narrower lane groups where the batch has fewer full ones than ranks x threads.
    const std::vector<std::size_t> bounds = block_bounds(count, size_, threads);
    auto block_begin = [&](int r) { return bounds[r]; };
    std::vector<std::vector<char>> messages(size_);
    std::vector<MPI_Request> requests;
    for (int r = 1; r < size_; ++r) {
      const std::size_t begin = block_begin(r), end = block_begin(r + 1);
      if (begin == end) continue;
      // The threads (int32) ahead of the flights: every rank flies on as many as rank 0.
      std::vector<char>& m = messages[r];
      const std::int32_t each = threads;
      m = encode_flights(inputs + begin, end - begin);
      m.insert(m.begin(), reinterpret_cast<const char*>(&each),
               reinterpret_cast<const char*>(&each) + sizeof each);
      stats_.bytes_sent += static_cast<double>(m.size());
      requests.emplace_back();
      MPI_Isend(m.data(), static_cast<int>(m.size()), MPI_BYTE, r, kTagFly, MPI_COMM_WORLD,
                &requests.back());
    }
    // Delivered before rank 0 flies its own block: a message above OpenMPI's eager limit (4 kB
    // in shared memory) moves only while the sender is inside an MPI call, so a send left in
    // flight would hold every other rank idle until rank 0 had flown its block (measured: half
    // the evaluations per second).
    MPI_Waitall(static_cast<int>(requests.size()), requests.data(), MPI_STATUSES_IGNORE);
    std::vector<double> busy(size_, 0.0);
    std::exception_ptr error;
    try {
      fly_here(inputs, block_begin(1), results, threads);
    } catch (...) {
      error = std::current_exception();
    }
    busy[0] = seconds_since(start);
    std::string failure;
    for (int r = 1; r < size_; ++r) {
      const std::size_t begin = block_begin(r), end = block_begin(r + 1);
      if (begin == end) continue;
      const std::vector<char> reply = receive(r, kTagResults);
      stats_.bytes_received += static_cast<double>(reply.size());
      const std::size_t head = 1 + sizeof(double);
      if (reply.size() < head) throw std::runtime_error(fmt::format("rank {} sent no results", r));
      std::memcpy(&busy[r], reply.data() + 1, sizeof(double));
      const std::span<const char> body(reply.data() + head, reply.size() - head);
      if (reply[0] != 1) {
        if (failure.empty())
          failure = fmt::format("rank {}: {}", r, std::string(body.begin(), body.end()));
        continue;
      }
      decode_results(body, results + begin, end - begin);
    }
    if (error) std::rethrow_exception(error);
    if (!failure.empty()) throw std::runtime_error(failure);
    ++stats_.batches;
    stats_.flights += static_cast<long>(count);
    stats_.busiest_s += *std::max_element(busy.begin(), busy.end());
    double sum = 0.0;
    for (double b : busy) sum += b;
    stats_.mean_busy_s += sum / size_;
  }

  const MpiRunnerStats& stats() const { return stats_; }

 private:
  int size_;
  MpiRunnerStats stats_;
};

bool MpiJob::launched_by_mpi() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"}) {
    if (std::getenv(name) != nullptr) return true;
  }
  return false;
}

MpiJob::MpiJob(int* argc, char*** argv) {
  int provided = 0;
  MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
  if (rank_ == 0) {
    runner_ = std::make_unique<Runner>(size_);
  } else {
    // Only rank 0 decides when to stop; the others finish the batch in flight and wait for it.
    signal(SIGINT, SIG_IGN);
    signal(SIGTERM, SIG_IGN);
  }
}

MpiJob::~MpiJob() {
  if (rank_ == 0) {
    for (int r = 1; r < size_; ++r) MPI_Send(nullptr, 0, MPI_BYTE, r, kTagEnd, MPI_COMM_WORLD);
  }
  MPI_Finalize();
}

int MpiJob::serve() {
  for (;;) {
    const MPI_Status status = wait_for(0, MPI_ANY_TAG);
    if (status.MPI_TAG == kTagEnd) {
      MPI_Recv(nullptr, 0, MPI_BYTE, 0, kTagEnd, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      return 0;
    }
    const std::vector<char> message = receive(0, kTagFly);
    const auto start = std::chrono::steady_clock::now();
    std::vector<char> reply(1 + sizeof(double), 1);
    try {
      std::int32_t threads = 0;
      if (message.size() < sizeof threads) throw std::runtime_error("an empty batch message");
      std::memcpy(&threads, message.data(), sizeof threads);
      const DecodedFlights flights(
          std::span<const char>(message.data() + sizeof threads, message.size() - sizeof threads));
      std::vector<RolloutResult> results(flights.size());
      fly_here(flights.inputs(), flights.size(), results.data(), threads);
      const std::vector<char> bytes = encode_results(results);
      reply.insert(reply.end(), bytes.begin(), bytes.end());
    } catch (const std::exception& e) {
      reply.assign(1 + sizeof(double), 0);
      const std::string what = e.what();
      reply.insert(reply.end(), what.begin(), what.end());
    }
    const double busy = seconds_since(start);
    std::memcpy(reply.data() + 1, &busy, sizeof busy);
    MPI_Send(reply.data(), static_cast<int>(reply.size()), MPI_BYTE, 0, kTagResults,
             MPI_COMM_WORLD);
  }
}

FlightRunner& MpiJob::runner() {
  if (!runner_) throw std::logic_error("only rank 0 hands out flights");
  return *runner_;
}

const MpiRunnerStats& MpiJob::stats() const {
  if (!runner_) throw std::logic_error("only rank 0 hands out flights");
  return runner_->stats();
}

}  // namespace quadtune
