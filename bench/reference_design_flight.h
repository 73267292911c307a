// A straightforward implementation of one design-plant flight (eqs (1)-(6), RK4, the seed's
// controller), written independently of sim/ and core/: plain doubles, libm's sin, cos and asin,
// one function. It is what a careful engineer writes first; the benchmark times it beside the
// simulator in the same run, and a test checks that both fly the same flight.
#pragma once

namespace quadtune::reference {

struct FlightSummary {
  double rms_position_error_m;
  double max_position_error_m;
  long steps;
};

// The handout's five-segment trajectory plus `hold_s`, at 1 kHz control and 1 ms RK4 steps, with
// the published gains except kd; the vehicle constants of the reference sheet.
FlightSummary fly_design(double kd, double hold_s);

}  // namespace quadtune::reference

// The same source compiled as a straightforward build compiles it, -O3 -march=native with fused
// multiply-adds and the auto-vectoriser (bench/CMakeLists.txt), where the build above takes the
// project's flags (no FMA, no auto-vectoriser, no errno): the benchmark's second yardstick.
namespace quadtune::reference_native {

reference::FlightSummary fly_design(double kd, double hold_s);

}  // namespace quadtune::reference_native
