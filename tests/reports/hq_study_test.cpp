// `heliwake study --hq-boundaries` end to end (docs/handling_qualities.md), on a light study
// (Bo105, 0 and 40 kt, configuration off) with the synthetic charts of
// tests/reports/hq_boundaries_synthetic.json (made-up boxes, not ADS-33): the level column
// against an independent classification, the folder without the option untouched, the same
// bytes with workers and through shard + merge, and a bad file refused before anything is
// written.

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "reports/files.hpp"
#include "reports/format.hpp"
#include "reports/run_support.hpp"

namespace {

namespace fs = std::filesystem;
using heliwake::test::folder_differences;
using heliwake::test::run;
using namespace heliwake::reports;

const std::string kHqSource = HELIWAKE_SOURCE_DIR;
const std::string kHqCase = kHqSource + "/cases/bo105.json";
const std::string kHqCharts = kHqSource + "/tests/reports/hq_boundaries_synthetic.json";
const std::string kHqArgs = "--speeds 0,40 --configs off --bode-points 31 --quiet";

/// The synthetic charts, transcribed by hand as unions of closed boxes (the file's polygons are
/// drawn so): the test's own classification, independent of analysis/hq_levels.cpp.
struct HqBox {
  double x0, x1, y0, y1;
};
struct HqTestChart {
  std::string name, criterion, subject, task_class;
  double from_kt, below_kt;
  int outside;                                             ///< 0: none
  std::vector<std::pair<int, std::vector<HqBox>>> levels;  ///< (Level, its boxes)
};
const std::vector<HqTestChart> kHqTestCharts{
    {"synthetic_pitch_low_speed",
     "bandwidth",
     "pitch",
     "synthetic_tracking",
     0,
     30,
     3,
     {{1, {{3, 10, 0, 0.1}, {3, 5, 0.1, 0.3}}}, {2, {{1, 10, 0, 0.4}}}}},
    {"synthetic_pitch_forward",
     "bandwidth",
     "pitch",
     "synthetic_tracking",
     30,
     200,
     0,
     {{1, {{4, 10, 0, 0.2}}}, {2, {{2, 10, 0, 0.3}}}}},
    {"synthetic_roll",
     "bandwidth",
     "roll",
     "synthetic_tracking",
     0,
     200,
     0,
     {{1, {{5.7, 12, 0, 0.2}}}, {2, {{4, 12, 0, 0.3}}}}},
    {"synthetic_coupled_hover",
     "mid_term",
     "coupled_oscillation",
     "synthetic_tracking",
     0,
     30,
     3,
     {{1, {{0.35, 1, 0, 2}}}, {2, {{0, 1, 0, 2}}}}},
    {"synthetic_phugoid_forward",
     "mid_term",
     "phugoid",
     "synthetic_tracking",
     30,
     200,
     0,
     {{1, {{0.1, 1, 0, 2}}}, {2, {{0, 1, 0, 2}}}}},
    {"synthetic_dutch_roll_forward",
     "mid_term",
     "dutch_roll",
     "synthetic_tracking",
     30,
     200,
     0,
     {{1, {{0.19, 1, 0.4, 3}}}, {3, {{-1, 1, 0, 3}}}}},
    {"synthetic_pitch_other",
     "bandwidth",
     "pitch",
     "synthetic_other",
     0,
     200,
     0,
     {{1, {{0, 10, 0, 1}}}}}};

/// (chart name, Level text) of a point by the transcription above.
std::pair<std::string, std::string> hq_classify(const std::string& criterion,
                                                const std::string& subject,
                                                const std::string& task_class, double speed,
                                                double x, double y) {
  for (const HqTestChart& c : kHqTestCharts) {
    if (c.criterion != criterion || c.subject != subject || c.task_class != task_class ||
        !(c.from_kt <= speed && speed < c.below_kt))
      continue;
    if (std::isnan(x) || std::isnan(y)) return {c.name, ""};
    for (const auto& [level, boxes] : c.levels)  // in Level order: the best one first
      for (const HqBox& b : boxes)
        if (b.x0 <= x && x <= b.x1 && b.y0 <= y && y <= b.y1)
          return {c.name, std::to_string(level)};
    return {c.name, c.outside ? std::to_string(c.outside) : ""};
  }
  return {"", ""};
}

class HqStudy : public ::testing::Test {
 protected:
  static fs::path root;
  static void SetUpTestSuite() {
    root = fs::temp_directory_path() / ("heliwake_hq_study_" + std::to_string(getpid()));
    fs::create_directories(root);
  }
  static void TearDownTestSuite() { fs::remove_all(root); }
  /// The study into root/NAME with `extra` arguments (computed once per process).
  static fs::path study(const std::string& name, const std::string& extra) {
    const fs::path dir = root / name;
    if (!fs::exists(dir / "study.json")) {
      std::string out;
      const int status = run(HELIWAKE_BINARY " study " + kHqCase + " " + kHqArgs + " " + extra +
                                 " --out " + dir.string(),
                             &out);
      EXPECT_EQ(status, 0) << out;
    }
    return dir;
  }
  static fs::path plain() { return study("plain", "--no-figures"); }
  static fs::path charted() {
    return study("charted", "--no-figures --hq-boundaries " + kHqCharts);
  }
};
fs::path HqStudy::root;

TEST_F(HqStudy, WithoutTheOptionNoFileMentionsTheCharts) {
  const fs::path a = plain(), b = charted();
  const std::vector<std::string> fa = list_files(a), fb = list_files(b);
  std::set<std::string> differing;
  for (const std::string& f : fa) {
    if (f == "timing.json") continue;
    ASSERT_NE(std::find(fb.begin(), fb.end(), f), fb.end()) << f;
    if (read_text(a / f) != read_text(b / f)) differing.insert(f);
    EXPECT_EQ(read_text(a / f).find("hq_"), std::string::npos) << f;
  }
  EXPECT_EQ(differing,
            (std::set<std::string>{"handling_qualities.csv", "report.md", "study.json"}));
  std::set<std::string> added;
  for (const std::string& f : fb)
    if (std::find(fa.begin(), fa.end(), f) == fa.end()) added.insert(f);
  std::set<std::string> expected;
  for (const HqTestChart& c : kHqTestCharts)
    for (const char* ext : {".gp", ".dat"}) expected.insert("figures/hq_" + c.name + ext);
  EXPECT_EQ(added, expected);
  // study.json names the file and its SHA-256.
  const nlohmann::json j = nlohmann::json::parse(read_text(b / "study.json"));
  EXPECT_EQ(j.at("hq_boundaries").at("path"), kHqCharts);
  EXPECT_EQ(j.at("hq_boundaries").at("sha256").get<std::string>().size(), 64u);
  EXPECT_EQ(j.at("hq_boundaries").at("charts").size(), kHqTestCharts.size());
}

TEST_F(HqStudy, LevelColumnAgreesWithAnIndependentClassification) {
  const CsvTable p = parse_csv(read_text(plain() / "handling_qualities.csv"), "plain");
  const CsvTable c = parse_csv(read_text(charted() / "handling_qualities.csv"), "charted");
  const CsvTable e = parse_csv(read_text(charted() / "eigenvalues.csv"), "eigenvalues");
  ASSERT_EQ(c.header.size(), p.header.size() + 7);
  EXPECT_TRUE(std::equal(p.header.begin(), p.header.end(), c.header.begin()));
  const std::size_t criterion = c.column("criterion"), mode = c.column("mode"),
                    task_class = c.column("task_class"), chart = c.column("chart"),
                    level = c.column("level"), damping = c.column("damping"),
                    wn = c.column("wn_rad_s"), bw = c.column("omega_bw_rad_s"),
                    tau = c.column("phase_delay_s"), axis = c.column("axis");
  const std::vector<std::string> classes{"synthetic_tracking", "synthetic_other"};
  // Bandwidth rows: the plain file's rows, each once per task class, in order.
  std::vector<std::vector<std::string>> bandwidth_rows;
  std::set<std::string> levels_seen;
  std::size_t mid_term = 0;
  for (std::size_t r = 0; r < c.rows.size(); ++r) {
    const auto& row = c.rows[r];
    EXPECT_EQ(row[task_class], classes[r % 2]) << r;
    const double speed = parse_number(row[0]);
    std::pair<std::string, std::string> want;
    if (row[criterion] == "bandwidth") {
      if (r % 2 == 0)
        bandwidth_rows.emplace_back(row.begin(), row.begin() + std::ptrdiff_t(p.header.size()));
      EXPECT_EQ(row[mode], "");
      want = hq_classify("bandwidth", row[axis], row[task_class], speed, parse_number(row[bw]),
                         parse_number(row[tau]));
    } else {
      ASSERT_EQ(row[criterion], "mid_term");
      ++mid_term;
      // The mode is an oscillatory 8-state mode of eigenvalues.csv at this speed.
      bool found = false;
      for (const auto& er : e.rows)
        found = found ||
                (er[0] == row[0] && er[1] == row[1] && er[2] == "reduced" && er[4] == row[mode] &&
                 parse_number(er[6]) > 0 && er[e.column("damping")] == row[damping] &&
                 er[e.column("wn_rad_s")] == row[wn]);
      EXPECT_TRUE(found) << "row " << r << ": " << row[mode] << " " << row[damping];
      want = hq_classify("mid_term", row[mode], row[task_class], speed, parse_number(row[damping]),
                         parse_number(row[wn]));
    }
    EXPECT_EQ(row[chart], want.first) << "row " << r;
    EXPECT_EQ(row[level], want.second) << "row " << r;
    levels_seen.insert(row[level]);
  }
  EXPECT_EQ(bandwidth_rows, p.rows);
  // report.md counts each chart's points per Level as the CSV has them.
  const std::string report = read_text(charted() / "report.md");
  EXPECT_NE(report.find("## Handling-qualities Levels on your charts"), std::string::npos);
  for (const HqTestChart& t : kHqTestCharts) {
    int n[4] = {0, 0, 0, 0};
    for (const auto& row : c.rows)
      if (row[chart] == t.name) ++n[row[level].empty() ? 0 : std::stoi(row[level])];
    const std::size_t at = report.find("| " + t.name + " | ");
    ASSERT_NE(at, std::string::npos) << t.name;
    const std::string line = report.substr(at, report.find('\n', at) - at);
    EXPECT_TRUE(line.ends_with(" | " + std::to_string(n[1]) + " | " + std::to_string(n[2]) + " | " +
                               std::to_string(n[3]) + " | " + std::to_string(n[0]) + " |"))
        << line;
  }
  // Hover: two coupled oscillations; 40 kt: phugoid and Dutch roll (each once per class).
  EXPECT_EQ(mid_term, 8u);
  // The synthetic boxes put the points in every Level and outside every chart.
  EXPECT_EQ(levels_seen, (std::set<std::string>{"", "1", "2", "3"}));
}

TEST_F(HqStudy, WorkersAndShardMergeGiveTheSameBytes) {
  const fs::path one = charted();
  const fs::path two = study("jobs2", "--no-figures --jobs 2 --hq-boundaries " + kHqCharts);
  EXPECT_EQ(folder_differences(one, two), "");
  std::string out;
  ASSERT_EQ(run(HELIWAKE_BINARY " study " + kHqCase + " " + kHqArgs + " --shard 1/1 --out " +
                    (root / "shard").string(),
                &out),
            0)
      << out;
  const fs::path merged = root / "merged";
  ASSERT_EQ(
      run(HELIWAKE_BINARY " merge " + (root / "shard").string() +
              " --quiet --no-figures --hq-boundaries " + kHqCharts + " --out " + merged.string(),
          &out),
      0)
      << out;
  EXPECT_EQ(folder_differences(one, merged), "");
  // A shard does not take the charts (the merge does).
  EXPECT_EQ(
      run(HELIWAKE_BINARY " study " + kHqCase + " " + kHqArgs + " --shard 1/2 --hq-boundaries " +
              kHqCharts + " --out " + (root / "bad_shard").string(),
          &out),
      2)
      << out;
}

TEST_F(HqStudy, BadBoundariesFileIsExitTwoAndWritesNothing) {
  const fs::path existing = root / "existing";
  fs::create_directories(root);
  fs::copy(plain(), existing, fs::copy_options::recursive);
  nlohmann::json bad = nlohmann::json::parse(read_text(kHqCharts));
  bad["charts"][2]["polygons"][0]["vertices"][1] = {12, 0.2};  // a bow tie
  bad["charts"][2]["polygons"][0]["vertices"][2] = {12, 0};
  const fs::path file = root / "bad_charts.json";
  std::ofstream(file) << bad.dump(1);
  for (const fs::path& out_dir : {existing, root / "never_created"}) {
    std::string out;
    EXPECT_EQ(run(HELIWAKE_BINARY " study " + kHqCase + " " + kHqArgs + " --hq-boundaries " +
                      file.string() + " --out " + out_dir.string(),
                  &out),
              2)
        << out;
    EXPECT_NE(out.find(file.string() + ": charts[2].polygons[0].vertices: the polygon must be "
                                       "simple"),
              std::string::npos)
        << out;
  }
  EXPECT_EQ(folder_differences(plain(), existing), "");
  EXPECT_EQ(read_text(plain() / "timing.json"), read_text(existing / "timing.json"));
  EXPECT_FALSE(fs::exists(root / "never_created"));
  std::string out;
  EXPECT_EQ(
      run(HELIWAKE_BINARY " study " + kHqCase + " " + kHqArgs + " --hq-boundaries " +
              (root / "nonexistent.json").string() + " --out " + (root / "never_created").string(),
          &out),
      2)
      << out;
  EXPECT_NE(out.find("nonexistent.json: cannot read file"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(root / "never_created"));
}

TEST_F(HqStudy, FiguresDrawTheMeasuredPointsOverTheBoundaries) {
  const fs::path dir = charted();
  // The Level 1 L of synthetic_pitch_low_speed, then its Level 2 box, then the 0 kt point.
  const std::string data = read_text(dir / "figures/hq_synthetic_pitch_low_speed.dat");
  EXPECT_NE(data.find("# index 0: polygon 0, Level 1 (x y)\n3,0\n10,0\n10,0.1\n5,0.1\n5,0.3\n"
                      "3,0.3\n3,0\n"),
            std::string::npos)
      << data;
  const CsvTable c = parse_csv(read_text(dir / "handling_qualities.csv"), "charted");
  const auto& first = c.rows.at(0);  // 0 kt off pitch, synthetic_tracking
  ASSERT_EQ(first[c.column("chart")], "synthetic_pitch_low_speed");
  EXPECT_NE(data.find("off measured points (x y speed_kt)\n" + first[c.column("omega_bw_rad_s")] +
                      "," + first[c.column("phase_delay_s")] + ",0\n"),
            std::string::npos)
      << data;
  const std::string script = read_text(dir / "figures/hq_synthetic_pitch_low_speed.gp");
  EXPECT_NE(script.find("boundaries: SYNTHETIC"), std::string::npos);
  if (run("command -v gnuplot") != 0) GTEST_SKIP() << "gnuplot is not installed";
  std::string out;
  EXPECT_EQ(run("cd " + (dir / "figures").string() +
                    " && gnuplot -e \"outfile='/dev/null'\" hq_synthetic_pitch_low_speed.gp",
                &out),
            0)
      << out;
  EXPECT_EQ(out, "");
}

}  // namespace
