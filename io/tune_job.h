// The options of `quadtune tune` and the job they describe, checked before any work starts.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "io/flight_options.h"
#include "io/option_parsing.h"
#include "io/scenario_options.h"
#include "tuner/search_space.h"
#include "tuner/tune.h"

namespace quadtune {

// --help, --config, --out, --threads, --resume, --overwrite, --plot: options that never change the
// result and so stay out of config.ini.
po::options_description tune_cli_options();
// The same for `command` (tune, pareto), whose --out defaults to `default_out`.
po::options_description run_cli_options(const std::string& command, const std::string& default_out);
// Options for tests only, left out of --help: --checkpoint-seconds S (default 5; 0 checkpoints
// after every batch) and --test-interrupt-after N (the process sends itself SIGINT once N
// evaluations are recorded, to interrupt at a known point).
po::options_description tune_hidden_options();
// --algo, --budget, --population, --polish, ... : the search, then gain_space_options().
po::options_description search_options();
// --free, --no-ties, --bounds, --noise-streams, --validation-plants: what is searched, how the
// noise is drawn and how the result is validated; shared by tune and pareto.
po::options_description gain_space_options();
// Everything config.ini holds: search, cost and flight options.
po::options_description tune_configurable_options();

// The default tune's training plants: the nominal plant, the nominal plant with a Crazyflie's
// sensor noise, the hardest corner of the perturbation box and five random perturbed plants
// (docs/tune.md, "The default tune").
inline constexpr int kDefaultTrainingPlants = 8;

struct TuneJob {
  FlightSetup flight;
  TuningProblem problem;
  TuneSettings settings;
  GainBounds bounds;
  std::vector<bool> free;  // Over gain_names(flight.gains.controller).
  bool ties = true;
  int scenario_count = 1;
  ScenarioSetOptions scenario_set;  // The training set's options; validation draws alike.
  int validation_plants = 16;       // Held-out perturbed plants flown after the search.
  // What each training scenario flies (ScenarioSet::trajectories: "" for the flight's own).
  std::vector<std::string> scenario_trajectory_specs;
  // Whether the training scenarios' tracking scales come from the start gains' flights
  // (reference_tracking_scales), set on the problem when the run starts.
  bool reference_scales = false;
  std::string out;
  int threads = 1;
  double checkpoint_seconds = 5.0;
  long interrupt_after = 0;  // 0: never.
};

// Reads and checks every option, including those that involve several (the budget against the
// scenarios, the bounds against the start gains); throws UsageError naming the option. Reads the
// gains file but writes nothing and flies nothing.
TuneJob read_job(const po::variables_map& vm);
// The part of read_job that tune and pareto share: flight, scenario set, cost, searched gains,
// validation, --out, --threads and the hidden test options; `settings` holds only the seed.
TuneJob read_gain_job(const po::variables_map& vm);

// `args` (tune's words, without --resume) parsed against tune's options, its preset applied: what
// tune reads its job from (read_job). Throws UsageError.
po::variables_map read_tune_arguments(const std::vector<std::string>& args);

// With --tracking-scales reference, sets the job's per-scenario tracking scales from the start
// gains' flights (reference_tracking_scales) on job.threads threads, as tune does before its
// search; otherwise nothing.
void set_reference_scales(TuneJob& job);

// The search space of a job; throws UsageError.
SearchSpace make_search_space(const TuneJob& job);

}  // namespace quadtune
