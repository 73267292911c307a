#include "tuner/identify/flight_record.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>

#include "core/file_checks.h"
#include "core/text_fields.h"

namespace quadtune {

namespace {

std::vector<std::string> split(const std::string& line, char separator) {
  std::vector<std::string> out;
  std::stringstream in(line);
  std::string field;
  while (std::getline(in, field, separator)) out.push_back(trim(field));
  if (!line.empty() && line.back() == separator) out.emplace_back();
  return out;
}

bool is_command(const std::string& quantity) { return quantity.rfind("w_cmd", 0) == 0; }
bool is_speed(const std::string& quantity) {
  return quantity.size() == 2 && quantity[0] == 'w' && quantity[1] >= '1' && quantity[1] <= '4';
}

// No line, and nothing before the header row, is longer than this: a file that is not a CSV (a
// binary file, /dev/zero) is refused after this much, not read to the end of memory.
constexpr std::streamsize kMaxLineBytes = 64 << 10;

// The lines of a stream, each at most kMaxLineBytes long.
class LineReader {
 public:
  enum class Result { kLine, kEnd, kTooLong };
  explicit LineReader(std::istream& in) : in_(in), buffer_(kMaxLineBytes + 1) {}
  // The next line into `line`, without its '\n' (the last one may lack it).
  Result next(std::string& line) {
    in_.getline(buffer_.data(), kMaxLineBytes + 1);
    const std::streamsize extracted = in_.gcount();  // With the '\n', when there was one.
    if (in_.fail() && !in_.eof()) return Result::kTooLong;
    if (in_.fail() && extracted == 0) return Result::kEnd;
    line.assign(buffer_.data(), static_cast<std::size_t>(in_.eof() ? extracted : extracted - 1));
    if (in_.eof()) in_.clear(std::ios::eofbit);
    return Result::kLine;
  }

 private:
  std::istream& in_;
  std::vector<char> buffer_;
};

std::string header_excerpt(const std::vector<std::string>& header) {
  return header.size() > 12
             ? fmt::format("{}, ...", fmt::join(header.begin(), header.begin() + 12, ", "))
             : fmt::format("{}", fmt::join(header, ", "));
}

}  // namespace

const std::vector<std::string>& flight_quantity_names() {
  static const std::vector<std::string> names = {
      "time", "x",     "y",   "z",         "vx",         "vy",       "vz",
      "roll", "pitch", "yaw", "roll_rate", "pitch_rate", "yaw_rate", "w1",
      "w2",   "w3",    "w4",  "w_cmd1",    "w_cmd2",     "w_cmd3",   "w_cmd4"};
  return names;
}

const std::map<std::string, std::string>& default_flight_columns() {
  static const std::map<std::string, std::string> columns = {
      {"time", "time_s"},
      {"x", "x_m"},
      {"y", "y_m"},
      {"z", "z_m"},
      {"vx", "vx_m_s"},
      {"vy", "vy_m_s"},
      {"vz", "vz_m_s"},
      {"roll", "roll_rad"},
      {"pitch", "pitch_rad"},
      {"yaw", "yaw_rad"},
      {"roll_rate", "roll_rate_rad_s"},
      {"pitch_rate", "pitch_rate_rad_s"},
      {"yaw_rate", "yaw_rate_rad_s"},
      {"w1", "w1_rad_s"},
      {"w2", "w2_rad_s"},
      {"w3", "w3_rad_s"},
      {"w4", "w4_rad_s"},
      {"w_cmd1", "w_cmd1_rad_s"},
      {"w_cmd2", "w_cmd2_rad_s"},
      {"w_cmd3", "w_cmd3_rad_s"},
      {"w_cmd4", "w_cmd4_rad_s"},
  };
  return columns;
}

std::map<std::string, std::string> parse_column_map(const std::string& text) {
  std::map<std::string, std::string> columns = default_flight_columns();
  const std::string allowed = fmt::format("entries are QUANTITY=COLUMN, QUANTITY one of {}",
                                          fmt::join(flight_quantity_names(), ", "));
  for (const std::string& entry : split(text, ',')) {
    if (entry.empty()) continue;
    const auto eq = entry.find('=');
    if (eq == std::string::npos) {
      throw std::invalid_argument(fmt::format("'{}' has no '=': {}", entry, allowed));
    }
    const std::string quantity = trim(entry.substr(0, eq));
    const std::string column = trim(entry.substr(eq + 1));
    if (columns.count(quantity) == 0) {
      throw std::invalid_argument(fmt::format("'{}' is not a quantity: {}", quantity, allowed));
    }
    if (column.empty()) {
      throw std::invalid_argument(fmt::format("'{}' maps to no column: {}", entry, allowed));
    }
    columns[quantity] = column;
  }
  return columns;
}

FlightRecord read_flight_record(const std::string& path,
                                const std::map<std::string, std::string>& columns) {
  FlightRecord record;
  record.source = fmt::format("trace '{}'", path);
  if (const std::string reason = unreadable_file_reason(path); !reason.empty()) {
    throw std::invalid_argument(fmt::format("{} {}", record.source, reason));
  }
  std::ifstream in(path);
  if (!in) throw std::invalid_argument(fmt::format("{} cannot be read", record.source));
  std::string line;
  long line_number = 0;
  std::vector<std::string> header;
  LineReader lines(in);
  std::streamsize before_header = 0;
  while (before_header <= kMaxLineBytes) {
    const LineReader::Result read = lines.next(line);
    if (read == LineReader::Result::kEnd) break;
    ++line_number;
    before_header += read == LineReader::Result::kTooLong
                         ? kMaxLineBytes + 1
                         : static_cast<std::streamsize>(line.size()) + 1;
    if (before_header > kMaxLineBytes) break;
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') continue;
    header = split(t, ',');
    break;
  }
  if (header.empty()) {
    throw std::invalid_argument(fmt::format(
        "{} has no header row (CSV, columns named){}", record.source,
        before_header > kMaxLineBytes ? fmt::format(" in its first {} KiB", kMaxLineBytes >> 10)
                                      : ""));
  }
  // Where each quantity sits in a row (-1: not there).
  std::map<std::string, int> index;
  for (const std::string& quantity : flight_quantity_names()) {
    const std::string& column = columns.at(quantity);
    const auto at = std::find(header.begin(), header.end(), column);
    index[quantity] = at == header.end() ? -1 : static_cast<int>(at - header.begin());
  }
  // The rotor speeds and the rotor commands are groups: each all there or all missing, and at
  // least one of them there (something must drive the rotors).
  int commands = 0, speeds = 0;
  for (const std::string& quantity : flight_quantity_names()) {
    if (index[quantity] >= 0) {
      commands += is_command(quantity);
      speeds += is_speed(quantity);
      continue;
    }
    if (is_command(quantity) || is_speed(quantity)) continue;
    throw std::invalid_argument(fmt::format(
        "{} has no column '{}' (the {}): map it with --columns {}=NAME (its header: {})",
        record.source, columns.at(quantity), quantity, quantity, header_excerpt(header)));
  }
  if (commands != 0 && commands != 4) {
    throw std::invalid_argument(fmt::format(
        "{} has {} of the four rotor command columns w_cmd1..w_cmd4: give all four or none",
        record.source, commands));
  }
  if (speeds != 0 && speeds != 4) {
    throw std::invalid_argument(
        fmt::format("{} has {} of the four rotor speed columns w1..w4: give all four or none",
                    record.source, speeds));
  }
  if (commands == 0 && speeds == 0) {
    throw std::invalid_argument(fmt::format(
        "{} has neither rotor speeds ('{}' ... for w1..w4) nor rotor commands ('{}' ... for "
        "w_cmd1..w_cmd4): one of the two must drive the rotors; map them with --columns "
        "w1=NAME,... or w_cmd1=NAME,... (its header: {})",
        record.source, columns.at("w1"), columns.at("w_cmd1"), header_excerpt(header)));
  }
  record.has_commands = commands == 4;
  record.has_speeds = speeds == 4;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (LineReader::Result read; (read = lines.next(line)) != LineReader::Result::kEnd;) {
    ++line_number;
    if (read == LineReader::Result::kTooLong) {
      throw std::invalid_argument(fmt::format("{} line {} is longer than {} KiB: not a CSV record",
                                              record.source, line_number, kMaxLineBytes >> 10));
    }
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') continue;
    const std::vector<std::string> fields = split(t, ',');
    if (fields.size() != header.size()) {
      throw std::invalid_argument(fmt::format("{} line {}: {} fields, the header has {}",
                                              record.source, line_number, fields.size(),
                                              header.size()));
    }
    auto value = [&](const std::string& quantity) {
      const int i = index[quantity];
      if (i < 0) return nan;
      const std::string& text = fields[i];
      double v = 0.0;
      const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
      if (text.empty() || ec != std::errc() || ptr != text.data() + text.size() ||
          !std::isfinite(v)) {
        throw std::invalid_argument(
            fmt::format("{} line {} column '{}' = '{}': must be a finite "
                        "number",
                        record.source, line_number, header[i], text));
      }
      return v;
    };
    FlightSample s;
    s.time_s = value("time");
    s.position_m = {value("x"), value("y"), value("z")};
    s.velocity_m_s = {value("vx"), value("vy"), value("vz")};
    s.euler_rad = {value("roll"), value("pitch"), value("yaw")};
    s.euler_rate_rad_s = {value("roll_rate"), value("pitch_rate"), value("yaw_rate")};
    s.rotor_speed_rad_s = {value("w1"), value("w2"), value("w3"), value("w4")};
    s.rotor_command_rad_s = {value("w_cmd1"), value("w_cmd2"), value("w_cmd3"), value("w_cmd4")};
    if (!record.samples.empty() && !(s.time_s > record.samples.back().time_s)) {
      throw std::invalid_argument(fmt::format(
          "{} line {}: time {} s does not come after the previous sample's {} s: timestamps "
          "must strictly increase",
          record.source, line_number, s.time_s, record.samples.back().time_s));
    }
    record.samples.push_back(s);
  }
  return record;
}

}  // namespace quadtune
