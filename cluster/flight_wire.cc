#include "cluster/flight_wire.h"

#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

namespace quadtune {

namespace {

static_assert(kTravelsAsBytes<VehicleParams>);
static_assert(kTravelsAsBytes<Waypoint>);
static_assert(kTravelsAsBytes<DecodedFlights::Flight>);
static_assert(kTravelsAsBytes<RolloutResult>);

// `value`'s bytes at the end of `out`, its padding as zeros: a copy of a struct copies the padding
// of its source, which holds whatever the memory held.
template <typename T>
void put(std::vector<char>& out, const T& value) {
  static_assert(kTravelsAsBytes<T>);
  T copy = value;
#if defined(__has_builtin) && __has_builtin(__builtin_clear_padding)
  __builtin_clear_padding(&copy);
#endif
  const std::size_t at = out.size();
  out.resize(at + sizeof(T));
  std::memcpy(out.data() + at, static_cast<const void*>(&copy), sizeof(T));
}

class Reader {
 public:
  explicit Reader(std::span<const char> bytes) : bytes_(bytes) {}
  template <typename T>
  T get() {
    if (bytes_.size() - at_ < sizeof(T)) {
      throw std::runtime_error(
          fmt::format("a message is cut short at byte {} of {}", at_, bytes_.size()));
    }
    T value;
    std::memcpy(static_cast<void*>(&value), bytes_.data() + at_, sizeof(T));
    at_ += sizeof(T);
    return value;
  }
  bool done() const { return at_ == bytes_.size(); }

 private:
  std::span<const char> bytes_;
  std::size_t at_ = 0;
};

// The index of `p` in `seen`, added at the end if new.
template <typename T>
std::uint32_t index_of(std::vector<const T*>& seen, const T* p) {
  for (std::size_t i = 0; i < seen.size(); ++i) {
    if (seen[i] == p) return static_cast<std::uint32_t>(i);
  }
  seen.push_back(p);
  return static_cast<std::uint32_t>(seen.size() - 1);
}

// The index of a plant vehicle equal (byte for byte) to `v` in `seen`, added at the end if new:
// the flights of a batch carry copies of a few plants.
std::uint32_t index_of_value(std::vector<VehicleParams>& seen, const VehicleParams& v) {
  for (std::size_t i = 0; i < seen.size(); ++i) {
    if (std::memcmp(static_cast<const void*>(&seen[i]), static_cast<const void*>(&v),
                    sizeof(VehicleParams)) == 0) {
      return static_cast<std::uint32_t>(i);
    }
  }
  seen.push_back(v);
  return static_cast<std::uint32_t>(seen.size() - 1);
}

}  // namespace

std::vector<char> encode_flights(const RolloutInputs* const* inputs, std::size_t count) {
  std::vector<const VehicleParams*> models;
  std::vector<const QuinticTrajectory*> trajectories;
  std::vector<VehicleParams> plants;
  std::vector<DecodedFlights::Flight> flights(count);
  for (std::size_t i = 0; i < count; ++i) {
    const RolloutInputs& in = *inputs[i];
    flights[i] = {
        in.gains,
        in.scenario,
        in.options,
        in.crazys,
        index_of(models, &in.model),
        index_of(trajectories, &in.trajectory),
        in.plant_vehicle ? index_of_value(plants, *in.plant_vehicle) : DecodedFlights::kModelPlant};
  }
  std::vector<char> out;
  out.reserve(64 + models.size() * sizeof(VehicleParams) + count * sizeof(flights[0]));
  put<std::uint64_t>(out, models.size());
  for (const VehicleParams* m : models) put(out, *m);
  put<std::uint64_t>(out, plants.size());
  for (const VehicleParams& p : plants) put(out, p);
  put<std::uint64_t>(out, trajectories.size());
  for (const QuinticTrajectory* t : trajectories) {
    put<std::uint64_t>(out, t->waypoints().size());
    for (const Waypoint& w : t->waypoints()) put(out, w);
  }
  put<std::uint64_t>(out, count);
  for (const DecodedFlights::Flight& f : flights) put(out, f);
  return out;
}

DecodedFlights::DecodedFlights(std::span<const char> bytes) {
  Reader in(bytes);
  const auto n_models = in.get<std::uint64_t>();
  for (std::uint64_t i = 0; i < n_models; ++i) models_.push_back(in.get<VehicleParams>());
  const auto n_plants = in.get<std::uint64_t>();
  for (std::uint64_t i = 0; i < n_plants; ++i) plants_.push_back(in.get<VehicleParams>());
  const auto n_trajectories = in.get<std::uint64_t>();
  for (std::uint64_t i = 0; i < n_trajectories; ++i) {
    std::vector<Waypoint> waypoints(in.get<std::uint64_t>());
    for (Waypoint& w : waypoints) w = in.get<Waypoint>();
    // Rebuilt from its waypoints by the same code: the same segments, bit for bit.
    trajectories_.emplace_back(std::move(waypoints));
  }
  const auto n_flights = in.get<std::uint64_t>();
  for (std::uint64_t i = 0; i < n_flights; ++i) flights_.push_back(in.get<Flight>());
  if (!in.done()) throw std::runtime_error("a batch of flights has bytes after its last flight");
  inputs_.reserve(flights_.size());
  for (const Flight& f : flights_) {
    if (f.model >= models_.size() || f.trajectory >= trajectories_.size() ||
        (f.plant != kModelPlant && f.plant >= plants_.size())) {
      throw std::runtime_error(
          "a flight of a batch names a model, trajectory or plant it does not hold");
    }
    inputs_.push_back(
        {models_[f.model], f.gains, trajectories_[f.trajectory], f.scenario, f.options, f.crazys,
         f.plant == kModelPlant ? std::nullopt : std::optional<VehicleParams>(plants_[f.plant])});
  }
  for (const RolloutInputs& i : inputs_) pointers_.push_back(&i);
}

std::vector<char> encode_results(std::span<const RolloutResult> results) {
  std::vector<char> out;
  out.reserve(results.size_bytes());
  for (const RolloutResult& r : results) put(out, r);
  return out;
}

void decode_results(std::span<const char> bytes, RolloutResult* results, std::size_t count) {
  if (bytes.size() != count * sizeof(RolloutResult)) {
    throw std::runtime_error(fmt::format("{} bytes of results where {} flights need {}",
                                         bytes.size(), count, count * sizeof(RolloutResult)));
  }
  if (count > 0) std::memcpy(static_cast<void*>(results), bytes.data(), bytes.size());
}

std::vector<char> encode_batch(std::uint64_t batch, std::int32_t threads,
                               const RolloutInputs* const* inputs, std::size_t count) {
  std::vector<char> out;
  put(out, batch);
  put(out, threads);
  const std::vector<char> flights = encode_flights(inputs, count);
  out.insert(out.end(), flights.begin(), flights.end());
  return out;
}

BatchMessage decode_batch(std::span<const char> message) {
  Reader in(message);
  BatchMessage m;
  m.batch = in.get<std::uint64_t>();
  m.threads = in.get<std::int32_t>();
  m.flights = message.subspan(sizeof m.batch + sizeof m.threads);
  return m;
}

namespace {

std::vector<char> reply_header(bool ok, std::uint64_t batch, double busy_s) {
  std::vector<char> out;
  put(out, static_cast<std::uint8_t>(ok ? 1 : 0));
  put(out, batch);
  put(out, busy_s);
  return out;
}

constexpr std::size_t kReplyHeaderBytes =
    sizeof(std::uint8_t) + sizeof(std::uint64_t) + sizeof(double);

}  // namespace

std::vector<char> encode_reply(std::uint64_t batch, double busy_s,
                               std::span<const RolloutResult> results) {
  std::vector<char> out = reply_header(true, batch, busy_s);
  const std::vector<char> bytes = encode_results(results);
  out.insert(out.end(), bytes.begin(), bytes.end());
  return out;
}

std::vector<char> encode_error_reply(std::uint64_t batch, double busy_s, std::string_view error) {
  std::vector<char> out = reply_header(false, batch, busy_s);
  out.insert(out.end(), error.begin(), error.end());
  return out;
}

Reply decode_reply(std::span<const char> reply) {
  Reader in(reply);
  Reply r;
  r.ok = in.get<std::uint8_t>() == 1;
  r.batch = in.get<std::uint64_t>();
  r.busy_s = in.get<double>();
  r.body = reply.subspan(kReplyHeaderBytes);
  return r;
}

void read_replies(std::uint64_t batch, const std::vector<std::vector<char>>& replies,
                  const std::vector<std::size_t>& bounds, RolloutResult* results,
                  std::vector<double>& busy) {
  std::string failure;
  for (std::size_t r = 1; r + 1 < bounds.size(); ++r) {
    const std::size_t begin = bounds[r], end = bounds[r + 1];
    if (begin == end) continue;
    try {
      const Reply reply = decode_reply(replies.at(r));
      busy.at(r) = reply.busy_s;
      if (!reply.ok) throw std::runtime_error(std::string(reply.body.begin(), reply.body.end()));
      if (reply.batch != batch) {
        throw std::runtime_error(fmt::format(
            "a reply to batch {} while batch {} is in flight: the job's messages are out of step",
            reply.batch, batch));
      }
      decode_results(reply.body, results + begin, end - begin);
    } catch (const std::exception& e) {
      if (failure.empty()) failure = fmt::format("rank {}: {}", r, e.what());
    }
  }
  if (!failure.empty()) throw std::runtime_error(failure);
}

}  // namespace quadtune
