// The options that describe a flight: plant, gains, trajectory, mismatch, disturbances,
// simulation settings and seed. Shared by simulate, tune and sweep; accepted on the command line
// and in --config files under the same names. Includes, for its includers, io/flight_setup.h
// (the flight read from these options), io/gain_options.h (gains files, the published set's
// arguments), io/flight_reference.h (waypoints and a flight's limits) and io/option_parsing.h.
#pragma once

#include <string>

#include "io/flight_reference.h"
#include "io/flight_setup.h"
#include "io/gain_options.h"
#include "io/option_parsing.h"

namespace quadtune {

// --plant, --plant-file, --model-file, --gains, --kp ... --b4, --trajectory, --waypoints,
// --time-scale, --seed, mismatch,
// disturbances, simulation. The odometry noise defaults to none, as CrazyS's odometry has (the
// seed's condition); the scenario sets of tune and sweep add sensor noise to the plants they
// perturb.
po::options_description flight_options();

// The --help block that lists every trajectory spec with its keys at their defaults.
std::string trajectory_specs_help();

}  // namespace quadtune
