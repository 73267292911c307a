#include "sim/trace_csv.h"

#include <iterator>

#include <fmt/format.h>
#include <fmt/ranges.h>

namespace quadtune {

CsvTraceWriter::CsvTraceWriter(std::ostream& out, const std::vector<std::string>& comment_lines)
    : out_(out) {
  for (const std::string& line : comment_lines) out_ << "# " << line << '\n';
  out_ << fmt::format("{}\n", fmt::join(trace_column_names(), ","));
}

void CsvTraceWriter::record(const TraceRow& r) {
  line_.clear();
  auto out = std::back_inserter(line_);
  const std::array<double, kTraceColumns> values = trace_values(r);
  fmt::format_to(out, "{}", values[0]);
  for (int i = 1; i < kTraceColumns; ++i) fmt::format_to(out, ",{}", values[i]);
  line_ += '\n';
  out_ << line_;
}

}  // namespace quadtune
