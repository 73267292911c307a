// Trajectories named by a spec string, NAME[:KEY=VALUE]... (colon-separated, so that specs can
// stand in comma-separated lists):
//   handout                         the course handout's flight (default_trajectory())
//   step:dx=1:duration=4            a generator with some of its keys set, the rest at defaults
//   file:PATH                       waypoints from a CSV file (core/waypoint_text.h); the path
//                                   has no ':'
// Every spec also takes time-scale=F (F > 0: every waypoint time multiplied by F, 0.5 flies it
// twice as fast). trajectory_spec_forms() lists every generator with its keys at their defaults;
// core/trajectory_generators.h says what each generator flies.
#pragma once

#include <string>
#include <vector>

#include "core/random.h"
#include "core/trajectory.h"

namespace quadtune {

// The time scales a spec, --time-scale and a sweep's time-scale axis allow: a hundredth to a
// hundred times as fast; beyond that a trajectory is another trajectory, better written as one.
inline constexpr double kMinTimeScale = 0.01;
inline constexpr double kMaxTimeScale = 100.0;

// The generator names, in the order messages and help list them: handout step circle figure8
// lissajous random file.
std::vector<std::string> trajectory_names();

// One line per generator: its spec with every key at its default, "circle:radius=0.5:points=8:
// ...", then a last line for the time scale.
std::vector<std::string> trajectory_spec_forms();

// The trajectory `spec` names. Throws std::invalid_argument with a one-line message that says
// what is wrong and what is allowed: an unknown name (listing the names, and the nearest one), an
// unknown or repeated key (listing the generator's keys), a value that is not a number or out of
// range (naming the range), a field that is not KEY=VALUE, a file that cannot be read or holds a
// bad row (naming the file and line). Reads the file of a file: spec.
QuinticTrajectory trajectory_from_spec(const std::string& spec);

// Checks what can be checked without reading a file (the name, keys and values) and returns ""
// or the message trajectory_from_spec would throw.
std::string trajectory_spec_problem(const std::string& spec);

// A family of trajectories: a spec in which any number may be a range LO..HI (LO <= HI), e.g.
// "step:dx=-1..1:dy=-1..1:duration=0.5..8"; a spec without ranges is a family of one.
// draw_trajectory_spec picks each range's value uniformly from `engine`, in the order the fields
// are written (a whole-number key a whole number in the range, a seed key a seed in it, any other
// a number with four significant digits, so that the spec drawn reads well), and returns the
// spec drawn, which names the trajectory exactly. Throws std::invalid_argument with
// trajectory_family_problem's message for a bad family.
std::string draw_trajectory_spec(const std::string& family, RandomEngine& engine);

// "" or what is wrong with a family: a range that is not LO..HI with LO <= HI or whose ends its
// key does not allow, a range on a key that takes no number, or what trajectory_spec_problem
// finds in the spec at the ranges' lower or upper ends.
std::string trajectory_family_problem(const std::string& family);

// `spec` with the path of a file: spec made absolute against the working directory, so that it
// names the same file from anywhere (a run folder's config.ini); any other spec as it is.
std::string with_absolute_path(const std::string& spec);

}  // namespace quadtune
