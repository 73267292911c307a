// The one list of column names (io/columns.h): every name once, no metric and cost term sharing
// one, each documented in docs/metrics.md with its unit, and the tables that take their columns
// from it (sweep.csv, history.csv) holding each exactly once.
#include "io/columns.h"

#include <algorithm>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "io/tune_outputs.h"

namespace quadtune {
namespace {

std::string read_docs(const std::string& name) {
  std::ifstream in(std::string(QUADTUNE_SOURCE_DIR) + "/docs/" + name);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::vector<std::string> all_names() {
  std::vector<std::string> names = {std::string(kCostColumn), std::string(kNominalExcessColumn)};
  for (const MetricColumn& c : metric_columns()) names.emplace_back(c.name);
  for (const CostTermColumn& c : cost_term_columns()) names.emplace_back(c.name);
  return names;
}

TEST(Columns, EveryNameIsUsedOnceAndCostTermsArePrefixed) {
  const std::vector<std::string> names = all_names();
  EXPECT_EQ(std::set<std::string>(names.begin(), names.end()).size(), names.size());
  for (const CostTermColumn& c : cost_term_columns()) {
    EXPECT_EQ(c.name.substr(0, 5), "cost_") << c.name;
  }
  EXPECT_EQ(gain_column("kp"), "gain_kp");
}

TEST(Columns, EachFieldIsItsOwnMetric) {
  // Every accessor reaches a different field: writing each in turn changes only its column.
  Metrics m;
  for (std::size_t i = 0; i < metric_columns().size(); ++i) metric_columns()[i].field(m) = i + 1.0;
  for (std::size_t i = 0; i < metric_columns().size(); ++i) {
    EXPECT_EQ(metric_columns()[i].field(m), i + 1.0) << metric_columns()[i].name;
  }
  EXPECT_EQ(metric_columns()[0].name, "flown_time_s");
  EXPECT_EQ(m.flown_time_s, 1.0);
}

TEST(Columns, DocsListEveryNameWithItsUnit) {
  const std::string docs = read_docs("metrics.md");
  for (const MetricColumn& c : metric_columns()) {
    EXPECT_NE(docs.find(fmt::format("| `{}` | {} |", c.name, c.unit)), std::string::npos)
        << c.name << " (" << c.unit << ") is not in docs/metrics.md";
  }
  for (const std::string& name : {std::string(kCostColumn), std::string(kNominalExcessColumn)}) {
    EXPECT_NE(docs.find(fmt::format("| `{}` | 1 |", name)), std::string::npos) << name;
  }
  for (const CostTermColumn& c : cost_term_columns()) {
    EXPECT_NE(docs.find(fmt::format("| `{}` | 1 |", c.name)), std::string::npos) << c.name;
  }
}

TEST(Columns, HistoryHoldsEachNameOnceAndTheGainsPrefixed) {
  const std::string header = history_header_row();
  std::vector<std::string> columns;
  std::stringstream row(header.substr(0, header.size() - 1));
  for (std::string column; std::getline(row, column, ',');) columns.push_back(column);
  for (const std::string& name : all_names()) {
    EXPECT_EQ(std::count(columns.begin(), columns.end(), name), 1) << name;
  }
  for (const std::string_view gain : gain_names()) {
    EXPECT_EQ(std::count(columns.begin(), columns.end(), gain_column(gain)), 1) << gain;
  }
}

}  // namespace
}  // namespace quadtune
