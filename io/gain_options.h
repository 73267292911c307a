// The gains on the command line and in gains files: the 14 gains (kp ... b4), --controller, the
// laws' extra gains and the structure's fields (io/controller_options.h,
// io/structure_options.h) as options; gains files read and written; and the options that undo
// them, to fly the published set. Readers throw UsageError naming the option, or the file and
// line.
#pragma once

#include <string>
#include <vector>

#include <boost/program_options.hpp>

#include "core/gains.h"

namespace quadtune {

namespace po = boost::program_options;

// "Gains (each overrides --gains)": --kp ... --b4, --controller, the extra gains and the
// structure options; also the keys a gains file may hold.
po::options_description gain_options();

// Reads a gains file (the 14 keys kp ... b4, each once); throws UsageError naming the file.
Gains read_gains_file(const std::string& path);

// "kp = 40\n..." in index order, loadable by --gains and --config.
std::string format_gains_ini(const Gains& gains, const std::vector<std::string>& comment_lines);

// The options that fly the published set as tune and pareto fly it (the published gains of the
// seed's law on the seed's structure) on top of `vm`'s, a config file's among them: "--gains
// published", then --controller seed, each of the 14 gains `vm` gives at its published value and
// the structure fields it gives at the seed's (seed_structure_arguments). "" when `vm` changes
// none of them. A law's own gains in `vm` are not undone: flying them with the seed's law is then
// a usage error that names them.
std::string published_set_arguments(const po::variables_map& vm);

}  // namespace quadtune
