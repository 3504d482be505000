// Bad-input battery through the executable: every case runs `heliwake ...` once (no shell) and
// asserts exit status 2, the exact text on stderr (naming the file or option, the field and the
// rule), nothing on stdout, no hang, and that nothing was left behind: the output folder is not
// created and no file (complete or *.partial) appears in the test's folder.
//
// The loader batteries (tests/model/case_loader_test.cpp, point_loader_test.cpp) check the
// loaders' messages in-process; this one checks what a user sees: CLI arguments (sweeps, counts,
// shards, jobs, conflicting and unknown options), files that cannot be read, output folders that
// cannot be written, absurd counts in case files that must be refused before any allocation,
// point files and `compare` on missing or malformed folders. docs/reliability.md lists them.

#include <gtest/gtest.h>

#include <functional>
#include <map>
#include <regex>

#include "cli_support.hpp"

namespace {

using namespace heliwake::reliability;
using nlohmann::json;

/// One bad input. In `args` and `err`, {case}, {point}, {dir} (the test's folder) and {out} (an
/// output folder inside it that must not appear) are replaced.
struct Case {
  std::string name;
  std::vector<std::string> args;
  std::string err;  ///< exact stderr
  int code = 2;
  std::function<void(const fs::path& dir)> setup = {};
};

const char* const kHelp = "Run with --help for more information.\n";

json read_json(const std::string& path) { return json::parse(slurp(path)); }

void write_text(const fs::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
}

/// Setup writing {dir}/case.json: the Bo105 case with one edit.
std::function<void(const fs::path&)> edited_case(std::function<void(json&)> edit) {
  return [edit](const fs::path& dir) {
    json j = read_json(kCase);
    edit(j);
    write_text(dir / "case.json", j.dump(2));
  };
}
/// Setup writing {dir}/point.json: the hover point with one edit.
std::function<void(const fs::path&)> edited_point(std::function<void(json&)> edit) {
  return [edit](const fs::path& dir) {
    json j = read_json(kPoint);
    edit(j);
    write_text(dir / "point.json", j.dump(2));
  };
}
/// Setup writing {dir}/<name> with `text`.
std::function<void(const fs::path&)> file(const std::string& name, const std::string& text) {
  return [name, text](const fs::path& dir) {
    fs::create_directories((dir / name).parent_path());
    write_text(dir / name, text);
  };
}
/// Setup: a folder {dir}/<name> holding a copy of the golden study with one file replaced.
std::function<void(const fs::path&)> study_copy(const std::string& name,
                                                const std::string& replaced,
                                                const std::string& text) {
  return [=](const fs::path& dir) {
    fs::copy(kSource + "/tests/golden/bo105_small", dir / name, fs::copy_options::recursive);
    if (!replaced.empty()) write_text(dir / name / replaced, text);
  };
}

std::vector<std::string> study(std::vector<std::string> extra) {
  std::vector<std::string> a{"study", "{case}", "--quiet", "--no-figures", "--out", "{out}"};
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}
std::vector<std::string> trim(std::vector<std::string> extra) {
  std::vector<std::string> a{"trim", "{case}", "--out", "{out}"};
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}
std::vector<std::string> check(const std::string& path = "{dir}/case.json") {
  return {"check", path};
}

std::vector<Case> cases() {
  std::vector<Case> c;
  // ---- speed sweeps (--speeds of trim and study) -------------------------------------------
  c.push_back({"SpeedsEmpty", trim({"--speeds", ""}), "error: --speeds: no speeds given\n"});
  c.push_back({"SpeedsReversedRange", trim({"--speeds", "60:0:10"}),
               "error: --speeds: range 60:0:10 is reversed (A:B:STEP needs A <= B)\n"});
  c.push_back({"SpeedsStepZero", trim({"--speeds", "0:100:0"}),
               "error: --speeds: step must be > 0 (got 0)\n"});
  c.push_back({"SpeedsStepNegative", trim({"--speeds", "0:100:-10"}),
               "error: --speeds: step must be > 0 (got -10)\n"});
  c.push_back({"SpeedsTenThousandPoints", trim({"--speeds", "0:400:0.04"}),
               "error: --speeds: 0:400:0.04 gives 10001 points (at most 1000)\n"});
  c.push_back({"SpeedsTinyStepRefusedBeforeAllocation", trim({"--speeds", "0:400:1e-300"}),
               "error: --speeds: 0:400:1e-300 gives 4e+302 points (at most 1000)\n"});
  c.push_back({"SpeedsTenThousandListed",
               trim({"--speeds",
                     [] {
                       std::string s;
                       for (int i = 0; i < 10000; ++i)
                         s += (i ? "," : "") + std::to_string(i * 0.04);
                       return s;
                     }()}),
               "error: --speeds: 10000 speeds listed (at most 1000)\n"});
  c.push_back({"SpeedsRangeWithoutStep", trim({"--speeds", "0:100"}),
               "error: --speeds: '0:100' is not A:B:STEP (three numbers)\n"});
  c.push_back({"SpeedsRangeWithFourFields", trim({"--speeds", "0:100:10:5"}),
               "error: --speeds: '0:100:10:5' is not A:B:STEP (three numbers)\n"});
  c.push_back({"SpeedsEmptyListEntry", trim({"--speeds", "0,,20"}),
               "error: --speeds: entry 2 of '0,,20' is empty\n"});
  c.push_back({"SpeedsTrailingComma", trim({"--speeds", "0,20,"}),
               "error: --speeds: entry 3 of '0,20,' is empty\n"});
  c.push_back({"SpeedsDecreasing", trim({"--speeds", "20,10"}),
               "error: --speeds: speeds must be increasing (10 after 20)\n"});
  c.push_back({"SpeedsDuplicate", trim({"--speeds", "20,20"}),
               "error: --speeds: speeds must be increasing (20 after 20)\n"});
  c.push_back({"SpeedsNotANumber", trim({"--speeds", "0,abc"}),
               "error: --speeds: 'abc' is not a number\n"});
  c.push_back(
      {"SpeedsNaN", trim({"--speeds", "0,nan"}), "error: --speeds: 'nan' is not a number\n"});
  c.push_back(
      {"SpeedsInfinite", trim({"--speeds", "0,inf"}), "error: --speeds: 'inf' is not a number\n"});
  c.push_back({"Speeds1e308", trim({"--speeds", "1e308"}),
               "error: --speeds: 1e308 kt is outside [0, 400]\n"});
  c.push_back({"SpeedsNegative", trim({"--speeds", "-10,0"}),
               "error: --speeds: -10 kt is outside [0, 400]\n"});
  c.push_back({"StudySpeedsStepZero", study({"--speeds", "0:100:0"}),
               "error: --speeds: step must be > 0 (got 0)\n"});
  c.push_back({"StudySpeedsEmpty", study({"--speeds", ""}), "error: --speeds: no speeds given\n"});
  c.push_back({"StudySpeedsTenThousandPoints", study({"--speeds", "0:400:0.04"}),
               "error: --speeds: 0:400:0.04 gives 10001 points (at most 1000)\n"});
  // ---- wake activations and configurations -------------------------------------------------
  c.push_back({"WakeUnknownTarget", trim({"--wake", "ht,xx"}),
               "error: --wake: 'xx' is not one of off, all, ht, vf, tr, tb, cw\n"});
  c.push_back({"WakeEmpty", trim({"--wake", ""}),
               "error: --wake: no wake target given (off, all or a list of ht, vf, tr, tb, cw)\n"});
  c.push_back(
      {"WakeTargetTwice", trim({"--wake", "ht,ht"}), "error: --wake: 'ht' is given twice\n"});
  c.push_back({"ConfigsUnknownName", study({"--configs", "off,xx"}),
               "error: --configs: 'xx' is not one of off, ht, vf, tr, tb, cw, all\n"});
  c.push_back(
      {"ConfigsEmpty", study({"--configs", ""}), "error: --configs: no configuration given\n"});
  c.push_back({"ConfigsTwice", study({"--configs", "off,ht,off"}),
               "error: --configs: 'off' is given twice\n"});
  // ---- shards, jobs, counts ----------------------------------------------------------------
  c.push_back({"ShardBeyondCount", study({"--shard", "4/3"}),
               "error: --shard: K/N needs 1 <= K <= N (got 4/3)\n"});
  c.push_back({"ShardZero", study({"--shard", "0/3"}),
               "error: --shard: K/N needs 1 <= K <= N (got 0/3)\n"});
  c.push_back({"ShardOfZero", study({"--shard", "1/0"}),
               "error: --shard: K/N needs 1 <= K <= N (got 1/0)\n"});
  c.push_back({"ShardNotKOverN", study({"--shard", "abc"}),
               "error: --shard: 'abc' is not K/N (e.g. 2/3)\n"});
  c.push_back({"CompareInterferenceWithInterference",
               study({"--compare-interference", "--interference", "helisim"}),
               std::string("--interference excludes --compare-interference\n") + kHelp});
  c.push_back({"CompareInterferenceWithShard", study({"--compare-interference", "--shard", "1/2"}),
               std::string("--shard excludes --compare-interference\n") + kHelp});
  c.push_back({"ShardTrailingJunk", study({"--shard", "1/3x"}),
               "error: --shard: '1/3x' is not K/N (e.g. 2/3)\n"});
  c.push_back({"ShardOverflow", study({"--shard", "99999999999/3"}),
               "error: --shard: '99999999999/3' is not K/N (e.g. 2/3)\n"});
  c.push_back({"JobsZero", study({"--jobs", "0"}),
               std::string("--jobs: 0: must be an integer in [1, 256]\n") + kHelp});
  c.push_back({"JobsNegative", study({"--jobs", "-1"}),
               std::string("--jobs: -1: must be an integer in [1, 256]\n") + kHelp});
  c.push_back({"Jobs1e308", study({"--jobs", "1e308"}),
               std::string("--jobs: 1e308: must be an integer in [1, 256]\n") + kHelp});
  c.push_back({"JobsNotANumber", study({"--jobs", "two"}),
               std::string("--jobs: two: must be an integer in [1, 256]\n") + kHelp});
  c.push_back({"JobsFraction", study({"--jobs", "1.5"}),
               std::string("--jobs: 1.5: must be an integer in [1, 256]\n") + kHelp});
  c.push_back(
      {"JobsOverflow", study({"--jobs", "99999999999999999999"}),
       std::string("--jobs: 99999999999999999999: must be an integer in [1, 256]\n") + kHelp});
  c.push_back({"BodePoints1e308", study({"--bode-points", "1e308"}),
               std::string("--bode-points: 1e308: must be an integer in [2, 10000]\n") + kHelp});
  c.push_back({"BodePointsOne", study({"--bode-points", "1"}),
               std::string("--bode-points: 1: must be an integer in [2, 10000]\n") + kHelp});
  c.push_back({"LoadRepeats1e308",
               {"load", "{case}", "--repeats", "1e308", "--out", "{out}"},
               std::string("--repeats: 1e308: must be an integer in [1, 1000]\n") + kHelp});
  c.push_back({"LoadRepeatsHuge",
               {"load", "{case}", "--repeats", "2000000000", "--out", "{out}"},
               std::string("--repeats: 2000000000: must be an integer in [1, 1000]\n") + kHelp});
  c.push_back({"LoadRepeatsZero",
               {"load", "{case}", "--repeats", "0", "--out", "{out}"},
               std::string("--repeats: 0: must be an integer in [1, 1000]\n") + kHelp});
  c.push_back({"LoadSimTime1e308",
               {"load", "{case}", "--sim-time", "1e308", "--out", "{out}"},
               "error: --sim-time must be in (0, 3600] s\n"});
  c.push_back({"LoadSimTimeNaN",
               {"load", "{case}", "--sim-time", "nan", "--out", "{out}"},
               "error: --sim-time must be in (0, 3600] s\n"});
  const std::vector<std::string> sim{"simulate", "{case}", "--speed", "40",
                                     "--input",  "lon",    "--out",   "{out}/sim.csv"};
  auto simulate = [&](std::vector<std::string> extra) {
    std::vector<std::string> a = sim;
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  };
  c.push_back({"SimulateDuration1e308", simulate({"--doublet", "1,0.5", "--duration", "1e308"}),
               "error: --duration: 1e+308 s must be in (0, 3600]\n"});
  c.push_back({"SimulateDurationZero", simulate({"--doublet", "1,0.5", "--duration", "0"}),
               "error: --duration: 0 s must be in (0, 3600]\n"});
  c.push_back({"SimulateStepZero", simulate({"--doublet", "1,0.5", "--duration", "5", "--dt", "0"}),
               "error: --dt: 0 s must be in [1e-4, 1] and give at most 1000000 samples\n"});
  c.push_back({"SimulateTooManySamples",
               simulate({"--doublet", "1,0.5", "--duration", "3600", "--dt", "0.0001"}),
               "error: --dt: 1e-04 s must be in [1e-4, 1] and give at most 1000000 samples\n"});
  c.push_back(
      {"SimulateDoubletWithoutWidth", simulate({"--doublet", "1", "--duration", "5"}),
       "error: --doublet: '1' must be AMP_DEG,WIDTH_S with |AMP_DEG| <= 20 and WIDTH_S > 0\n"});
  c.push_back({"SimulateUnknownInput",
               {"simulate", "{case}", "--speed", "40", "--input", "yaw", "--doublet", "1,0.5",
                "--duration", "5", "--out", "{out}/sim.csv"},
               std::string("--input: yaw not in {col,lat,lon,ped}\n") + kHelp});
  // ---- single-point commands ---------------------------------------------------------------
  c.push_back({"LinearizeSpeedAboveRange",
               {"linearize", "{case}", "--speed", "500", "--out", "{out}/l.json"},
               "error: --speed: 500 kt is outside [0, 400]\n"});
  c.push_back({"LinearizeSpeedNaN",
               {"linearize", "{case}", "--speed", "nan", "--out", "{out}/l.json"},
               "error: --speed: nan kt is outside [0, 400]\n"});
  c.push_back({"LinearizeAutoWithAmplitudes",
               {"linearize", "{case}", "--speed", "40", "--method", "auto", "--amplitudes",
                "{dir}/amp.json", "--out", "{out}/l.json"},
               "error: --amplitudes cannot be combined with --method auto (auto derives them)\n"});
  c.push_back(
      {"LinearizeUnknownMethod",
       {"linearize", "{case}", "--speed", "40", "--method", "spline", "--out", "{out}/l.json"},
       std::string("--method: spline not in {region,central,auto}\n") + kHelp});
  c.push_back({"AnalyseNegativeSpeed",
               {"analyse", "{case}", "--speed", "-1"},
               "error: --speed: -1 kt is outside [0, 400]\n"});
  // With --point, --speed selects a trim.json point; a point file holds one and takes none.
  c.push_back({"WakePointFileAndSpeed",
               {"wake", "{case}", "--point", "{point}", "--speed", "40", "--out", "{out}"},
               "error: {point}: (root): --speed 40: a point file holds one point; give no "
               "selector\n"});
  c.push_back({"WakeIndexWithoutPoint",
               {"wake", "{case}", "--speed", "40", "--index", "1", "--out", "{out}"},
               std::string("--index, --sideslip-deg: select a point of --point\n") + kHelp});
  // ---- flight conditions beyond level flight ------------------------------------------------
  c.push_back({"StudySideslipBeyond45", study({"--sideslip-deg", "50"}),
               "error: --sideslip-deg: 50 deg must be in [-45, 45]\n"});
  c.push_back({"StudyTurnRateNotFinite", study({"--turn-rate-deg-s", "inf"}),
               "error: --turn-rate-deg-s: inf deg/s must be in [-20, 20]\n"});
  c.push_back({"StudyClimbBeyond30", study({"--climb-deg", "-31"}),
               "error: --climb-deg: -31 deg must be in [-30, 30]\n"});
  c.push_back(
      {"LinearizeSideslipBeyond45",
       {"linearize", "{case}", "--speed", "40", "--sideslip-deg", "-46", "--out", "{dir}/l.json"},
       "error: --sideslip-deg: -46 deg must be in [-45, 45]\n"});
  c.push_back({"TrimSideslipSweepReversed", trim({"--sideslip-deg", "10:-10:5"}),
               "error: --sideslip-deg: range 10:-10:5 is reversed (A:B:STEP needs A <= B)\n"});
  c.push_back({"TrimSideslipSweepBeyondTheRange", trim({"--sideslip-deg", "-60:0:10"}),
               "error: --sideslip-deg: -60 deg is outside [-45, 45]\n"});
  c.push_back({"TrimSpeedsTimesSideslipsTooMany",
               trim({"--speeds", "0:99:1", "--sideslip-deg", "-10:10:1"}),
               "error: --speeds x --sideslip-deg: 100 x 21 points (at most 1000)\n"});
  c.push_back({"TrimTurnRateBeyond20", trim({"--turn-rate-deg-s", "25"}),
               "error: --turn-rate-deg-s: 25 deg/s must be in [-20, 20]\n"});
  c.push_back({"WakeSpeedBeyondTheRange",
               {"wake", "{case}", "--speed", "500", "--out", "{out}"},
               std::string("--speed: 500: must be a number in [0, 400]\n") + kHelp});
  c.push_back({"WakeNeitherPointNorSpeed",
               {"wake", "{case}", "--out", "{out}"},
               std::string("--point or --speed is required\n") + kHelp});
  c.push_back({"UnknownOption", study({"--bogus"}),
               std::string("The following argument was not expected: --bogus\n") + kHelp});
  c.push_back(
      {"UnknownCommand",
       {"frobnicate"},
       "error: 'frobnicate' is not a heliwake command (one of linearize, analyse, simulate, study, "
       "compare, merge, load, check, eval, wake, trim)\n"});
  c.push_back(
      {"StudyWithoutCase", {"study", "--out", "{out}"}, std::string("case is required\n") + kHelp});
  // ---- files that cannot be read -----------------------------------------------------------
  c.push_back({"CaseMissing", check("{dir}/missing.json"),
               "error: {dir}/missing.json: cannot read file\n"});
  c.push_back(
      {"CaseIsADirectory", check("{dir}"), "error: {dir}: cannot read file (a directory)\n"});
  c.push_back({"CaseDanglingSymlink", check("{dir}/link.json"),
               "error: {dir}/link.json: cannot read file\n", 2,
               [](const fs::path& d) { fs::create_symlink(d / "nowhere.json", d / "link.json"); }});
  c.push_back({"CaseUnderARegularFile", check("{dir}/plain.txt/case.json"),
               "error: {dir}/plain.txt/case.json: cannot read file\n", 2, file("plain.txt", "x")});
  c.push_back({"CaseEmptyFile", check(),
               "error: {dir}/case.json: invalid JSON: [json.exception.parse_error.101] parse error "
               "at line 1, "
               "column 1: syntax error while parsing value - unexpected end of input; expected "
               "'[', '{', or a "
               "literal\n",
               2, file("case.json", "")});
  c.push_back({"CaseBinaryGarbage", check(),
               "error: {dir}/case.json: invalid JSON: [json.exception.parse_error.101] parse error "
               "at line 1, "
               "column 1: syntax error while parsing value - invalid literal; last read: '\x7F'\n",
               2,
               file("case.json", std::string("\x7f"
                                             "ELF\x02\x01\x01",
                                             7))});
  c.push_back({"CaseTruncated", check(),
               "error: {dir}/case.json: invalid JSON: [json.exception.parse_error.101] parse error "
               "at line 185, "
               "column 10: syntax error while parsing object key - invalid string: missing closing "
               "quote; last read: '\"refe'; expected string literal\n",
               2, [](const fs::path& d) {
                 const std::string text = slurp(kCase);
                 write_text(d / "case.json", text.substr(0, text.size() / 2));
               }});
  c.push_back({"StudyOnMissingCase", study({}), "", 2});  // case replaced below
  c.back().args[1] = "{dir}/missing.json";
  c.back().err = "error: {dir}/missing.json: cannot read file\n";
  c.push_back({"StudyOnInvalidCase",
               {"study", "{dir}/case.json", "--quiet", "--out", "{out}"},
               "error: {dir}/case.json: mass.mass_kg = -1: must be > 0\n",
               2,
               edited_case([](json& j) { j["mass"]["mass_kg"] = -1; })});
  c.push_back({"TrimOnInvalidCase",
               {"trim", "{dir}/case.json", "--out", "{out}"},
               "error: {dir}/case.json: main_rotor.radius_m = 0: must be > 0\n",
               2,
               edited_case([](json& j) { j["main_rotor"]["radius_m"] = 0; })});
  // ---- --hq-boundaries (docs/handling_qualities.md): checked before the folder is made ------
  c.push_back({"HqBoundariesMissingFile", study({"--hq-boundaries", "{dir}/nope.json"}),
               "error: {dir}/nope.json: cannot read file\n"});
  c.push_back({"HqBoundariesPolygonNotClosed", study({"--hq-boundaries", "{dir}/hq.json"}),
               "error: {dir}/hq.json: charts[0].polygons[0].vertices[3] = [0,1]: the polygon "
               "must be closed: the last vertex must repeat the first\n",
               2, [](const fs::path& d) {
                 json j = read_json(kSource + "/tests/reports/hq_boundaries_synthetic.json");
                 j["charts"] = json::array({j["charts"][6]});
                 j["charts"][0]["polygons"][0]["vertices"] =
                     json::parse("[[0,0],[10,0],[10,1],[0,1]]");
                 write_text(d / "hq.json", j.dump(2));
               }});
  c.push_back({"HqBoundariesWithShard",
               study({"--hq-boundaries", "{dir}/hq.json", "--shard", "1/2"}),
               std::string("--shard excludes --hq-boundaries\n") + kHelp});
  // ---- output folders that cannot be written -----------------------------------------------
  c.push_back({"StudyOutIsAFile",
               {"study", "{case}", "--quiet", "--no-figures", "--out", "{dir}/plain.txt"},
               "error: {dir}/plain.txt: cannot create (Not a directory)\n",
               2,
               file("plain.txt", "x")});
  c.push_back({"StudyOutUnderAFile",
               {"study", "{case}", "--quiet", "--no-figures", "--out", "{dir}/plain.txt/out"},
               "error: {dir}/plain.txt/out: cannot create (Not a directory)\n",
               2,
               file("plain.txt", "x")});
  c.push_back({"TrimOutUnderAFile",
               {"trim", "{case}", "--speeds", "0", "--out", "{dir}/plain.txt/out"},
               "error: {dir}/plain.txt/out: cannot create the output folder (Not a directory)\n",
               2,
               file("plain.txt", "x")});
  c.push_back({"WakeOutUnderAFile",
               {"wake", "{case}", "--point", "{point}", "--out", "{dir}/plain.txt/out"},
               "error: {dir}/plain.txt/out: cannot create the output folder (Not a directory)\n",
               2,
               file("plain.txt", "x")});
  c.push_back({"LinearizeOutInMissingFolder",
               {"linearize", "{case}", "--speed", "0", "--out", "{out}/l.json"},
               "error: --out: {out} does not exist (create the folder first)\n"});
  c.push_back({"AnalyseOutInMissingFolder",
               {"analyse", "{case}", "--speed", "0", "--out", "{out}/a.json"},
               "error: --out: {out} does not exist (create the folder first)\n"});
  c.push_back({"SimulateOutInMissingFolder", simulate({"--doublet", "1,0.5", "--duration", "2"}),
               "error: --out: {out} does not exist (create the folder first)\n"});
  // ---- case files: absurd counts refused before any allocation, degenerate meshes ----------
  c.push_back(
      {"MeshDivisions1e308", check(),
       "error: {dir}/case.json: wake.surfaces.horizontal_tail.divisions[0] = 1e+308: must be <= "
       "10000\n"
       "{dir}/case.json: wake.surfaces.horizontal_tail.divisions[1] = 1e+308: must be <= 10000\n",
       2, edited_case([](json& j) {
         j["wake"]["surfaces"]["horizontal_tail"]["divisions"] = {1e308, 1e308};
       })});
  c.push_back({"MeshDivisionsProductTooLarge", check(),
               "error: {dir}/case.json: wake.surfaces.horizontal_tail.outline_m: divisions = "
               "[10000, 10000]: "
               "must be >= 1 and give at most 200000 triangles\n",
               2, edited_case([](json& j) {
                 j["wake"]["surfaces"]["horizontal_tail"]["divisions"] = {10000, 10000};
               })});
  c.push_back(
      {"QuadraturePoints1e308", check(),
       "error: {dir}/case.json: main_rotor.quadrature.radial_points = 1e+308: must be an integer\n",
       2, edited_case([](json& j) { j["main_rotor"]["quadrature"]["radial_points"] = 1e308; })});
  c.push_back({"QuadratureAzimuthHuge", check(),
               "error: {dir}/case.json: main_rotor.quadrature.azimuth_points = 100000000: must be "
               "an integer in [8, 720]\n",
               2, edited_case([](json& j) {
                 j["main_rotor"]["quadrature"]["azimuth_points"] = 100000000;
               })});
  c.push_back({"DiscChords1e308", check(),
               "error: {dir}/case.json: wake.tail_rotor_disc.chords = 1e+308: must be an integer\n",
               2, edited_case([](json& j) { j["wake"]["tail_rotor_disc"]["chords"] = 1e308; })});
  c.push_back({"DiscStrips1e308", check(),
               "error: {dir}/case.json: wake.tail_rotor_disc.strips = 1e+308: must be an integer\n",
               2, edited_case([](json& j) {
                 j["wake"]["tail_rotor_disc"] = json{{"strips", 1e308}};
               })});
  c.push_back({"DiscChordsAndStrips", check(),
               "error: {dir}/case.json: wake.tail_rotor_disc: give one of chords, strips, or "
               "segments and rings "
               "(they are alternatives)\n",
               2, edited_case([](json& j) { j["wake"]["tail_rotor_disc"]["strips"] = 128; })});
  c.push_back({"WakeSteps1e308", check(),
               "error: {dir}/case.json: wake.steps = 1e+308: must be an integer\n", 2,
               edited_case([](json& j) { j["wake"]["steps"] = 1e308; })});
  c.push_back(
      {"MeshEdgeTooFineForAHugeOutline", check(),
       "error: {dir}/case.json: wake.surfaces.cowlings.outline_m: density: max_edge = 0.15 m gives "
       "7.11111e+14 triangles: more than the cap of 200000\n",
       2, edited_case([](json& j) {
         auto& s = j["wake"]["surfaces"]["cowlings"];
         s.erase("divisions");
         s["outline_m"] = {
             {1e6, -1e6, -1.1}, {1e6, 1e6, -1.1}, {-1e6, 1e6, -1.1}, {-1e6, -1e6, -1.1}};
       })});
  c.push_back(
      {"MeshZeroArea", check(),
       "error: {dir}/case.json: wake.surfaces.cowlings.outline_m: outline vertices 0 and 1 "
       "coincide\n"
       "{dir}/case.json: wake.surfaces.cowlings.outline_m: outline vertices 1 and 2 coincide\n"
       "{dir}/case.json: wake.surfaces.cowlings.outline_m: outline vertices 2 and 0 coincide\n",
       2, edited_case([](json& j) {
         auto& s = j["wake"]["surfaces"]["cowlings"];
         s.erase("divisions");
         s["outline_m"] = {{0, 0, -1}, {0, 0, -1}, {0, 0, -1}};
       })});
  c.push_back({"MeshCollinear", check(),
               "error: {dir}/case.json: wake.surfaces.cowlings.outline_m: outline is collinear: "
               "all vertices lie "
               "on one line (no area)\n",
               2, edited_case([](json& j) {
                 auto& s = j["wake"]["surfaces"]["cowlings"];
                 s.erase("divisions");
                 s["outline_m"] = {{0, 0, -1}, {1, 0, -1}, {2, 0, -1}};
               })});
  c.push_back(
      {"MeshEmptyOutline", check(),
       "error: {dir}/case.json: wake.surfaces.cowlings.outline_m = []: must be an array of 3 to 64 "
       "points "
       "[x, y, z]\n"
       "{dir}/case.json: wake.surfaces.cowlings.divisions: needs an outline of exactly 4 points (a "
       "quadrilateral)\n",
       2, edited_case([](json& j) {
         j["wake"]["surfaces"]["cowlings"]["outline_m"] = json::array();
       })});
  c.push_back({"MeshNonFiniteVertex", check(),
               "error: {dir}/case.json: invalid JSON: [json.exception.out_of_range.406] number "
               "overflow parsing "
               "'1e999'\n",
               2, [](const fs::path& d) {
                 json j = read_json(kCase);
                 j["wake"]["surfaces"]["cowlings"]["outline_m"][0][0] = 12345.678;
                 std::string text = j.dump(2);
                 text.replace(text.find("12345.678"), 9, "1e999");
                 write_text(d / "case.json", text);
               }});
  // ---- point files -------------------------------------------------------------------------
  c.push_back({"PointMissing",
               {"eval", "{case}", "--point", "{dir}/missing.json"},
               "error: {dir}/missing.json: cannot read file\n"});
  c.push_back({"PointMalformed",
               {"eval", "{case}", "--point", "{dir}/point.json"},
               "error: {dir}/point.json: invalid JSON: [json.exception.parse_error.101] parse "
               "error at line 1, "
               "column 29: syntax error while parsing object key - unexpected '}'; expected string "
               "literal\n",
               2,
               file("point.json", "{\"state\": {\"theta_deg\": 2.2,}}")});
  c.push_back({"PointStateWithoutUnit",
               {"eval", "{case}", "--point", "{dir}/point.json"},
               "error: {dir}/point.json: state.theta: unknown key (did you mean \"theta_deg\" or "
               "\"theta_rad\"?)\n",
               2,
               edited_point([](json& j) {
                 j["state"].erase("theta_deg");
                 j["state"]["theta"] = 2.2;
               })});
  c.push_back({"PointControlMissing",
               {"eval", "{case}", "--point", "{dir}/point.json"},
               "error: {dir}/point.json: controls.theta0: missing key (give \"theta0_deg\" or "
               "\"theta0_rad\")\n",
               2,
               edited_point([](json& j) { j["controls"].erase("theta0_deg"); })});
  c.push_back({"PointAltitudeHuge",
               {"eval", "{case}", "--point", "{dir}/point.json"},
               "error: {dir}/point.json: environment.altitude_m = 1e+308: must be <= 11000\n",
               2,
               edited_point([](json& j) { j["environment"]["altitude_m"] = 1e308; })});
  c.push_back({"PointForTheWakeCommandIsValidated",
               {"wake", "{case}", "--point", "{dir}/point.json", "--out", "{out}"},
               "error: {dir}/point.json: wake.ht = 2: must be <= 1\n",
               2,
               edited_point([](json& j) {
                 j["wake"] = {{"ht", 2}};
               })});
  // ---- compare on missing or malformed folders ---------------------------------------------
  c.push_back({"CompareMissingFolder",
               {"compare", "{dir}/a", "{dir}/b"},
               "error: {dir}/a: not a folder\n"});
  c.push_back(
      {"CompareEmptyFolders",
       {"compare", "{dir}/ea", "{dir}/eb"},
       "error: {dir}/ea and {dir}/eb: neither folder holds a study file to compare (trim.csv, "
       "eigenvalues.csv, derivatives.csv, bode.csv, stability.csv, rootlocus.csv, "
       "time_response.csv)\n",
       2,
       [](const fs::path& d) {
         fs::create_directories(d / "ea");
         fs::create_directories(d / "eb");
       }});
  c.push_back({"CompareFileAsFolder",
               {"compare", "{dir}/plain.txt", "{dir}/plain.txt"},
               "error: {dir}/plain.txt: not a folder\n",
               2,
               file("plain.txt", "x")});
  c.push_back({"CompareTruncatedTrimRow",
               {"compare", "{dir}/golden", "{dir}/bad"},
               "error: {dir}/bad/trim.csv:7: 22 fields, header has 29\n",
               2,
               [](const fs::path& d) {
                 study_copy("golden", "", "")(d);
                 std::string text = slurp(kSource + "/tests/golden/bo105_small/trim.csv");
                 study_copy("bad", "trim.csv", text.substr(0, text.size() - 40))(d);
               }});
  c.push_back({"CompareTrimWithoutKeyColumn",
               {"compare", "{dir}/golden", "{dir}/bad"},
               "error: {dir}/bad/trim.csv: no column 'speed_kt'\n",
               2,
               [](const fs::path& d) {
                 study_copy("golden", "", "")(d);
                 study_copy("bad", "trim.csv", "speed,config\n0,off\n")(d);
               }});
  c.push_back({"CompareRowMissingAField",
               {"compare", "{dir}/golden", "{dir}/bad"},
               "error: {dir}/bad/trim.csv:2: 28 fields, header has 29\n",
               2,
               [](const fs::path& d) {
                 study_copy("golden", "", "")(d);
                 std::string text = slurp(kSource + "/tests/golden/bo105_small/trim.csv");
                 const auto row = text.find('\n') + 1;
                 text.replace(text.find(',', row), 1, "x,");
                 text.erase(text.find(',', text.find("x,") + 1), 1);
                 study_copy("bad", "trim.csv", text)(d);
               }});
  c.push_back({"CompareEigenvaluesMalformed",
               {"compare", "{dir}/golden", "{dir}/bad"},
               "error: {dir}/bad/eigenvalues.csv:2: 1 fields, header has 2\n",
               2,
               [](const fs::path& d) {
                 study_copy("golden", "", "")(d);
                 study_copy("bad", "eigenvalues.csv", "not,a\ncsv\n")(d);
               }});
  c.push_back({"CompareNotANumberInANumberColumn",
               {"compare", "{dir}/golden", "{dir}/bad"},
               "error: {dir}/bad/trim.csv:2: theta0_deg = 'abc' is not a number\n",
               2,
               [](const fs::path& d) {
                 study_copy("golden", "", "")(d);
                 std::string text = slurp(kSource + "/tests/golden/bo105_small/trim.csv");
                 // Field 6 (theta0_deg) of the first data row.
                 std::size_t at = text.find('\n') + 1;
                 for (int k = 0; k < 5; ++k) at = text.find(',', at) + 1;
                 text.replace(at, text.find(',', at) - at, "abc");
                 study_copy("bad", "trim.csv", text)(d);
               }});
  c.push_back({"CompareNegativeRtol",
               {"compare", "{dir}/golden", "{dir}/golden", "--rtol", "-1"},
               std::string("--rtol: -1: must be a number >= 0\n") + kHelp,
               2,
               study_copy("golden", "", "")});
  c.push_back({"CompareRtolNotANumber",
               {"compare", "{dir}/golden", "{dir}/golden", "--rtol", "tight"},
               std::string("--rtol: tight: must be a number >= 0\n") + kHelp,
               2,
               study_copy("golden", "", "")});
  c.push_back({"CompareInfiniteAtol",
               {"compare", "{dir}/golden", "{dir}/golden", "--atol", "inf"},
               std::string("--atol: inf: must be a number >= 0\n") + kHelp,
               2,
               study_copy("golden", "", "")});
  c.push_back({"MergeNotAShard",
               {"merge", "{dir}/golden", "--out", "{out}"},
               "error: {dir}/golden/shard.json: cannot read\n",
               2,
               study_copy("golden", "", "")});
  // ---- simulate --chirp (docs/frequency_sweeps.md §7) ----------------------------------------
  c.push_back({"SimulateChirpAndDoublet",
               simulate({"--doublet", "1,0.5", "--duration", "5", "--chirp", "1,10,30"}),
               std::string("--doublet excludes --chirp\n") + kHelp});
  c.push_back({"SimulateNeitherDoubletNorChirp", simulate({"--duration", "5"}),
               std::string("--doublet or --chirp is required\n") + kHelp});
  c.push_back({"SimulateChirpReversed", simulate({"--chirp", "10,1,30"}),
               "error: --chirp: F1 = 1 rad/s must be above F0 = 10 rad/s\n"});
  c.push_back({"SimulateChirpEqualFrequencies", simulate({"--chirp", "5,5,30"}),
               "error: --chirp: F1 = 5 rad/s must be above F0 = 5 rad/s\n"});
  c.push_back({"SimulateChirpZeroStart", simulate({"--chirp", "0,10,30"}),
               "error: --chirp: F0 = 0 rad/s must be > 0\n"});
  c.push_back({"SimulateChirpZeroDuration", simulate({"--chirp", "1,10,0"}),
               "error: --chirp: T = 0 s must be in (0, 3600]\n"});
  c.push_back({"SimulateChirpNegativeDuration", simulate({"--chirp", "1,10,-5"}),
               "error: --chirp: T = -5 s must be in (0, 3600]\n"});
  c.push_back({"SimulateChirpDuration1e308", simulate({"--chirp", "1,10,1e308"}),
               "error: --chirp: T = 1e+308 s must be in (0, 3600]\n"});
  c.push_back({"SimulateChirpTwoFields", simulate({"--chirp", "1,10"}),
               "error: --chirp: '1,10' must be F0,F1,T (start and end frequency in rad/s, sweep "
               "duration in s)\n"});
  c.push_back({"SimulateChirpNotANumber", simulate({"--chirp", "1,ten,30"}),
               "error: --chirp: '1,ten,30' must be F0,F1,T (start and end frequency in rad/s, "
               "sweep duration in s)\n"});
  c.push_back({"SimulateChirpAboveTenthOfSampleRate", simulate({"--chirp", "1,100,30"}),
               "error: --chirp: F1 = 100 rad/s must be <= 2 pi / (10 dt) = 62.83185307179586 rad/s "
               "(10 samples "
               "per period at --dt 0.01 s)\n"});
  c.push_back({"SimulateChirpTooShortToResolve",
               simulate({"--chirp", "1,10,0.5", "--start", "0", "--duration", "0.5"}),
               "error: --chirp: a record of 0.5 s identifies only above 50.26548245743669 rad/s "
               "(two periods in half "
               "the record), not below F1 = 10 rad/s: lengthen T or --duration\n"});
  c.push_back(
      {"SimulateChirpDurationShorterThanSweep",
       simulate({"--chirp", "1,10,30", "--duration", "10"}),
       "error: --duration: 10 s must cover the sweep (>= --start + T = 31 s) and be <= 7200\n"});
  c.push_back({"SimulateChirpAmplitudeZero", simulate({"--chirp", "1,10,30", "--amplitude", "0"}),
               "error: --amplitude: 0 deg must be non-zero with |AMP| <= 20\n"});
  c.push_back({"SimulateChirpFadeTooLong", simulate({"--chirp", "1,10,30", "--fade", "20"}),
               "error: --fade: 20 s must be in [0, T / 2 = 15]\n"});
  c.push_back({"SimulateChirpFadeNegative", simulate({"--chirp", "1,10,30", "--fade", "-1"}),
               "error: --fade: -1 s must be in [0, T / 2 = 15]\n"});
  c.push_back({"SimulateAmplitudeWithoutChirp",
               simulate({"--doublet", "1,0.5", "--duration", "5", "--amplitude", "1"}),
               std::string("--amplitude requires --chirp\n") + kHelp});
  c.push_back({"SimulateChirpBodeOutInMissingFolder",
               {"simulate", "{case}", "--speed", "40", "--input", "lon", "--out", "{dir}/sim.csv",
                "--chirp", "1,10,30", "--bode-out", "{out}/bode.csv"},
               "error: --bode-out: {out} does not exist (create the folder first)\n"});
  return c;
}

// gtest prints a parameter by name, not as bytes.
void PrintTo(const Case& k, std::ostream* os) { *os << k.name; }

class CliBattery : public ::testing::TestWithParam<Case> {};

std::string substitute(std::string s, const std::map<std::string, std::string>& vars) {
  for (const auto& [k, v] : vars) {
    for (std::size_t at = s.find(k); at != std::string::npos; at = s.find(k, at + v.size()))
      s.replace(at, k.size(), v);
  }
  return s;
}

TEST_P(CliBattery, ExitTwoExactMessageNothingLeft) {
  const Case& k = GetParam();
  const fs::path root =
      fs::temp_directory_path() / ("heliwake_battery_" + k.name + "_" + std::to_string(getpid()));
  fs::remove_all(root);
  const fs::path dir = root / "w";
  fs::create_directories(dir);
  if (k.setup) k.setup(dir);
  const std::map<std::string, std::string> vars{{"{case}", kCase},
                                                {"{point}", kPoint},
                                                {"{dir}", dir.string()},
                                                {"{out}", (dir / "out").string()}};
  std::vector<std::string> args;
  for (const auto& a : k.args) args.push_back(substitute(a, vars));
  const std::vector<std::string> before = heliwake::reports::list_files(dir);

  const RunResult r = run(args, root / "io", 60.0);
  // HELIWAKE_BATTERY_PRINT=1: show what each case printed (to review or update the table).
  if (std::getenv("HELIWAKE_BATTERY_PRINT"))
    std::printf("%s -> %d\n%s", k.name.c_str(), r.code, r.err.c_str());

  EXPECT_FALSE(r.timed_out) << "hung: killed after " << r.seconds << " s";
  EXPECT_EQ(r.code, k.code) << r.err;
  ASSERT_FALSE(k.err.empty()) << "every case pins its exact message";
  EXPECT_EQ(r.err, substitute(k.err, vars));
  EXPECT_EQ(r.out, "");
  EXPECT_LT(r.seconds, 20.0 * time_scale()) << "bad input must be refused before any work";
  EXPECT_FALSE(fs::exists(dir / "out")) << "an output folder was created";
  EXPECT_EQ(heliwake::reports::list_files(dir), before) << "files appeared or vanished";
  fs::remove_all(root);
}

INSTANTIATE_TEST_SUITE_P(Battery, CliBattery, ::testing::ValuesIn(cases()),
                         [](const ::testing::TestParamInfo<Case>& p) { return p.param.name; });

// The good side of `check`: every case shipped in cases/ passes it (exit 0, its name and the
// derived constants on stdout, nothing on stderr).
TEST(CliCheck, EveryShippedCasePasses) {
  int n = 0;
  for (const auto& entry : fs::directory_iterator(kSource + "/cases")) {
    if (entry.path().extension() != ".json") continue;
    ++n;
    SCOPED_TRACE(entry.path().string());
    const RunResult r =
        run({"check", entry.path().string()}, fs::temp_directory_path() / "heliwake_cli_check");
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(r.err, "");
    const std::string name = read_json(entry.path().string())["name"].get<std::string>();
    EXPECT_NE(r.out.find("case: " + name + " ("), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("lock_number: "), std::string::npos) << r.out;
  }
  EXPECT_GE(n, 4);  // bo105, bo105_helisim, lynx, puma
}

}  // namespace
