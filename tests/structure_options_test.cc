// The controller's structure in gains files and on the command line (io/structure_options.h).
#include "io/structure_options.h"

#include <cstdlib>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "io/flight_options.h"
#include "io/usage_error.h"

namespace quadtune {
namespace {

std::string temp_file(const std::string& name, const std::string& text) {
  const char* dir = std::getenv("TMPDIR");
  const std::string path = std::string(dir ? dir : "/tmp") + "/" + name;
  std::ofstream(path) << text;
  return path;
}

TEST(StructureOptions, AGainsFileCarriesItsStructure) {
  Gains g = published_gains();
  g.structure = flight_stack_structure(35.0);
  g.structure.yaw_margin = 0.05;
  g.structure.max_thrust_fraction = 0.9;
  const std::string text = format_gains_ini(g, {"test"});
  EXPECT_NE(text.find("allocation = desaturate"), std::string::npos) << text;
  const Gains back = read_gains_file(temp_file("structure_round_trip.ini", text));
  EXPECT_EQ(back.structure, g.structure);
  EXPECT_EQ(back, g);
}

// The seed's gains files keep their form: no structure keys, and a file without them is the
// seed's structure.
TEST(StructureOptions, TheSeedsFilesAreAsBefore) {
  const std::string text = format_gains_ini(published_gains(), {});
  EXPECT_EQ(format_structure_ini(seed_structure()), "");
  EXPECT_EQ(text.find("allocation"), std::string::npos);
  EXPECT_EQ(read_gains_file(temp_file("seed_structure.ini", text)).structure, seed_structure());
}

TEST(StructureOptions, BadStructureKeysAreNamed) {
  const std::string gains = format_gains_ini(published_gains(), {});
  try {
    read_gains_file(temp_file("bad_allocation.ini", gains + "allocation = clip\n"));
    ADD_FAILURE();
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("allocation"), std::string::npos) << e.what();
  }
  try {
    read_gains_file(temp_file("shorthand.ini", gains + "structure = flight-stack\n"));
    ADD_FAILURE();
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("command-line shorthand"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace quadtune
