// Plant files and presets: each preset restates the plant it names, a plant file that restates the
// built-in CrazyS plant flies it bit for bit, files round-trip, bad files are clear errors, and a
// plant set apart from the controller's model is what the plant flies.
#include "io/plant_file.h"

#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "io/usage_error.h"
#include "sim/trace_csv.h"
#include "tests/run_quadtune.h"

namespace quadtune {
namespace {

template <typename T>
bool same_bytes(const T& a, const T& b) {
  return std::memcmp(&a, &b, sizeof(T)) == 0;
}

std::string temp_file(const std::string& name, const std::string& text) {
  const std::filesystem::path path = std::filesystem::temp_directory_path() / ("plant_" + name);
  std::ofstream(path) << text;
  return path.string();
}

// The flight of the published set with `plant` (nullptr: today's built-in plant, the model's
// vehicle and the default CrazyS constants), its trace as CSV text.
std::string trace_of(PlantKind dynamics, const PlantDescription* plant, RolloutResult* result,
                     PlantMismatch mismatch = {}) {
  const VehicleParams model = crazyflie2();
  const Gains gains = published_gains();
  const QuinticTrajectory trajectory = default_trajectory();
  Scenario scenario;
  scenario.plant = dynamics;
  scenario.mismatch = mismatch;
  const SimulationOptions options;
  RolloutInputs in{model, gains, trajectory, scenario, options};
  if (plant != nullptr) {
    in.crazys = plant->crazys;
    in.plant_vehicle = plant->vehicle;
  }
  std::ostringstream text;
  CsvTraceWriter writer(text, {"test"});
  *result = fly(in, &writer);
  return text.str();
}

TEST(PlantPresets, CrazySRestatesTheBuiltInPlant) {
  const PlantDescription p = plant_preset("crazys");
  EXPECT_EQ(p.dynamics, PlantKind::kCrazyS);
  VehicleParams expected = crazyflie2();
  expected.gravity_m_s2 = CrazySExtras{}.gravity_m_s2;  // Gazebo's world, the plant's gravity.
  EXPECT_TRUE(same_bytes(p.vehicle, expected));
  EXPECT_TRUE(same_bytes(p.crazys, CrazySExtras{}));
  EXPECT_EQ(plant_preset_names().front(), "crazys");
}

TEST(PlantPresets, DesignRestatesTheHandoutVehicle) {
  const PlantDescription p = plant_preset("design");
  EXPECT_EQ(p.dynamics, PlantKind::kDesign);
  EXPECT_TRUE(same_bytes(p.vehicle, crazyflie2()));
}

TEST(PlantPresets, CrazyflieHasThePublishedIdentification) {
  // shared/reference/crazyflie.md: hover near 1790 rad/s, thrust-to-weight near 1.95, rotor drag
  // about 7e-3 N per m/s at hover, 0.072 s motors.
  const PlantDescription p = plant_preset("crazyflie");
  EXPECT_NEAR(hover_rotor_speed(p.vehicle), 1790.0, 5.0);
  const double thrust_to_weight =
      4 * p.vehicle.thrust_coefficient * p.vehicle.max_rotor_speed_rad_s *
      p.vehicle.max_rotor_speed_rad_s / (p.vehicle.mass_kg * p.vehicle.gravity_m_s2);
  EXPECT_NEAR(thrust_to_weight, 1.95, 0.01);
  EXPECT_NEAR(4 * hover_rotor_speed(p.vehicle) * p.crazys.rotor_drag_coefficient, 7.3e-3, 1e-4);
  EXPECT_EQ(p.crazys.motor_time_constant_up_s, 0.072);
  EXPECT_NEAR(p.vehicle.moment_coefficient_m * p.vehicle.thrust_coefficient, 7.8e-10, 1e-24);
  // RotorPy's induced inflow k_z: roll and pitch damping 2 k_z l^2 w of 5.0e-6 N m s/rad at hover.
  EXPECT_EQ(p.crazys.inflow_drag_coefficient, 7.553e-7);
  EXPECT_NEAR(2 * p.crazys.inflow_drag_coefficient * p.vehicle.arm_length_m *
                  p.vehicle.arm_length_m * hover_rotor_speed(p.vehicle),
              5.0e-6, 0.01e-6);
}

TEST(PlantPresets, CrazySHasNoInflowDrag) {
  for (const char* name : {"crazys", "crazys-multibody"}) {
    EXPECT_EQ(plant_preset(name).crazys.inflow_drag_coefficient, 0.0) << name;
  }
}

TEST(PlantPresets, MultibodyHasTheCompositeLeverAndInertia) {
  // Rotor links 4 x 0.5 g at 24 mm over a 27 g vehicle: the centre of mass 1.78 mm up.
  const PlantDescription p = plant_preset("crazys-multibody");
  EXPECT_NEAR(p.crazys.rotor_height_m, 0.024 - 4 * 0.0005 * 0.024 / 0.027, 1e-9);
  EXPECT_GT(p.vehicle.inertia_xx_kg_m2, plant_preset("crazys").vehicle.inertia_xx_kg_m2);
  // A 50 x 0.5 g box of 22.5 x 7 mm about its spin axis, spinning at w / 50.
  EXPECT_NEAR(p.vehicle.rotor_inertia_kg_m2, 0.025 * (0.0225 * 0.0225 + 0.007 * 0.007) / 12 / 50,
              1e-15);
}

TEST(PlantFile, RestatingTheCrazySPresetFliesBitIdenticallyToTheBuiltInPlant) {
  RolloutResult built_in, from_file;
  const std::string built_in_trace = trace_of(PlantKind::kCrazyS, nullptr, &built_in);
  const PlantDescription file =
      read_plant_file(temp_file("crazys.ini", plant_preset_text("crazys")));
  const std::string file_trace = trace_of(file.dynamics, &file, &from_file);
  ASSERT_EQ(built_in.status, RolloutStatus::kOk);
  EXPECT_EQ(built_in.metrics.rms_position_error_m, from_file.metrics.rms_position_error_m);
  EXPECT_EQ(built_in.metrics.saturation_fraction, from_file.metrics.saturation_fraction);
  EXPECT_EQ(built_in_trace, file_trace);
}

TEST(PlantFile, TheDesignPresetFliesTheDesignPlantBitIdentically) {
  RolloutResult built_in, preset;
  const std::string a = trace_of(PlantKind::kDesign, nullptr, &built_in);
  const PlantDescription design = plant_preset("design");
  const std::string b = trace_of(design.dynamics, &design, &preset);
  EXPECT_EQ(a, b);
}

TEST(PlantFile, APlantHeavierThanTheModelFliesAsTheMassMismatchDoes) {
  // The plant set apart from the model: a file with 1.1 x the mass is the mismatch scale 1.1.
  PlantDescription heavy = plant_preset("crazys");
  heavy.vehicle.mass_kg *= 1.1;
  const PlantDescription read = parse_plant_text(format_plant_ini(heavy, {}), "heavy");
  RolloutResult file_flight, scaled, nominal;
  PlantMismatch mismatch;
  mismatch.mass_scale = 1.1;
  const std::string a = trace_of(read.dynamics, &read, &file_flight);
  const std::string b = trace_of(PlantKind::kCrazyS, nullptr, &scaled, mismatch);
  trace_of(PlantKind::kCrazyS, nullptr, &nominal);
  EXPECT_EQ(a, b);
  EXPECT_NE(file_flight.metrics.rms_position_error_m, nominal.metrics.rms_position_error_m);
}

TEST(PlantFile, EveryPresetRoundTripsThroughItsFile) {
  for (const std::string& name : plant_preset_names()) {
    const PlantDescription p = plant_preset(name);
    const PlantDescription back = parse_plant_text(format_plant_ini(p, {"round trip"}), name);
    EXPECT_EQ(back.dynamics, p.dynamics) << name;
    EXPECT_TRUE(same_bytes(back.vehicle, p.vehicle)) << name;
    EXPECT_TRUE(same_bytes(back.crazys, p.crazys)) << name;
  }
}

void expect_usage_error(const std::string& text, const std::vector<std::string>& parts) {
  try {
    parse_plant_text(text, "plant file 'p.ini'");
    ADD_FAILURE() << "accepted:\n" << text;
  } catch (const UsageError& e) {
    for (const std::string& part : parts) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
  }
}

TEST(PlantFile, BadFilesAreClearErrors) {
  const std::string crazys = plant_preset_text("crazys");
  const std::string design = plant_preset_text("design");
  auto replaced = [](std::string text, const std::string& from, const std::string& to) {
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return text.replace(at, from.size(), to);
  };
  expect_usage_error(replaced(crazys, "mass = 0.027\n", ""), {"lacks mass", "rigid-body"});
  expect_usage_error(replaced(crazys, "mass = 0.027", "mass = -1"), {"'mass'", "> 0"});
  expect_usage_error(replaced(crazys, "mass = 0.027", "mass = nan"), {"'mass'"});
  expect_usage_error(replaced(crazys, "mass = 0.027", "mas = 0.027"), {"unknown key 'mas'"});
  expect_usage_error(crazys + "mass = 0.03\n", {"'mass'", "again"});
  expect_usage_error(replaced(crazys, "dynamics = rigid-body", "dynamics = gazebo"),
                     {"'dynamics'", "'rigid-body' or 'design'"});
  expect_usage_error(replaced(crazys, "dynamics = rigid-body\n", ""), {"lacks 'dynamics'"});
  expect_usage_error(design + "rotor-drag-coefficient = 0.1\n",
                     {"'rotor-drag-coefficient'", "does not apply to dynamics = design"});
  expect_usage_error(replaced(crazys, "min-rotor-speed = 0", "min-rotor-speed = 3000"),
                     {"min_rotor_speed", "below"});
  try {
    read_plant_file("/nonexistent/plant.ini");
    ADD_FAILURE();
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("plant file '/nonexistent/plant.ini' does not exist"),
              std::string::npos)
        << e.what();
  }
}

TEST(PlantFile, TheInflowDragMayBeLeftOutAndIsThenOff) {
  // Plant files written before the key existed mean a plant without the term.
  std::string text = plant_preset_text("crazyflie");
  const std::string key = "inflow-drag-coefficient = 7.553e-07\n";
  const auto at = text.find(key);
  ASSERT_NE(at, std::string::npos);
  const PlantDescription without = parse_plant_text(text.erase(at, key.size()), "old");
  EXPECT_EQ(without.crazys.inflow_drag_coefficient, 0.0);
  EXPECT_EQ(without.crazys.rotor_drag_coefficient,
            plant_preset("crazyflie").crazys.rotor_drag_coefficient);
  expect_usage_error(text + "inflow-drag-coefficient = -1e-7\n",
                     {"'inflow-drag-coefficient'", ">= 0"});
  expect_usage_error(plant_preset_text("design") + "inflow-drag-coefficient = 1e-7\n",
                     {"'inflow-drag-coefficient'", "does not apply to dynamics = design"});
}

TEST(ModelFile, APlantFileOrItsModelKeysGiveTheModel) {
  const PlantDescription crazyflie = plant_preset("crazyflie");
  const VehicleParams from_plant =
      read_model_file(temp_file("model_plant.ini", plant_preset_text("crazyflie")));
  EXPECT_TRUE(same_bytes(from_plant, crazyflie.vehicle));
  const VehicleParams from_design =
      read_model_file(temp_file("model_design.ini", plant_preset_text("design")));
  EXPECT_TRUE(same_bytes(from_design, crazyflie2()));
  try {
    read_model_file(temp_file("model_short.ini", "mass = 0.03\n"));
    ADD_FAILURE();
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("lacks inertia-xx"), std::string::npos) << e.what();
  }
}

using testing::run_quadtune;

TEST(PlantCommandLine, PresetsAndFilesFlyFromTheCommandLine) {
  const auto json = [](const std::string& args) {
    return run_quadtune("simulate --json " + args).out;
  };
  const std::string base = json("");
  const std::string file = temp_file("cli_crazys.ini", plant_preset_text("crazys"));
  auto without_plant = [](std::string text) {
    const auto at = text.find("\"plant\": ");
    return text.substr(0, at) + text.substr(text.find(',', at));
  };
  EXPECT_EQ(json("--plant crazys"), base);
  EXPECT_EQ(without_plant(json("--plant-file " + file)), without_plant(base));
  const auto crazyflie = run_quadtune("simulate --json --plant crazyflie");
  EXPECT_EQ(crazyflie.exit_code, 0) << crazyflie.out;
  EXPECT_NE(crazyflie.out.find("\"plant\": \"crazyflie\""), std::string::npos);
  const auto both = run_quadtune("simulate --plant design --plant-file " + file);
  EXPECT_EQ(both.exit_code, 2);
  EXPECT_NE(both.out.find("both given"), std::string::npos) << both.out;
  const auto bad = run_quadtune("simulate --model-file /nonexistent.ini");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.out.find("model file '/nonexistent.ini' does not exist"), std::string::npos)
      << bad.out;
  // The controller's model set apart: the crazyflie's model on the crazys plant differs.
  const std::string model = temp_file("cli_model.ini", plant_preset_text("crazyflie"));
  EXPECT_NE(json("--model-file " + model), base);
}

// A run folder stands on its own: the plant, model and gains files given by relative paths are
// stored by their absolute ones with their contents' digests, so the folder resumes and its
// validation re-flies from any folder; a file that has gone is reported as config.ini's, and one
// that changed is refused.
TEST(PlantCommandLine, ARunFolderNamesItsInputFilesFromAnyFolder) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "plant_run_folder";
  fs::remove_all(dir);
  fs::create_directories(dir / "elsewhere");
  std::ofstream(dir / "plant.ini") << plant_preset_text("crazyflie");
  std::ofstream(dir / "model.ini") << plant_preset_text("design");
  std::ofstream(dir / "start.ini") << "kp = 40\nkd = 1\nk1 = 15\nk2 = 100\nk3 = 100\nk4 = 10\n"
                                      "lambda1 = 7\nlambda2 = 15\nlambda3 = 15\nlambda4 = 5\n"
                                      "b1 = 1\nb2 = 1\nb3 = 1\nb4 = 1\n";
  const auto tune = run_quadtune(
      "tune --preset handout --plant-file plant.ini --model-file ./model.ini --gains start.ini "
      "--hold 1 --waypoints '0,0,0,0; 1,0,0,0.3' --free kp --budget 8 --scenarios 1 "
      "--validation-plants 1 --out run",
      testing::Captured::kStdoutAndStderr, dir);
  ASSERT_EQ(tune.exit_code, 0) << tune.out;
  std::ifstream in(dir / "run" / "config.ini");
  const std::string config((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (const char* name : {"plant", "model", "start"}) {
    const std::string path = (dir / (std::string(name) + ".ini")).string();
    EXPECT_NE(config.find(" = " + path + "\n"), std::string::npos) << name << "\n" << config;
    EXPECT_NE(config.find(" " + path + " holds fnv1a-64 "), std::string::npos) << config;
  }
  // The report names the plant file, not the dynamics it selects.
  EXPECT_NE(
      tune.out.find("on plant file '" + (dir / "plant.ini").string() + "' flying the --waypoints"),
      std::string::npos)
      << tune.out;
  const std::string run = (dir / "run").string();
  const auto resume =
      run_quadtune("tune --resume " + run, testing::Captured::kStdoutAndStderr, dir / "elsewhere");
  EXPECT_EQ(resume.exit_code, 0) << resume.out;
  EXPECT_NE(resume.out.find("holds a complete run"), std::string::npos) << resume.out;
  const auto sweep = run_quadtune("sweep --config validation.ini --out check.csv",
                                  testing::Captured::kStdoutAndStderr, dir / "run");
  EXPECT_EQ(sweep.exit_code, 0) << sweep.out;
  // The plant file changed: the run would fly another plant.
  std::ofstream(dir / "plant.ini", std::ios::app) << "# edited\n";
  const auto changed =
      run_quadtune("tune --resume " + run, testing::Captured::kStdoutAndStderr, dir / "elsewhere");
  EXPECT_EQ(changed.exit_code, 1) << changed.out;
  EXPECT_NE(changed.out.find("plant.ini holds fnv1a-64 "), std::string::npos) << changed.out;
  // The plant file gone: the message names config.ini, its line and the key.
  fs::remove(dir / "plant.ini");
  const auto gone =
      run_quadtune("tune --resume " + run, testing::Captured::kStdoutAndStderr, dir / "elsewhere");
  EXPECT_EQ(gone.exit_code, 2) << gone.out;
  EXPECT_NE(gone.out.find("config.ini' line "), std::string::npos) << gone.out;
  EXPECT_NE(gone.out.find("key 'plant-file' = '" + (dir / "plant.ini").string() +
                          "': plant file '" + (dir / "plant.ini").string() + "' does not exist"),
            std::string::npos)
      << gone.out;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace quadtune
