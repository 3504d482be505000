// The layering of reports/ (docs/architecture.md): every file of the module has a layer, and no
// file includes a reports/ header of a higher layer, so no include runs back up (e.g. the table
// builders including the report that calls them), and the include graph of the module's files
// has no cycle. Reads the sources (HELIWAKE_SOURCE_DIR); a new file must be given its layer here
// and in docs/architecture.md.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace heliwake::test::layering {

namespace fs = std::filesystem;

/// The layer of each reports/ file stem (its .hpp and .cpp alike), docs/architecture.md.
const std::map<std::string, int>& layers() {
  static const std::map<std::string, int> m{
      // 1 base: text and JSON forms, files, processes, interrupts
      {"format", 1},
      {"json_arrays", 1},
      {"names", 1},
      {"files", 1},
      {"sha256", 1},
      {"interrupt", 1},
      {"pool", 1},
      {"stderr_line", 1},
      {"version", 1},
      // 2 what a study is made of
      {"records", 2},
      {"settings", 2},
      {"linear_record", 2},
      {"point_record", 2},
      // 3 computing
      {"study", 3},
      {"load", 3},
      // 4 the records in other forms
      {"config_json", 4},
      {"hq_charts", 4},
      // 5 tables
      {"result_json", 5},
      {"writers", 5},
      {"point_documents", 5},
      // 6 figures and report
      {"figures", 6},
      {"report", 6},
      // 7 the folder
      {"folder", 7},
      // 8 runs and commands
      {"units", 8},
      {"run_timing", 8},
      {"workers", 8},
      {"shards", 8},
      {"runner", 8},
      {"compare", 8},
      {"interference_compare", 8},
  };
  return m;
}

struct Source {
  std::string file;                   ///< e.g. "writers.cpp"
  std::string stem;                   ///< "writers"
  std::vector<std::string> includes;  ///< stems of the reports/ headers it includes
};

/// The stem X of a line `#include "reports/X.hpp"` (spaces allowed around '#' and 'include'), or
/// "". No <regex>: GCC 12's -Wmaybe-uninitialized false positive inside std::regex breaks the
/// -O1 ASan build (as noted in writers_test.cpp).
std::string included_stem(const std::string& line) {
  std::size_t i = line.find_first_not_of(" \t");
  if (i == std::string::npos || line[i] != '#') return "";
  i = line.find_first_not_of(" \t", i + 1);
  if (i == std::string::npos || line.compare(i, 7, "include") != 0) return "";
  i = line.find_first_not_of(" \t", i + 7);
  const std::string prefix = "\"reports/";
  if (i == std::string::npos || line.compare(i, prefix.size(), prefix) != 0) return "";
  const std::size_t from = i + prefix.size(), end = line.find(".hpp\"", from);
  if (end == std::string::npos || end == from) return "";
  const std::string stem = line.substr(from, end - from);
  return stem.find_first_not_of(
             "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_") == std::string::npos
             ? stem
             : "";
}

std::vector<Source> sources() {
  const fs::path dir = fs::path(HELIWAKE_SOURCE_DIR) / "reports";
  std::vector<Source> out;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string ext = e.path().extension().string();
    if (ext != ".hpp" && ext != ".cpp") continue;
    Source s{e.path().filename().string(), e.path().stem().string(), {}};
    std::ifstream in(e.path());
    std::string line;
    while (std::getline(in, line))
      if (const std::string stem = included_stem(line); !stem.empty()) s.includes.push_back(stem);
    out.push_back(std::move(s));
  }
  return out;
}

TEST(Layering, IncludeLinesAreRecognised) {
  EXPECT_EQ(included_stem("#include \"reports/writers.hpp\""), "writers");
  EXPECT_EQ(included_stem("  #  include \"reports/run_timing.hpp\"  // why"), "run_timing");
  EXPECT_EQ(included_stem("#include \"model/state.hpp\""), "");
  EXPECT_EQ(included_stem("#include <reports/writers.hpp>"), "");
  EXPECT_EQ(included_stem("// #include \"reports/writers.hpp\""), "");
  EXPECT_EQ(included_stem("#include \"reports/.hpp\""), "");
}

TEST(Layering, EveryReportsFileHasALayer) {
  const auto all = sources();
  EXPECT_GT(all.size(), 40u);  // the folder was found and read
  for (const Source& s : all)
    EXPECT_EQ(layers().count(s.stem), 1u)
        << "reports/" << s.file << " has no layer in tests/reports/layering_test.cpp";
}

TEST(Layering, NoIncludeGoesUp) {
  for (const Source& s : sources()) {
    if (!layers().count(s.stem)) continue;
    for (const std::string& h : s.includes) {
      ASSERT_EQ(layers().count(h), 1u) << "reports/" << s.file << " includes reports/" << h
                                       << ".hpp, which does not exist or has no layer";
      EXPECT_LE(layers().at(h), layers().at(s.stem))
          << "reports/" << s.file << " (layer " << layers().at(s.stem) << ") includes reports/" << h
          << ".hpp (layer " << layers().at(h) << ")";
    }
  }
}

TEST(Layering, TheIncludeGraphHasNoCycle) {
  // Stems as nodes (a source's includes count for its header): a cycle would be a pair of files
  // that call each other, whatever their layers.
  std::map<std::string, std::set<std::string>> edges;
  for (const Source& s : sources())
    for (const std::string& h : s.includes)
      if (h != s.stem) edges[s.stem].insert(h);
  std::map<std::string, int> state;  // 0 new, 1 on the stack, 2 done
  std::vector<std::string> path;
  std::function<void(const std::string&)> visit = [&](const std::string& n) {
    state[n] = 1;
    path.push_back(n);
    for (const std::string& m : edges[n]) {
      if (state[m] == 1) {
        std::ostringstream cycle;
        for (const auto& p : path) cycle << p << " -> ";
        ADD_FAILURE() << "include cycle: " << cycle.str() << m;
      } else if (state[m] == 0) {
        visit(m);
      }
    }
    path.pop_back();
    state[n] = 2;
  };
  for (const auto& [n, _] : edges)
    if (state[n] == 0) visit(n);
}

}  // namespace heliwake::test::layering
