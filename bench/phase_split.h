// Where a batch rollout's time goes: the CrazyS flight of the bench in one batch of kBatchWidth
// lanes, each phase of the rollout loop timed alone on the inputs it met in the flight.
//
// How: the flight is flown in chunks of control steps. Each chunk is flown once through every
// phase in the loop's order (sim/flight_loop.h: odometry, noise, controller, metrics, plant),
// recording what each phase took in; then each phase is replayed alone over the chunk, from a
// copy of its state at the chunk's start, and timed. The replays do exactly the work of the
// flight, but without its neighbours: in the loop, the processor overlaps one phase's
// instructions with another's, so the phases' sum is not the rollout's time. What the loop does
// besides (failure checks, the reference, the wind, the loop itself) is the rollout's time less
// the sum.
#pragma once

#include <string>

#include "sim/rollout.h"

namespace quadtune {

// Milliseconds per rollout (one lane's share of the batch) for each phase.
struct PhaseTimes {
  double plant_ms = 0;       // Motors and the RK4 step of the rigid body.
  double odometry_ms = 0;    // The plant's odometry: Euler angles and rates.
  double controller_ms = 0;  // The sliding-mode controller, allocation included.
  double noise_ms = 0;       // The odometry noise: twelve normals a control step, added.
  double metrics_ms = 0;     // Tracking errors (angle wrapping) and the metrics' sums.
  Metrics flown;             // The flight's metrics: those fly() gives for it (a test checks).
};

// `flight` must be a CrazyS flight that starts on the ground, without gusts or a command delay,
// and does not fail (every lane flies it all).
PhaseTimes time_phases(const RolloutInputs& flight);

// The phases' lone times added up (ms).
double phase_sum_ms(const PhaseTimes& times);
// What the loop spends besides the phases, `rollout_ms` (the whole rollout's time) less their
// sum, and never below 0: the lone times can add up to more than the loop, which overlaps them.
double loop_rest_ms(const PhaseTimes& times, double rollout_ms);
// The bench's line of the split: "plant 0.52, odometry 0.04, ..., the rest of the loop 0.12", or
// where the lone times add up past `rollout_ms`, "...; together 0.05 ms more than the whole loop,
// which overlaps them".
std::string phase_line(const PhaseTimes& times, double rollout_ms);

}  // namespace quadtune
