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
  kTagFly = 1,      // Rank 0 to a rank: encode_batch's bytes.
  kTagResults = 2,  // Back: encode_reply's or encode_error_reply's.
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
    const std::uint64_t batch = batches_begun_++;
    // Narrower lane groups where the batch has fewer full ones than ranks x threads.
    const std::vector<std::size_t> bounds = block_bounds(count, size_, threads);
    auto sent_to = [&](int r) { return bounds[r] != bounds[r + 1]; };
    // Every message is made before the first is sent: nothing that throws comes between a send
    // and the receive of its reply. Every rank flies on as many threads as rank 0.
    std::vector<std::vector<char>> messages(size_);
    for (int r = 1; r < size_; ++r) {
      if (sent_to(r))
        messages[r] = encode_batch(batch, threads, inputs + bounds[r], bounds[r + 1] - bounds[r]);
    }
    std::vector<MPI_Request> requests;
    for (int r = 1; r < size_; ++r) {
      if (!sent_to(r)) continue;
      stats_.bytes_sent += static_cast<double>(messages[r].size());
      requests.emplace_back();
      MPI_Isend(messages[r].data(), static_cast<int>(messages[r].size()), MPI_BYTE, r, kTagFly,
                MPI_COMM_WORLD, &requests.back());
    }
    // Delivered before rank 0 flies its own block: a message above OpenMPI's eager limit (4 kB
    // in shared memory) moves only while the sender is inside an MPI call, so a send left in
    // flight would hold every other rank idle until rank 0 had flown its block (measured: half
    // the evaluations per second).
    MPI_Waitall(static_cast<int>(requests.size()), requests.data(), MPI_STATUSES_IGNORE);
    std::vector<double> busy(size_, 0.0);
    std::exception_ptr error;
    try {
      fly_here(inputs, bounds[1], results, threads);
    } catch (...) {
      error = std::current_exception();
    }
    busy[0] = seconds_since(start);
    // Every reply is received before any is read, so that a failure leaves none queued for the
    // next batch to take for its own.
    std::vector<std::vector<char>> replies(size_);
    for (int r = 1; r < size_; ++r) {
      if (!sent_to(r)) continue;
      replies[r] = receive(r, kTagResults);
      stats_.bytes_received += static_cast<double>(replies[r].size());
    }
    if (error) std::rethrow_exception(error);
    read_replies(batch, replies, bounds, results, busy);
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
  std::uint64_t batches_begun_ = 0;  // The next batch's number, as its messages carry it.
  MpiRunnerStats stats_;
};

bool MpiJob::launched_by_mpi() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"}) {
    if (std::getenv(name) != nullptr) return true;
  }
  return false;
}

std::string thread_level_problem(int provided) {
  if (provided >= MPI_THREAD_FUNNELED) return "";
  return fmt::format(
      "the MPI library provides thread level {} (MPI_THREAD_SINGLE), and quadtune needs "
      "MPI_THREAD_FUNNELED ({}): its OpenMP threads fly while the main thread calls MPI",
      provided, MPI_THREAD_FUNNELED);
}

MpiJob::MpiJob(int* argc, char*** argv) {
  int provided = 0;
  MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided);
  // Every rank has the same library, so every rank refuses: none is left waiting for the others.
  if (const std::string problem = thread_level_problem(provided); !problem.empty()) {
    MPI_Finalize();
    throw std::runtime_error(problem);
  }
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
    std::uint64_t batch = 0;
    std::vector<char> reply;
    try {
      const BatchMessage m = decode_batch(message);
      batch = m.batch;
      const DecodedFlights flights(m.flights);
      std::vector<RolloutResult> results(flights.size());
      fly_here(flights.inputs(), flights.size(), results.data(), m.threads);
      reply = encode_reply(batch, seconds_since(start), results);
    } catch (const std::exception& e) {
      reply = encode_error_reply(batch, seconds_since(start), e.what());
    }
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
