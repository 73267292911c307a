#include "core/trajectory_spec.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <map>
#include <stdexcept>

#include <fmt/format.h>

#include "core/nearest_name.h"
#include "core/text_fields.h"
#include "core/trajectory_generators.h"
#include "core/waypoint_text.h"

namespace quadtune {

namespace {

enum class KeyKind { kNumber, kWhole, kSeed, kHeading };

// A key of a generator: its default as the help shows it, and what a value must be.
struct Key {
  const char* name;
  const char* default_text;
  KeyKind kind = KeyKind::kNumber;
  double lower = 0.0, upper = 0.0;  // kNumber and kWhole: the range.
  bool lower_open = false;          // (lower, upper] rather than [lower, upper].
  const char* unit = "";

  std::string allowed() const {
    const std::string unit_text = *unit ? fmt::format(" ({})", unit) : "";
    switch (kind) {
      case KeyKind::kNumber:
        return fmt::format("a number in {}{}, {}]{}", lower_open ? "(" : "[", lower, upper,
                           unit_text);
      case KeyKind::kWhole:
        return fmt::format("a whole number in [{}, {}]", lower, upper);
      case KeyKind::kSeed:
        return "an unsigned integer below 2^64";
      case KeyKind::kHeading:
        return "'fixed' (yaw 0) or 'tangent' (yaw along the direction of travel)";
    }
    return "";
  }
};

// Generated lengths and times stay well inside what a flight may hold (an hour, a kilometre):
// read_flight_setup checks the whole trajectory against those limits.
Key length(const char* name, const char* value) {
  return {name, value, KeyKind::kNumber, 0.0, 100.0, true, "m"};
}
Key offset(const char* name, const char* value) {
  return {name, value, KeyKind::kNumber, -100.0, 100.0, false, "m"};
}
Key amplitude(const char* name, const char* value) {
  return {name, value, KeyKind::kNumber, 0.0, 100.0, false, "m"};
}
Key seconds(const char* name, const char* value, bool zero_allowed = false) {
  return {name, value, KeyKind::kNumber, 0.0, 3600.0, !zero_allowed, "s"};
}
Key whole(const char* name, const char* value, double lower, double upper) {
  return {name, value, KeyKind::kWhole, lower, upper};
}
Key angle(const char* name, const char* value, double lower) {
  return {name, value, KeyKind::kNumber, lower, 1000.0, false, "rad"};
}

// Every spec's last key.
const Key kTimeScale = {"time-scale", "1", KeyKind::kNumber, kMinTimeScale, kMaxTimeScale, false};

// The whole of `text` as a finite number (a leading '+' allowed, as people write it).
bool parse_finite(const std::string& text, double& value) {
  const char* begin = text.data();
  const char* end = begin + text.size();
  if (end - begin > 1 && *begin == '+' && begin[1] != '-') ++begin;
  const auto [ptr, ec] = std::from_chars(begin, end, value);
  return begin != end && ec == std::errc() && ptr == end && std::isfinite(value);
}

// The values of a spec's keys, each checked against its Key when the spec was parsed.
class Values {
 public:
  explicit Values(std::map<std::string, std::string> text) : text_(std::move(text)) {}
  double number(const char* key) const {
    double v = 0.0;
    parse_finite(text_.at(key), v);
    return v;
  }
  int whole(const char* key) const { return static_cast<int>(number(key)); }
  std::uint64_t seed(const char* key) const {
    std::uint64_t v = 0;
    const std::string& t = text_.at(key);
    std::from_chars(t.data(), t.data() + t.size(), v);
    return v;
  }
  const std::string& word(const char* key) const { return text_.at(key); }

 private:
  std::map<std::string, std::string> text_;
};

struct Generator {
  const char* name;
  std::vector<Key> keys;  // kTimeScale follows them.
  QuinticTrajectory (*make)(const Values& v);
};

// Beyond this many waypoints a curve is a file's job (and the flight would outlast its hour at
// any segment time people fly).
constexpr long kMaxCurveWaypoints = 100000;

// The keys every closed curve takes (CurveLaps), between its own shape's and its `after` keys.
std::vector<Key> with_curve_keys(std::vector<Key> own, const char* points, double min_points,
                                 const char* segment, const std::vector<Key>& after = {}) {
  for (const Key& k :
       {whole("points", points, min_points, 10000), seconds("segment", segment),
        whole("laps", "1", 1, 1000), length("height", "1"), seconds("takeoff", "5")}) {
    own.push_back(k);
  }
  own.insert(own.end(), after.begin(), after.end());
  return own;
}

// Those keys' values; throws where points x laps exceeds kMaxCurveWaypoints.
CurveLaps curve_laps(const char* name, const Values& v) {
  const CurveLaps c{v.whole("points"), v.number("segment"), v.whole("laps"), v.number("height"),
                    v.number("takeoff")};
  if (static_cast<long>(c.points) * c.laps > kMaxCurveWaypoints) {
    throw std::invalid_argument(fmt::format("{}: points x laps = {} x {} waypoints: at most {}",
                                            name, c.points, c.laps, kMaxCurveWaypoints));
  }
  return c;
}

QuinticTrajectory make_step(const Values& v) {
  StepShape s;
  s.move_m = {v.number("dx"), v.number("dy"), v.number("dz")};
  s.duration_s = v.number("duration");
  s.height_m = v.number("height");
  s.takeoff_s = v.number("takeoff");
  s.settle_s = v.number("settle");
  s.yaw_rad = v.number("yaw");
  return step_trajectory(s);
}

QuinticTrajectory make_circle(const Values& v) {
  return circle_trajectory(
      {v.number("radius"), v.word("heading") == "tangent", curve_laps("circle", v)});
}

QuinticTrajectory make_figure8(const Values& v) {
  return figure8_trajectory({v.number("size"), curve_laps("figure8", v)});
}

QuinticTrajectory make_lissajous(const Values& v) {
  const LissajousShape s{{v.number("ax"), v.number("ay"), v.number("az")},
                         {v.number("fx"), v.number("fy"), v.number("fz")},
                         v.number("phase"),
                         curve_laps("lissajous", v)};
  if (!(s.amplitude_m.z() < s.curve.height_m)) {
    throw std::invalid_argument(fmt::format(
        "lissajous: az = {} m with height = {} m: az must be below the height, or the curve "
        "dips to the ground",
        s.amplitude_m.z(), s.curve.height_m));
  }
  return lissajous_trajectory(s);
}

QuinticTrajectory make_random(const Values& v) {
  RandomShape s;
  s.seed = v.seed("seed");
  s.segments = v.whole("segments");
  s.max_speed_m_s = v.number("max-speed");
  s.max_acceleration_m_s2 = v.number("max-acceleration");
  s.box_m = v.number("box");
  s.height_m = v.number("height");
  s.takeoff_s = v.number("takeoff");
  s.max_yaw_rad = v.number("yaw");
  if (!(s.box_m < 2.0 * s.height_m)) {
    throw std::invalid_argument(fmt::format(
        "random: box = {} m with height = {} m: the box must be less than twice the height, "
        "or its waypoints reach the ground",
        s.box_m, s.height_m));
  }
  return random_trajectory(s);
}

QuinticTrajectory make_handout(const Values&) { return default_trajectory(); }

const std::vector<Generator>& generators() {
  static const std::vector<Generator> kGenerators = {
      {"handout", {}, make_handout},
      {"step",
       {offset("dx", "1"), offset("dy", "0"), offset("dz", "0"), seconds("duration", "3"),
        length("height", "1"), seconds("takeoff", "5"), seconds("settle", "5", true),
        angle("yaw", "0", -1000.0)},
       make_step},
      {"circle",
       with_curve_keys({length("radius", "0.5")}, "8", 3, "1.25",
                       {{"heading", "fixed", KeyKind::kHeading}}),
       make_circle},
      {"figure8", with_curve_keys({length("size", "0.5")}, "8", 4, "1.25"), make_figure8},
      {"lissajous",
       with_curve_keys({amplitude("ax", "0.5"),
                        amplitude("ay", "0.5"),
                        amplitude("az", "0"),
                        {"fx", "3", KeyKind::kNumber, 0.0, 100.0},
                        {"fy", "2", KeyKind::kNumber, 0.0, 100.0},
                        {"fz", "1", KeyKind::kNumber, 0.0, 100.0},
                        angle("phase", "0", -1000.0)},
                       "24", 2, "1"),
       make_lissajous},
      {"random",
       {{"seed", "0", KeyKind::kSeed},
        whole("segments", "6", 1, 10000),
        {"max-speed", "0.3", KeyKind::kNumber, 0.0, 100.0, true, "m/s"},
        {"max-acceleration", "1", KeyKind::kNumber, 0.0, 1000.0, true, "m/s^2"},
        length("box", "1"),
        length("height", "1"),
        seconds("takeoff", "5"),
        angle("yaw", "0", 0.0)},
       make_random},
      {"file", {}, nullptr},
  };
  return kGenerators;
}

const Generator* find_generator(const std::string& name) {
  for (const Generator& g : generators()) {
    if (name == g.name) return &g;
  }
  return nullptr;
}

std::string join(const std::vector<std::string>& items) {
  std::string out;
  for (const std::string& item : items) out += (out.empty() ? "" : ", ") + item;
  return out;
}

// "" when `text` is a value `key` allows.
std::string value_problem(const Key& key, const std::string& text) {
  const char* begin = text.data();
  const char* end = begin + text.size();
  if (key.kind == KeyKind::kHeading) {
    return text == "fixed" || text == "tangent" ? "" : "must be " + key.allowed();
  }
  if (key.kind == KeyKind::kSeed) {
    std::uint64_t v = 0;
    const auto [ptr, ec] = std::from_chars(begin, end, v);
    return !text.empty() && ec == std::errc() && ptr == end ? "" : "must be " + key.allowed();
  }
  double v = 0.0;
  const bool in_range =
      parse_finite(text, v) && (key.lower_open ? v > key.lower : v >= key.lower) && v <= key.upper;
  const bool integral = key.kind != KeyKind::kWhole || v == std::floor(v);
  return in_range && integral ? "" : "must be " + key.allowed();
}

// A spec taken apart: its generator, the file's path, every key's value (given or default).
struct ParsedSpec {
  const Generator* generator = nullptr;
  std::string path;
  std::map<std::string, std::string> values;
};

ParsedSpec parse(const std::string& spec) {
  const std::vector<std::string> fields = split_trimmed(spec, ':');
  ParsedSpec p;
  const std::string& name = fields.front();
  p.generator = find_generator(name);
  if (p.generator == nullptr) {
    const std::string nearest = nearest_name(name, trajectory_names());
    throw std::invalid_argument(
        fmt::format("{}{}; a trajectory is NAME[:KEY=VALUE]..., NAME one of {}",
                    name.empty() ? std::string("no trajectory name")
                                 : fmt::format("unknown trajectory '{}'", name),
                    nearest.empty() ? "" : fmt::format(" (did you mean '{}'?)", nearest),
                    join(trajectory_names())));
  }
  std::vector<Key> keys = p.generator->keys;
  keys.push_back(kTimeScale);
  std::vector<std::string> key_names;
  for (const Key& k : keys) {
    key_names.push_back(k.name);
    p.values[k.name] = k.default_text;
  }
  std::size_t first_key = 1;
  if (name == "file") {
    if (fields.size() < 2 || fields[1].empty()) {
      throw std::invalid_argument(
          "file: needs the path of a CSV of t,x,y,z[,yaw] rows: file:PATH (a path without ':')");
    }
    p.path = fields[1];
    first_key = 2;
  }
  std::map<std::string, bool> given;
  for (std::size_t i = first_key; i < fields.size(); ++i) {
    const std::string& field = fields[i];
    const std::size_t equals = field.find('=');
    if (field.empty()) {
      throw std::invalid_argument(
          fmt::format("{}: an empty field; separate KEY=VALUE fields by single colons", name));
    }
    if (equals == std::string::npos) {
      throw std::invalid_argument(fmt::format("{}: '{}' is not KEY=VALUE; {} takes {}", name, field,
                                              name, join(key_names)));
    }
    const std::string key = trim(field.substr(0, equals));
    const std::string value = trim(field.substr(equals + 1));
    const auto known =
        std::find_if(keys.begin(), keys.end(), [&](const Key& k) { return key == k.name; });
    if (known == keys.end()) {
      const std::string nearest = nearest_name(key, key_names);
      throw std::invalid_argument(
          fmt::format("{} has no key '{}'{}; {} takes {}", name, key,
                      nearest.empty() ? "" : fmt::format(" (did you mean '{}'?)", nearest), name,
                      join(key_names)));
    }
    if (given[key]) {
      throw std::invalid_argument(fmt::format("{} key '{}' is given twice", name, key));
    }
    given[key] = true;
    const std::string problem = value_problem(*known, value);
    if (!problem.empty()) {
      throw std::invalid_argument(fmt::format("{} key '{}' = '{}': {}", name, key, value, problem));
    }
    p.values[key] = value;
  }
  return p;
}

QuinticTrajectory make(const ParsedSpec& p) {
  const Values values(p.values);
  QuinticTrajectory t = p.generator->make != nullptr
                            ? p.generator->make(values)
                            : QuinticTrajectory(read_waypoints_csv(p.path));
  const double scale = values.number(kTimeScale.name);
  return scale == 1.0 ? t : time_scaled(t, scale);
}

}  // namespace

std::vector<std::string> trajectory_names() {
  std::vector<std::string> names;
  for (const Generator& g : generators()) names.emplace_back(g.name);
  return names;
}

std::vector<std::string> trajectory_spec_forms() {
  std::vector<std::string> forms;
  for (const Generator& g : generators()) {
    std::string form = g.make == nullptr ? fmt::format("{}:PATH", g.name) : g.name;
    for (const Key& k : g.keys) {
      form += fmt::format(":{}={}", k.name,
                          k.kind == KeyKind::kHeading ? "fixed|tangent" : k.default_text);
    }
    forms.push_back(form);
  }
  forms.push_back(fmt::format("every spec also takes {}={} ({}: every waypoint time times it)",
                              kTimeScale.name, kTimeScale.default_text, kTimeScale.allowed()));
  return forms;
}

QuinticTrajectory trajectory_from_spec(const std::string& spec) { return make(parse(spec)); }

std::string trajectory_spec_problem(const std::string& spec) {
  try {
    const ParsedSpec p = parse(spec);
    if (p.generator->make != nullptr) make(p);  // Its waypoints, cross-key checks included.
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

namespace {

// A family's fields: the generator's name (and a file's path) first, then each KEY=VALUE with
// its range, if VALUE is one.
struct FamilyField {
  std::string text;          // As written, for a field that is not a range.
  const Key* key = nullptr;  // For a range.
  std::string lower, upper;
};

// Splits `family` into fields, checking each range against its key; throws
// std::invalid_argument. Fields that are not ranges are left for parse() to check.
std::vector<FamilyField> family_fields(const std::string& family) {
  const std::vector<std::string> fields = split_trimmed(family, ':');
  const Generator* generator = find_generator(fields.front());
  std::vector<FamilyField> out;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    const std::string& field = fields[i];
    const std::size_t equals = field.find('=');
    const std::size_t dots = field.find("..");
    if (i == 0 || generator == nullptr || equals == std::string::npos ||
        dots == std::string::npos || dots < equals) {
      out.push_back({field, nullptr, "", ""});
      continue;
    }
    const std::string name = trim(field.substr(0, equals));
    std::vector<Key> keys = generator->keys;
    keys.push_back(kTimeScale);
    const auto key =
        std::find_if(keys.begin(), keys.end(), [&](const Key& k) { return name == k.name; });
    if (key == keys.end()) {
      out.push_back({field, nullptr, "", ""});  // parse() names the unknown key.
      continue;
    }
    FamilyField f{"", nullptr, trim(field.substr(equals + 1, dots - equals - 1)),
                  trim(field.substr(dots + 2))};
    if (key->kind == KeyKind::kHeading) {
      throw std::invalid_argument(
          fmt::format("{} key '{}' = '{}': a range needs a number; {} takes 'fixed' or 'tangent'",
                      generator->name, name, field.substr(equals + 1), name));
    }
    for (const std::string* end : {&f.lower, &f.upper}) {
      const std::string problem = value_problem(*key, *end);
      if (!problem.empty()) {
        throw std::invalid_argument(fmt::format("{} key '{}' range {}..{}: '{}' {}",
                                                generator->name, name, f.lower, f.upper, *end,
                                                problem));
      }
    }
    double lo = 0.0, hi = 0.0;
    parse_finite(f.lower, lo);
    parse_finite(f.upper, hi);
    if (key->kind == KeyKind::kSeed) {
      std::uint64_t a = 0, b = 0;
      std::from_chars(f.lower.data(), f.lower.data() + f.lower.size(), a);
      std::from_chars(f.upper.data(), f.upper.data() + f.upper.size(), b);
      lo = static_cast<double>(a);
      hi = static_cast<double>(b);
    }
    if (!(lo <= hi)) {
      throw std::invalid_argument(
          fmt::format("{} key '{}' range {}..{}: must be LO..HI with LO <= HI", generator->name,
                      name, f.lower, f.upper));
    }
    // The key itself, not the copy above: generators() and kTimeScale outlive every call.
    f.key = &kTimeScale;
    for (const Key& k : generator->keys) {
      if (name == k.name) f.key = &k;
    }
    out.push_back(f);
  }
  return out;
}

// The spec with every range at `pick(field)`.
template <typename Pick>
std::string spec_with(const std::vector<FamilyField>& fields, Pick pick) {
  std::string spec;
  for (const FamilyField& f : fields) {
    if (!spec.empty()) spec += ':';
    spec += f.key == nullptr ? f.text : fmt::format("{}={}", f.key->name, pick(f));
  }
  return spec;
}

}  // namespace

std::string draw_trajectory_spec(const std::string& family, RandomEngine& engine) {
  const std::string problem = trajectory_family_problem(family);
  if (!problem.empty()) throw std::invalid_argument(problem);
  return spec_with(family_fields(family), [&engine](const FamilyField& f) -> std::string {
    if (f.key->kind == KeyKind::kSeed) {
      std::uint64_t a = 0, b = 0;
      std::from_chars(f.lower.data(), f.lower.data() + f.lower.size(), a);
      std::from_chars(f.upper.data(), f.upper.data() + f.upper.size(), b);
      const std::uint64_t span = b - a;
      return std::to_string(span == UINT64_MAX ? engine() : a + engine() % (span + 1));
    }
    double lo = 0.0, hi = 0.0;
    parse_finite(f.lower, lo);
    parse_finite(f.upper, hi);
    const double u = uniform01(engine);
    if (f.key->kind == KeyKind::kWhole) {
      return fmt::format("{}", std::min(hi, std::floor(lo + u * (hi - lo + 1.0))));
    }
    // Four significant digits, kept within the range the key allows.
    double v = std::stod(fmt::format("{:.4g}", lo + u * (hi - lo)));
    v = std::clamp(v, lo, hi);
    return fmt::format("{}", v);
  });
}

std::string trajectory_family_problem(const std::string& family) {
  try {
    const std::vector<FamilyField> fields = family_fields(family);
    for (const bool upper : {false, true}) {
      const std::string spec =
          spec_with(fields, [upper](const FamilyField& f) { return upper ? f.upper : f.lower; });
      const std::string problem = trajectory_spec_problem(spec);
      if (!problem.empty()) {
        return fmt::format("trajectory family '{}' at its ranges' {} ends: {}", family,
                           upper ? "upper" : "lower", problem);
      }
    }
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

std::string with_absolute_path(const std::string& spec) {
  const std::vector<std::string> fields = split_trimmed(spec, ':');
  if (fields.size() < 2 || fields[0] != "file" || fields[1].empty()) return spec;
  const std::filesystem::path path(fields[1]);
  if (path.is_absolute()) return spec;
  std::string out = "file:" + std::filesystem::absolute(path).lexically_normal().string();
  for (std::size_t i = 2; i < fields.size(); ++i) out += ":" + fields[i];
  return out;
}

}  // namespace quadtune
