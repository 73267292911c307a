// The job of `quadtune pareto` from a Python call's words (the package's functions pass the CLI's
// words): the options pareto reads, less those that choose where and how a run is kept on disk
// (out, resume, overwrite, plot, checkpoints) and --mark (gain sets the command's report flies
// beside the front): quadtune.Pareto keeps nothing on disk and flies only the search, so it finds
// what pareto's search finds for the same options.
#pragma once

#include <string>
#include <vector>

#include "apps/quadtune/pareto_job.h"

namespace quadtune::python {

// pareto's job for `args`; `takes` ends the message about a refused option ("a Pareto takes the
// options of the search, the flights and the objectives (and --threads)"). Throws ValueError with
// the CLI's message, which names the option.
ParetoJob pareto_job_from_arguments(const std::vector<std::string>& args, const char* takes);

}  // namespace quadtune::python
