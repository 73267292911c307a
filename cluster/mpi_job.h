// The processes of an MPI job (mpirun, Slurm's srun): rank 0 runs the command as a single
// process would and writes every file; every other rank only flies the batches of rollouts rank 0
// hands it, until rank 0 ends. Rank 0 installs an MpiFlightRunner, so the Evaluator and the
// sweep spread each batch over the ranks without knowing it.
//
// Split: each batch is cut into one contiguous block of lane groups per rank, sizes within one
// group of each other, the groups narrower where the batch has fewer full ones than ranks x
// threads (block_bounds, tuner/flight_runner.h; static blocks: see README, Many processes, for
// the measured balance), and rank 0 flies the first block while the others fly theirs. Results come
// back into the slots of their flights, so every file is byte for byte what one process writes.
//
// Signals: rank 0 handles SIGINT and SIGTERM as a single process does (after the batch in flight,
// with every file complete); the other ranks ignore them, so that the batch in flight finishes
// on every rank, and end when rank 0 tells them to.
#pragma once

#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "tuner/flight_runner.h"

namespace quadtune {

// What the runner measured, for `quadtune bench` under mpirun.
struct MpiRunnerStats {
  long batches = 0;
  long flights = 0;
  double bytes_sent = 0.0;      // Rank 0 to the other ranks, flights.
  double bytes_received = 0.0;  // Back, results.
  // Summed over batches: the busiest rank's flying time, and the mean rank's.
  double busiest_s = 0.0;
  double mean_busy_s = 0.0;
};

// Why the thread level MPI_Init_thread provided will not do (below MPI_THREAD_FUNNELED), or "".
std::string thread_level_problem(int provided);

class MpiJob {
 public:
  // Whether an MPI launcher started this process (its rank in the environment: OpenMPI's
  // mpirun, or PMIx/PMI as Slurm's srun sets them). Without one, main never touches MPI, so the
  // same binary runs as a single process with no MPI start-up at all.
  static bool launched_by_mpi();

  // Joins the job (MPI_Init_thread, funneled: only the main thread calls MPI). Throws
  // std::runtime_error (thread_level_problem) when the library cannot give that level, after
  // MPI_Finalize.
  MpiJob(int* argc, char*** argv);
  // Rank 0: tells the other ranks to end. Every rank: MPI_Finalize.
  ~MpiJob();
  MpiJob(const MpiJob&) = delete;
  MpiJob& operator=(const MpiJob&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }

  // The other ranks: fly what rank 0 sends until it ends; returns the exit code (0, or 1 after
  // printing why a batch could not be flown).
  int serve();

  // Rank 0: the runner to install (tuner/flight_runner.h).
  FlightRunner& runner();
  const MpiRunnerStats& stats() const;

 private:
  class Runner;
  int rank_ = 0;
  int size_ = 1;
  std::unique_ptr<Runner> runner_;
};

}  // namespace quadtune
