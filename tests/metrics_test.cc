// The metrics' pieces that lanes compute differently from a lone rollout: the commanded-tilt
// histogram (bins found in vector arithmetic) and the squared position-error limit.
#include "sim/metrics.h"

#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "core/lanes.h"
#include "sim/flight_loop.h"

namespace quadtune {
namespace {

constexpr int kBins = TiltHistogram<1>::kBins;

// The bin a sample must land in, by the definition: floor(sin2 kBins) for sin2 in [0, 1), the
// last bin for 1, bin 0 for NaN.
int expected_bin(double sin2) {
  if (std::isnan(sin2)) return 0;
  return std::min(kBins - 1, static_cast<int>(std::floor(sin2 * kBins)));
}

// The edges of bins and their neighbours, both ends, NaN: where an off-by-one would show.
std::vector<double> edge_samples() {
  std::vector<double> v = {0.0, -0.0, 1.0, std::nextafter(1.0, 0.0),
                           std::numeric_limits<double>::quiet_NaN()};
  for (int b : {1, 2, 511, 512, 1000, 1023}) {
    const double edge = static_cast<double>(b) / kBins;
    v.push_back(edge);
    v.push_back(std::nextafter(edge, 0.0));
    v.push_back(std::nextafter(edge, 1.0));
  }
  return v;
}

// A histogram holding one sample puts it in its bin: its quantiles all lie in that bin.
TEST(TiltHistogram, PutsEachSampleInItsBinAtTheEdges) {
  for (double sin2 : edge_samples()) {
    TiltHistogram<1> h;
    h.add(sin2, true);
    const double q = h.quantile_sin2(0, 0.5);  // (bin + 1) / kBins for one sample.
    EXPECT_EQ(q, (expected_bin(sin2) + 1.0) / kBins) << "sin2 = " << sin2;
  }
}

// Lanes bin as a lone rollout does, and count only while active.
TEST(TiltHistogram, LanesCountAsSeparateHistogramsDo) {
  constexpr int kW = 8;
  const std::vector<double> samples = edge_samples();
  TiltHistogram<kW> lanes;
  TiltHistogram<1> alone[kW];
  for (std::size_t k = 0; k < samples.size() * kW; ++k) {
    Lanes<kW> sin2;
    LaneMask<kW> active;
    for (int l = 0; l < kW; ++l) {
      sin2[l] = samples[(k + 3 * l) % samples.size()];
      active.set(l, (k + l) % 5 != 0 || k % 7 == 0);
      if (active[l]) alone[l].add(sin2[l], true);
    }
    lanes.add(sin2, active);
  }
  for (int l = 0; l < kW; ++l) {
    for (double share : {0.1, 0.5, 0.9, 0.99, 1.0}) {
      EXPECT_EQ(lanes.quantile_sin2(l, share), alone[l].quantile_sin2(0, share))
          << "lane " << l << ", share " << share;
    }
  }
}

// sqrt(e2) > limit exactly where e2 > largest_square_within(limit).
TEST(PositionErrorLimit, SquaredThresholdIsExact) {
  for (double limit : {2.0, 0.1, 1.0 / 3.0, 0.7, 1e-3, 12345.678}) {
    const double x = detail::largest_square_within(limit);
    EXPECT_LE(std::sqrt(x), limit) << limit;
    EXPECT_GT(std::sqrt(std::nextafter(x, HUGE_VAL)), limit) << limit;
  }
}

}  // namespace
}  // namespace quadtune

namespace quadtune {
namespace {

// Collects the true yaw of every control step.
class YawTrace : public TraceSink {
 public:
  void record(const TraceRow& row) override { yaw.push_back(row.euler_rad.z()); }
  std::vector<double> yaw;
};

// The heading metrics against their definition on a flight's own trace: the largest |psi - 0|
// and the share of steps above the limit.
TEST(HeadingMetrics, AreTheTracesLargestErrorAndShareAboveTheLimit) {
  const VehicleParams model = crazyflie2();
  const QuinticTrajectory trajectory = default_trajectory();
  const Scenario scenario;
  SimulationOptions options;
  options.max_heading_error_rad = 0.05;
  YawTrace trace;
  const RolloutResult r = fly({model, published_gains(), trajectory, scenario, options}, &trace);
  ASSERT_EQ(r.status, RolloutStatus::kOk);
  double largest = 0.0;
  long over = 0;
  for (const double yaw : trace.yaw) {
    largest = std::max(largest, std::abs(yaw));
    over += std::abs(yaw) > 0.05;
  }
  EXPECT_EQ(r.metrics.max_yaw_error_rad, largest);
  EXPECT_DOUBLE_EQ(r.metrics.yaw_error_over_limit_fraction,
                   static_cast<double>(over) / static_cast<double>(trace.yaw.size()));
  EXPECT_GT(over, 0);
  // The default limit (pi) never binds.
  options.max_heading_error_rad = M_PI;
  EXPECT_EQ(fly({model, published_gains(), trajectory, scenario, options})
                .metrics.yaw_error_over_limit_fraction,
            0.0);
}

}  // namespace
}  // namespace quadtune
