// quadtune's crazyflie plant against a second simulator of the same vehicle: RotorPy's
// Crazyflie (github.com/spencerfolk/rotorpy), flown by the seed's controller written apart in
// Python (tests/data/rotorpy_crosscheck.py), on the handout's flight. The figures RotorPy gave
// are stored in tests/data/rotorpy_crazyflie.csv (its header says where from); this test flies
// `--plant crazyflie` on the same flights and holds it to them:
//   - the RMS position error within 1 %,
//   - the flight failing where RotorPy's does, for the same reason, within 0.05 s, or flying
//     the whole flight where RotorPy's does,
//   - the sampled states before any divergence within kPositionTolerance / kAngleTolerance.
// With RotorPy's inflow drag k_z on (plants/crazyflie.ini) and off (the same plant with
// inflow-drag-coefficient = 0); without the term in the plant the k_z-on figures are missed.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "io/plant_file.h"
#include "sim/rollout.h"

namespace quadtune {
namespace {

// The tolerances. RMS and failure time are the targets of issue 33; the sampled states' are
// some 10^4 times what the flights measured when the data were written (positions within
// 4.2e-10 m and angles within 5.6e-9 rad up to 0.3 s before the published set's divergence,
// 5e-14 m and 1.3e-13 rad over the stable set's 70 s, k_z on and off alike) and below what
// leaving out the inflow drag moves them by (5.7e-4 m on the stable set, 0.04 m on the
// published one).
constexpr double kRmsTolerance = 0.01;          // Relative.
constexpr double kFailureTimeTolerance = 0.05;  // s
constexpr double kPositionTolerance = 1e-5;     // m
constexpr double kAngleTolerance = 1e-4;        // rad

struct Sample {
  double time_s;
  double state[6];  // x, y, z, roll, pitch, yaw
};
struct ReferenceFlight {
  std::string gains;
  double k_z = 0.0;
  double end_s = 0.0;  // When it failed, or its duration.
  double rms_position_error_m = 0.0;
  std::string failure;  // quadtune's reason name, or "none".
  std::vector<Sample> samples;
};

std::vector<std::string> fields_of(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream in(line);
  std::string field;
  while (std::getline(in, field, ',')) out.push_back(field);
  if (!line.empty() && line.back() == ',') out.push_back("");
  return out;
}

std::map<std::string, ReferenceFlight> read_reference() {
  const std::string path = std::string(QUADTUNE_TEST_DATA) + "/rotorpy_crazyflie.csv";
  std::ifstream in(path);
  EXPECT_TRUE(in) << path;
  std::map<std::string, ReferenceFlight> flights;
  std::string line;
  bool header = true;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (header) {
      header = false;
      continue;
    }
    const std::vector<std::string> f = fields_of(line);
    EXPECT_EQ(f.size(), 13u) << line;
    if (f.size() != 13u) continue;
    ReferenceFlight& flight = flights[f[0]];
    flight.gains = f[1];
    flight.k_z = std::stod(f[2]);
    if (f[3] == "summary") {
      flight.end_s = std::stod(f[4]);
      flight.rms_position_error_m = std::stod(f[11]);
      flight.failure = f[12];
    } else {
      EXPECT_EQ(f[3], "sample") << line;
      Sample s{std::stod(f[4]), {}};
      for (int i = 0; i < 6; ++i) s.state[i] = std::stod(f[5 + i]);
      flight.samples.push_back(s);
    }
  }
  return flights;
}

// The gain sets of the script (its GAINS; the header gives their command lines).
Gains gains_named(const std::string& name) {
  Gains g = published_gains();
  if (name == "kp90_kd10") {
    g.kp = 90;
    g.kd = 10;
    const double k[4] = {10, 120, 120, 10}, lambda[4] = {7, 12, 12, 8};
    for (int i = 0; i < 4; ++i) {
      g.k[i] = k[i];
      g.lambda[i] = lambda[i];
      g.b[i] = 1;
    }
  } else {
    EXPECT_EQ(name, "published");
  }
  return g;
}

// The trace rows at the sample times.
class SampleSink : public TraceSink {
 public:
  explicit SampleSink(const std::vector<Sample>& wanted) : wanted_(wanted) {}
  void record(const TraceRow& row) override {
    for (const Sample& s : wanted_) {
      if (std::abs(row.time_s - s.time_s) < 0.5e-3) rows_[s.time_s] = row;
    }
  }
  const std::map<double, TraceRow>& rows() const { return rows_; }

 private:
  const std::vector<Sample>& wanted_;
  std::map<double, TraceRow> rows_;
};

// How quadtune's crazyflie plant with inflow drag `k_z` flies `reference`'s flight against it.
struct Agreement {
  double rms_error = 0.0;  // quadtune's RMS over RotorPy's, less 1.
  bool same_end = false;   // Both flew the whole flight, or both failed for the same reason.
  double end_time_error_s = 0.0;
  double position_error_m = 0.0, angle_error_rad = 0.0;  // The largest over the samples.
  int samples = 0;
  std::string quadtune_outcome;

  bool within_tolerance() const {
    return std::abs(rms_error) <= kRmsTolerance && same_end &&
           std::abs(end_time_error_s) <= kFailureTimeTolerance &&
           position_error_m <= kPositionTolerance && angle_error_rad <= kAngleTolerance;
  }
};

Agreement agreement(const ReferenceFlight& reference, double k_z) {
  PlantDescription plant = plant_preset("crazyflie");
  plant.crazys.inflow_drag_coefficient = k_z;
  const VehicleParams model = crazyflie2();  // The handout's: no --model-file.
  const Gains gains = gains_named(reference.gains);
  const QuinticTrajectory trajectory = default_trajectory();
  Scenario scenario;
  scenario.plant = plant.dynamics;
  const SimulationOptions options;
  const RolloutInputs in{model, gains, trajectory, scenario, options, plant.crazys, plant.vehicle};
  SampleSink sink(reference.samples);
  const RolloutResult r = fly(in, &sink);

  Agreement a;
  a.rms_error = r.metrics.rms_position_error_m / reference.rms_position_error_m - 1.0;
  a.quadtune_outcome = describe(r, options.limits);
  const bool failed = r.status != RolloutStatus::kOk;
  a.same_end =
      failed ? std::string(to_string(r.reason)) == reference.failure : reference.failure == "none";
  a.end_time_error_s = (failed ? r.failure_time_s : r.flight_duration_s) - reference.end_s;
  for (const Sample& s : reference.samples) {
    const auto row = sink.rows().find(s.time_s);
    if (row == sink.rows().end()) {
      a.position_error_m = a.angle_error_rad = INFINITY;  // quadtune failed before it.
      continue;
    }
    for (int i = 0; i < 3; ++i) {
      a.position_error_m =
          std::max(a.position_error_m, std::abs(row->second.position_m[i] - s.state[i]));
      a.angle_error_rad =
          std::max(a.angle_error_rad, std::abs(row->second.euler_rad[i] - s.state[3 + i]));
    }
    ++a.samples;
  }
  return a;
}

void check(const std::string& name, const ReferenceFlight& reference) {
  SCOPED_TRACE(name);
  ASSERT_TRUE(reference.k_z == 0.0 ||
              reference.k_z == plant_preset("crazyflie").crazys.inflow_drag_coefficient)
      << "the data's k_z " << reference.k_z << " is not the preset's";
  const Agreement a = agreement(reference, reference.k_z);
  EXPECT_LE(std::abs(a.rms_error), kRmsTolerance) << a.rms_error;
  EXPECT_TRUE(a.same_end) << "quadtune: " << a.quadtune_outcome
                          << "; RotorPy: " << reference.failure << " at " << reference.end_s
                          << " s";
  EXPECT_LE(std::abs(a.end_time_error_s), kFailureTimeTolerance) << a.end_time_error_s;
  EXPECT_LE(a.position_error_m, kPositionTolerance);
  EXPECT_LE(a.angle_error_rad, kAngleTolerance);
  EXPECT_GE(a.samples, 5);
}

TEST(RotorPyCrossCheck, TheDataHoldsFlightsWithTheInflowDragOnAndOff) {
  const std::map<std::string, ReferenceFlight> flights = read_reference();
  for (const char* name :
       {"published_kz_on", "published_kz_off", "kp90_kd10_kz_on", "kp90_kd10_kz_off"}) {
    EXPECT_EQ(flights.count(name), 1u) << name;
  }
}

TEST(RotorPyCrossCheck, CrazyflieWithTheInflowDragFliesAsRotorPysCrazyflie) {
  for (const auto& [name, flight] : read_reference()) {
    if (flight.k_z != 0.0) check(name, flight);
  }
}

TEST(RotorPyCrossCheck, CrazyflieWithoutTheInflowDragFliesAsRotorPysWithKzZero) {
  for (const auto& [name, flight] : read_reference()) {
    if (flight.k_z == 0.0) check(name, flight);
  }
}

// The check can fail: the plant without the term misses RotorPy's flights with it (the
// published set by 160 % in RMS and 0.16 s, the stable set by 5.7e-4 m at the samples).
TEST(RotorPyCrossCheck, TheCrazyflieWithoutTheInflowDragMissesRotorPysWithIt) {
  int flights = 0;
  for (const auto& [name, flight] : read_reference()) {
    if (flight.k_z == 0.0) continue;
    const Agreement a = agreement(flight, 0.0);
    EXPECT_FALSE(a.within_tolerance())
        << name << ": RMS " << a.rms_error << ", end " << a.end_time_error_s << " s, position "
        << a.position_error_m << " m";
    ++flights;
  }
  EXPECT_EQ(flights, 2);
}

}  // namespace
}  // namespace quadtune
