// In-process tests of the CLI helpers (app/cli_util.hpp, app/analysis_commands.hpp): speed and
// sweep lists (A:B:STEP and comma lists, bounds, order, the 1000-point limit and its messages),
// wake configurations and their trim.csv names, the integer/number option checks, the flight
// condition bounds, the output-folder checks and the atomic write, the simulate input names and
// the damp table of a system whose eigenvalues are known in closed form.

#include "app/cli_util.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <Eigen/Core>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "analysis/modes.hpp"
#include "app/analysis_commands.hpp"
#include "model/state.hpp"
#include "model/units.hpp"
#include "test_errors.hpp"

namespace heliwake::test::cli_util_unit {

namespace fs = std::filesystem;
using namespace heliwake::app;
using Speeds = std::vector<double>;

using heliwake::test::error_of;

TEST(SweepLists, RangesAndListsGiveExactlyTheDocumentedValues) {
  // The README's default sweep: 0:140:10 is 15 speeds, each lo + i * step exactly.
  const Speeds v = parse_speeds("0:140:10");
  ASSERT_EQ(v.size(), 15u);
  for (std::size_t i = 0; i < v.size(); ++i) EXPECT_EQ(v[i], 10.0 * static_cast<double>(i));
  // Inclusive end despite round-off in (hi - lo) / step (0.3 / 0.1 = 2.9999999999999996).
  EXPECT_EQ(parse_speeds("0:0.3:0.1").size(), 4u);
  EXPECT_EQ(parse_speeds("40:40:5"), Speeds{40.0});
  EXPECT_EQ(parse_speeds("0:15:10"), (Speeds{0.0, 10.0}));
  EXPECT_EQ(parse_speeds("0,20,42.5"), (Speeds{0.0, 20.0, 42.5}));
  EXPECT_EQ(parse_speeds("400"), Speeds{400.0});
  EXPECT_EQ(parse_speeds("1e2"), Speeds{100.0});
  // Another swept option (trim --sideslip-deg): negative bounds, its own name and unit.
  const SweepSpec sideslip{"--sideslip-deg", "sideslip angles", "deg", -45.0, 45.0};
  EXPECT_EQ(parse_sweep("-10:10:5", sideslip), (Speeds{-10, -5, 0, 5, 10}));
  EXPECT_EQ(error_of([&] { parse_sweep("-60:0:10", sideslip); }),
            "--sideslip-deg: -60 deg is outside [-45, 45]");
  // At most 1000 values, counted before anything is allocated.
  const SweepSpec wide{"--x", "values", "u", 0.0, 5000.0};
  EXPECT_EQ(parse_sweep("1:1000:1", wide).size(), 1000u);
  EXPECT_EQ(error_of([&] { parse_sweep("0:1000:1", wide); }),
            "--x: 0:1000:1 gives 1001 points (at most 1000)");
  EXPECT_EQ(error_of([&] { parse_sweep("0:400:1e-300", wide); }),
            "--x: 0:400:1e-300 gives 4e+302 points (at most 1000)");
}

TEST(SweepLists, BadListsAreRefusedNamingTheOptionAndTheProblem) {
  const std::vector<std::pair<std::string, std::string>> bad{
      {"", "--speeds: no speeds given"},
      {"60:0:10", "--speeds: range 60:0:10 is reversed (A:B:STEP needs A <= B)"},
      {"0:100:0", "--speeds: step must be > 0 (got 0)"},
      {"0:100:-10", "--speeds: step must be > 0 (got -10)"},
      {"0:100", "--speeds: '0:100' is not A:B:STEP (three numbers)"},
      {"0:100:10:5", "--speeds: '0:100:10:5' is not A:B:STEP (three numbers)"},
      {"0::10", "--speeds: '0::10' is not A:B:STEP (three numbers)"},
      {"0:100:x", "--speeds: 'x' is not a number"},
      {"0,,20", "--speeds: entry 2 of '0,,20' is empty"},
      {"0,20,", "--speeds: entry 3 of '0,20,' is empty"},
      {"20,10", "--speeds: speeds must be increasing (10 after 20)"},
      {"20,20", "--speeds: speeds must be increasing (20 after 20)"},
      {"0,abc", "--speeds: 'abc' is not a number"},
      {"0,10kt", "--speeds: '10kt' is not a number"},
      {"0,nan", "--speeds: 'nan' is not a number"},
      {"0,inf", "--speeds: 'inf' is not a number"},
      {"-10,0", "--speeds: -10 kt is outside [0, 400]"},
      {"500", "--speeds: 500 kt is outside [0, 400]"},
      {"1e308", "--speeds: 1e308 kt is outside [0, 400]"},
  };
  for (const auto& [text, message] : bad)
    EXPECT_EQ(error_of([&] { parse_speeds(text); }), message) << "'" << text << "'";
  std::string many;
  for (int i = 0; i < 1001; ++i) many += (i ? "," : "") + std::to_string(i % 400);
  EXPECT_EQ(error_of([&] { parse_speeds(many); }), "--speeds: 1001 speeds listed (at most 1000)");
}

TEST(WakeLists, ConfigurationsAndTheirTrimCsvNames) {
  EXPECT_EQ(parse_wake("off").a, model::WakeActivation::off().a);
  EXPECT_EQ(parse_wake("all").a, model::WakeActivation::all().a);
  EXPECT_EQ(activation_name(parse_wake("off")), "off");
  EXPECT_EQ(activation_name(parse_wake("all")), "all");
  // Every non-empty subset of the targets, listed in reverse order: the name is canonical.
  for (unsigned mask = 1; mask < (1u << model::kWakeTargetCount); ++mask) {
    std::string list, name;
    int count = 0;
    for (int k = model::kWakeTargetCount - 1; k >= 0; --k)
      if (mask & (1u << k))
        list += (list.empty() ? "" : ",") +
                std::string(model::kWakeTargetNames[static_cast<std::size_t>(k)]);
    for (int k = 0; k < model::kWakeTargetCount; ++k)
      if (mask & (1u << k)) {
        name += (count++ ? "+" : "") +
                std::string(model::kWakeTargetNames[static_cast<std::size_t>(k)]);
      }
    const model::WakeActivation w = parse_wake(list);
    for (int k = 0; k < model::kWakeTargetCount; ++k)
      EXPECT_EQ(w.a[static_cast<std::size_t>(k)], (mask & (1u << k)) ? 1.0 : 0.0) << list;
    EXPECT_EQ(activation_name(w), count == model::kWakeTargetCount ? "all" : name) << list;
  }
  EXPECT_EQ(error_of([] { parse_wake(""); }),
            "--wake: no wake target given (off, all or a list of ht, vf, tr, tb, cw)");
  EXPECT_EQ(error_of([] { parse_wake("ht,xx"); }),
            "--wake: 'xx' is not one of off, all, ht, vf, tr, tb, cw");
  EXPECT_EQ(error_of([] { parse_wake("ht,"); }),
            "--wake: '' is not one of off, all, ht, vf, tr, tb, cw");
  EXPECT_EQ(error_of([] { parse_wake("ht,off"); }),
            "--wake: 'off' is not one of off, all, ht, vf, tr, tb, cw");
  EXPECT_EQ(error_of([] { parse_wake("ht,ht"); }), "--wake: 'ht' is given twice");
}

TEST(OptionChecks, IntegersAndNumbersWithTheirRuleInTheMessage) {
  const CLI::Validator jobs = integer_in(1, 256);
  for (const char* ok : {"1", "8", "256"}) EXPECT_EQ(jobs(std::string(ok)), "") << ok;
  for (const char* bad : {"0", "-1", "257", "1.5", "1e3", "two", "", "8x", "99999999999999999999",
                          "+2", " 2", "2 ", "-", "0x10"})
    EXPECT_EQ(jobs(std::string(bad)), std::string(bad) + ": must be an integer in [1, 256]") << bad;
  const CLI::Validator tolerance = number_in(0.0, std::numeric_limits<double>::infinity());
  for (const char* ok : {"0", "1e-6", "12.5", "1e300"})
    EXPECT_EQ(tolerance(std::string(ok)), "") << ok;
  for (const char* bad : {"-1", "-1e-300", "nan", "inf", "x", "", "1,5"})
    EXPECT_EQ(tolerance(std::string(bad)), std::string(bad) + ": must be a number >= 0") << bad;
  const CLI::Validator speed = number_in(0.0, 400.0);
  EXPECT_EQ(speed(std::string("400")), "");
  EXPECT_EQ(speed(std::string("400.5")), "400.5: must be a number in [0, 400]");
  EXPECT_EQ(speed(std::string("-0.1")), "-0.1: must be a number in [0, 400]");
}

TEST(FlightConditionOption, BoundsAreInclusiveAndTheResultIsInRadians) {
  const trim::FlightCondition c = flight_condition_option(30.0, -45.0, 20.0, 6000.0);
  EXPECT_DOUBLE_EQ(c.flight_path_rad, 30.0 * kDeg);
  EXPECT_DOUBLE_EQ(c.sideslip_rad, -45.0 * kDeg);
  EXPECT_DOUBLE_EQ(c.turn_rate_rad_s, 20.0 * kDeg);
  EXPECT_EQ(c.altitude_m, 6000.0);
  EXPECT_EQ(flight_condition_option(0, 0, 0).altitude_m, 0.0);
  EXPECT_EQ(flight_condition_option(0, 0, 0, -500.0).altitude_m, -500.0);
  EXPECT_EQ(error_of([] { flight_condition_option(-31, 0, 0); }),
            "--climb-deg: -31 deg must be in [-30, 30]");
  EXPECT_EQ(error_of([] { flight_condition_option(0, 50, 0); }),
            "--sideslip-deg: 50 deg must be in [-45, 45]");
  EXPECT_EQ(
      error_of([] { flight_condition_option(0, 0, std::numeric_limits<double>::infinity()); }),
      "--turn-rate-deg-s: inf deg/s must be in [-20, 20]");
  EXPECT_EQ(error_of([] { flight_condition_option(0, 0, 0, 6001); }),
            "--altitude-m: 6001 m must be in [-500, 6000] (ISA troposphere, the cases' envelope)");
  EXPECT_NE(error_of([] { flight_condition_option(std::nan(""), 0, 0); }).find("--climb-deg: "),
            std::string::npos);
  EXPECT_EQ(altitude_text(0.0), "");
  EXPECT_EQ(altitude_text(2000.0), ", 2000 m");
  EXPECT_EQ(altitude_text(-500.0), ", -500 m");
}

class OutputFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = fs::temp_directory_path() / ("heliwake_cli_util_" + std::to_string(getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    std::ofstream(dir / "plain.txt") << "x";
  }
  void TearDown() override { fs::remove_all(dir); }
  fs::path dir;
};

TEST_F(OutputFiles, FoldersAreCheckedBeforeAnyWork) {
  EXPECT_NO_THROW(prepare_output_folder(dir / "a" / "b"));
  EXPECT_TRUE(fs::is_directory(dir / "a" / "b"));
  EXPECT_NO_THROW(prepare_output_folder(dir / "a"));  // existing: fine
  EXPECT_EQ(error_of([&] {
              prepare_output_folder(dir / "plain.txt");
            }).rfind((dir / "plain.txt").string() + ": cannot create the output folder (", 0),
            0u);
  EXPECT_EQ(
      error_of([&] {
        prepare_output_folder(dir / "plain.txt" / "out");
      }).rfind((dir / "plain.txt" / "out").string() + ": cannot create the output folder (", 0),
      0u);
  EXPECT_NO_THROW(check_output_file("--out", "here.json"));  // the working folder
  EXPECT_NO_THROW(check_output_file("--out", dir / "x.json"));
  EXPECT_EQ(error_of([&] { check_output_file("--out", dir / "missing" / "x.json"); }),
            "--out: " + (dir / "missing").string() + " does not exist (create the folder first)");
  EXPECT_EQ(error_of([&] { check_output_file("--out", dir / "plain.txt" / "x.json"); }),
            "--out: " + (dir / "plain.txt").string() + " is not a folder");
  EXPECT_FALSE(fs::exists(dir / "missing"));
}

TEST_F(OutputFiles, AtomicWriteLeavesTheFileOrNothing) {
  write_atomic(dir / "out.csv", "a,b\n1,2\n");
  std::ifstream in(dir / "out.csv");
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_EQ(text.str(), "a,b\n1,2\n");
  write_atomic(dir / "out.csv", "new\n");  // replaces
  EXPECT_EQ(fs::file_size(dir / "out.csv"), 4u);
  EXPECT_FALSE(fs::exists(dir / "out.csv.partial"));
  const fs::path bad = dir / "missing" / "out.csv";
  EXPECT_EQ(error_of([&] { write_atomic(bad, "x"); }),
            bad.string() + ": cannot write (check the output folder)");
  EXPECT_FALSE(fs::exists(dir / "missing"));
}

TEST(SimulateInputs, NamesMapToTheControls) {
  EXPECT_EQ(control_from_input_name("col"), model::cu::theta0);
  EXPECT_EQ(control_from_input_name("lon"), model::cu::theta1s);
  EXPECT_EQ(control_from_input_name("lat"), model::cu::theta1c);
  EXPECT_EQ(control_from_input_name("ped"), model::cu::theta0_tr);
  EXPECT_EQ(error_of([] { (void)control_from_input_name("yaw"); }),
            "--input: 'yaw' is not one of col, lat, lon, ped");
}

// A block-diagonal system with eigenvalues -1 +- 2i and +0.5: damping 1/sqrt(5), frequency
// sqrt(5) rad/s, time to half amplitude ln 2 / 1 s; time to double ln 2 / 0.5 s.
TEST(DampTable, RowsCarryTheClosedFormDampingFrequencyAndTimes) {
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(3, 3);
  a << -1, 2, 0, -2, -1, 0, 0, 0, 0.5;
  const analysis::ModalAnalysis modes = analysis::analyze_modes(a, {"x", "y", "z"});
  const std::string table = damp_table(modes);
  std::istringstream in(table);
  std::string header;
  std::getline(in, header);
  EXPECT_NE(header.find("Eigenvalue (1/s)"), std::string::npos);
  EXPECT_NE(header.find("t_half/t_double (s)"), std::string::npos);
  std::vector<std::string> rows;
  for (std::string line; std::getline(in, line);) rows.push_back(line);
  ASSERT_EQ(rows.size(), 3u) << table;  // both members of the pair, and the real root
  int pair = 0, real = 0;
  for (const std::string& row : rows) {
    std::istringstream r(row);
    double re = 0, im = 0, zeta = 0, wn = 0, t = 0;
    std::string sign, imag_text;
    r >> re;
    if (row.find("i ") != std::string::npos) {
      r >> sign >> imag_text;  // "+ 2.0000e+00i" / "- 2.0000e+00i"
      im = std::stod(imag_text) * (sign == "-" ? -1 : 1);
      ++pair;
      r >> zeta >> wn >> t;
      // Four significant digits in the table: agreement to 5e-5 relative.
      EXPECT_NEAR(re, -1.0, 5e-5);
      EXPECT_NEAR(std::abs(im), 2.0, 5e-5);
      EXPECT_NEAR(zeta, 1.0 / std::sqrt(5.0), 5e-5);
      EXPECT_NEAR(wn, std::sqrt(5.0), 5e-4);
      EXPECT_NEAR(t, std::log(2.0), 5e-5);
      EXPECT_NE(row.find("(half)"), std::string::npos) << row;
    } else {
      ++real;
      r >> zeta >> wn >> t;
      EXPECT_NEAR(re, 0.5, 5e-5);
      EXPECT_NEAR(zeta, -1.0, 5e-5);
      EXPECT_NEAR(wn, 0.5, 5e-5);
      EXPECT_NEAR(t, std::log(2.0) / 0.5, 5e-4);
      EXPECT_NE(row.find("(double)"), std::string::npos) << row;
    }
  }
  EXPECT_EQ(pair, 2);
  EXPECT_EQ(real, 1);
}

}  // namespace heliwake::test::cli_util_unit
