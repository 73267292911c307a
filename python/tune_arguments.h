// The job of `quadtune tune` from a Python call's words (the package's functions pass the CLI's
// words): the options tune reads, the robust preset beneath them, less those that choose where
// and how a run is kept on disk (out, resume, overwrite, plot, checkpoints): quadtune.Problem and
// quadtune.Tuner keep nothing on disk, so a row costs, and a search finds, what tune's do for
// the same options.
#pragma once

#include <string>
#include <vector>

#include "io/tune_job.h"

namespace quadtune::python {

// tune's job for `args`; `takes` ends the message about a refused option ("a Problem takes the
// options of the flights and the cost (and --threads)"). Throws ValueError naming the option.
TuneJob tune_job_from_arguments(const std::vector<std::string>& args, const char* takes);

// The search space tune searches for `job`; ValueError for start gains outside the bounds.
SearchSpace search_space_of(const TuneJob& job);

}  // namespace quadtune::python
