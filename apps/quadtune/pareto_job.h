// The options of `quadtune pareto` and the job they describe. The flight, scenario-set, cost,
// searched-gains and validation options are tune's (io/tune_job.h), read by the same code; the
// search options are pareto's own.
#pragma once

#include <string>
#include <vector>

#include "io/option_parsing.h"
#include "io/tune_job.h"
#include "pareto/gain_objectives.h"
#include "pareto/moo_search.h"

namespace quadtune {

// --help, --config, --out, --threads, --resume, --overwrite (tune's).
po::options_description pareto_cli_options();
// --algo, --objectives, --population, --generations, --budget, --hv-reference, --mark.
po::options_description pareto_search_options();
// --plot: which files the run writes, so config.ini keeps it and a resumed run writes the files of
// the uninterrupted one; all.csv's header leaves it out, since it changes no evaluation.
po::options_description pareto_output_options();
// Everything config.ini holds: pareto's search and output options, then tune's searched-gains,
// scenario-set, cost and flight options.
po::options_description pareto_configurable_options();

// The default objectives: what a user trades by eye (docs/pareto.md). Heading belongs with
// tracking: the position error alone lets the yaw wander by half a radian (the outer loop finds
// the position through the rotated tilt), as the cost's heading term says too.
inline constexpr const char* kDefaultObjectives = "tracking,heading,chattering,saturation";
// The default hypervolume reference, in each objective's scales.
inline constexpr double kDefaultReferenceScales = 10.0;

struct ParetoJob {
  TuneJob base;  // Flight, training plants, cost, searched gains, validation, --out, --threads.
  MooSettings search;
  std::vector<GainObjective> objectives;
  // The hypervolume's reference point, in the scaled objectives the search minimises.
  std::vector<double> reference;
  long budget_rollouts = 0;  // As given (or implied by --generations).
  // Gain sets flown on the training plants beside the published set and marked in summary.json
  // and front.png (--mark: public sets by name, LABEL=FILE.ini), e.g. the default tune's.
  std::vector<std::string> mark_labels;
  std::vector<Gains> mark_gains;
};

// `args` (pareto's words, without --pick) parsed against pareto's options and --config files:
// what pareto reads its job from (read_pareto_job). Throws UsageError.
po::variables_map read_pareto_arguments(const std::vector<std::string>& args);

// Reads and checks every option; throws UsageError naming the option.
ParetoJob read_pareto_job(const po::variables_map& vm);

}  // namespace quadtune
