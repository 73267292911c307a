// The controller choice and its extra gains on the command line and in gains files:
// `--controller NAME` and one option per extra gain (`--alpha1 5`), `controller = NAME` and the
// extra gains' keys in a gains file. A gains file without a `controller` key is the seed's (as
// every file written before there were other laws).
#pragma once

#include <string>

#include "io/option_parsing.h"
#include "core/gains.h"

namespace quadtune {

// The extra gains of every controller (their names are unique across the laws).
po::options_description extra_gain_options();

// The controller --controller names (throws UsageError for a name that is not one).
ControllerKind read_controller_option(const po::variables_map& vm);

// The controller a gains file names (seed without the key) and its extra gains, which the file
// must all give; a gain of another controller is an error naming the file. `vm` holds the
// file's keys.
void read_extra_gains_from_file(const po::variables_map& vm, const std::string& path, Gains& gains);

// What a law's own gains are called, for a message that names a gain of another law: "the
// smooth controller's own gains are eps1, eps2, eps3, eps4" or "the seed controller has no gains
// beyond the 14".
std::string own_gains_sentence(ControllerKind controller);

// Throws UsageError "<where>: <name> is a gain of the <owner> controller, not of the
// <controller> controller; <own_gains_sentence>" if `name` is an extra gain of another law.
void check_gain_belongs(const std::string& name, ControllerKind controller,
                        const std::string& where);

// Applies --<extra gain> options to `gains`; one that belongs to another controller is an error.
// Returns whether any was given.
bool apply_extra_gain_options(const po::variables_map& vm, Gains& gains);

// "controller = NAME" (for every controller but the seed, whose files stay as they were) and
// then "name = value" for each extra gain, for the end of a gains file.
std::string format_extra_gains_ini(const Gains& gains);

}  // namespace quadtune
