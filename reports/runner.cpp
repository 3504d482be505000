#include "reports/runner.hpp"

#include <poll.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <sys/utsname.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <iostream>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "model/case_loader.hpp"
#include "model/fp_check.hpp"
#include "model/timing.hpp"
#include "reports/config_json.hpp"
#include "reports/files.hpp"
#include "reports/interrupt.hpp"
#include "reports/sha256.hpp"
#include "reports/stderr_line.hpp"

namespace heliwake::reports {

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

fs::path config_file(const fs::path& dir, const std::string& config) {
  return dir / "configs" / (config + ".json");
}

Json host_json() {
  Json h;
  char name[256] = {};
  if (gethostname(name, sizeof name - 1) == 0) h["hostname"] = std::string(name);
  utsname u{};
  if (uname(&u) == 0) {
    h["system"] = std::string(u.sysname);
    h["release"] = std::string(u.release);
    h["machine"] = std::string(u.machine);
  }
  h["hardware_threads"] = std::thread::hardware_concurrency();
  return h;
}

/// A unit of work: the sweep part of a configuration (trims along speed, linearizations, modes,
/// Bode, doublets) or its root locus at one detail speed (run_config_sweep / run_config_locus).
/// The warm-start chains stay inside a unit (continuation along speed in the sweep, along the
/// activation in a locus); a locus starts from the wake-off trim at its speed, which
/// locus_start_trims reproduces bitwise wherever it runs. So no result depends on the split.
struct Unit {
  std::string config;
  int locus = -1;   ///< index into settings.detail_speeds_kt; -1: the sweep part
  double cost = 0;  ///< estimated CPU time (scheduling only, longest first)
};

std::string unit_name(const StudySettings& s, const Unit& u) {
  return u.locus < 0 ? u.config + "/sweep"
                     : u.config + "/locus_" +
                           speed_text(s.detail_speeds_kt[static_cast<std::size_t>(u.locus)]) + "kt";
}

/// Where a worker leaves the result of a unit until its configuration is complete: the unit's
/// configuration JSON (config_to_json) encoded as CBOR (RFC 8949, nlohmann's to_cbor). Doubles
/// are stored in binary, so they round-trip exactly as in the text form, and the parent, which
/// reads every unit while the workers compute, spends half the CPU of a text parse on it.
fs::path unit_file(const fs::path& dir, const Unit& u) {
  return dir / "configs" /
         (u.config + (u.locus < 0 ? std::string(".sweep") : ".locus" + std::to_string(u.locus)) +
          ".cbor");
}

std::string unit_bytes(const Json& j) {
  std::string bytes;
  Json::to_cbor(j, bytes);
  return bytes;
}

/// Every unit of `configs`, longest first (ties in canonical order). Cost model in seconds of
/// CPU on the project VM (from timing.json unit_time_s, docs/performance.md): a trim with its
/// linearization ~8 ms with the wake off, ~12 ms with one wake target on, 40 % more for the
/// tail-rotor disc (its mesh is the largest) and for all targets; a doublet, linear and
/// nonlinear, ~50 ms (~35 ms wake off); a locus step = a trim and a linearization. Only the
/// order of the work depends on it, never a result.
std::vector<Unit> plan_units(const StudySettings& s, const std::vector<std::string>& configs) {
  std::vector<Unit> units;
  const bool doublets = std::find(s.sweep_speeds_kt.begin(), s.sweep_speeds_kt.end(),
                                  s.doublet_speed_kt) != s.sweep_speeds_kt.end();
  for (const auto& c : configs) {
    const bool on = c != "off";
    const double weight = (c == "tr" || c == "all") ? 1.4 : 1.0;
    const double point = (on ? 0.012 : 0.008) * weight;
    const double doublet = (on ? 0.05 : 0.035) * weight;
    units.push_back({c, -1,
                     point * static_cast<double>(s.sweep_speeds_kt.size()) +
                         (doublets ? doublet * model::kControlCount : 0.0)});
    if (!on) continue;
    for (std::size_t k = 0; k < s.detail_speeds_kt.size(); ++k)
      units.push_back({c, static_cast<int>(k), point * (s.locus_steps + 2)});
  }
  std::stable_sort(units.begin(), units.end(),
                   [](const Unit& a, const Unit& b) { return a.cost > b.cost; });
  return units;
}

Progress progress_of(bool quiet) {
  return quiet ? Progress{} : Progress{[](const std::string& s) { say_line(s); }};
}

/// Computes one unit; the result holds only that unit's part of the configuration.
ConfigResult compute_unit(const model::Aircraft& aircraft, const StudySettings& settings,
                          const Unit& u, const std::vector<trim::TrimResult>& start,
                          const Progress& progress) {
  if (u.locus < 0) return run_config_sweep(aircraft, settings, u.config, progress);
  ConfigResult r;
  r.config = u.config;
  r.loci.emplace_back();
  r.stability.emplace_back();
  run_config_locus(aircraft, settings, u.config, static_cast<std::size_t>(u.locus), start,
                   r.loci.back(), r.stability.back());
  if (progress) progress(unit_name(settings, u) + " done");
  return r;
}

/// The configuration from its units' parts: the sweep part, then the loci in detail-speed order
/// (as run_config appends them).
ConfigResult combine_parts(ConfigResult sweep, std::vector<ConfigResult> loci) {
  for (auto& l : loci) {
    for (auto& x : l.loci) sweep.loci.push_back(std::move(x));
    for (auto& x : l.stability) sweep.stability.push_back(std::move(x));
  }
  return sweep;
}

/// Wall and CPU time (user + system) of one configuration (its units summed).
struct ConfigTime {
  double wall_s = 0, cpu_s = 0;
};

struct ComputeTimes {
  std::map<std::string, ConfigTime> configs;
  Json units = Json::object();  ///< unit name -> {wall_s, cpu_s}
  /// Worker mode: each configuration as parsed from its units' files, i.e. exactly what reading
  /// back configs/<config>.json gives (the exchange format round-trips), so the assembly need
  /// not parse the files again.
  std::map<std::string, ConfigResult> results;
};

double cpu_seconds(const rusage& ru) {
  return static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
}

double own_cpu_seconds() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return cpu_seconds(ru);
}

void record_time(ComputeTimes& times, const StudySettings& s, const Unit& u, double wall,
                 double cpu) {
  times.configs[u.config].wall_s += wall;
  times.configs[u.config].cpu_s += cpu;
  times.units[unit_name(s, u)] = {{"wall_s", wall}, {"cpu_s", cpu}};
}

/// Every configuration in this process, unit by unit in canonical order; writes
/// configs/<config>.json.
ComputeTimes run_in_process(const model::Aircraft& aircraft, const StudySettings& settings,
                            const CaseInfo& info, const std::vector<std::string>& configs,
                            const fs::path& dir, bool quiet) {
  ComputeTimes times;
  const Progress progress = progress_of(quiet);
  std::optional<std::vector<trim::TrimResult>> start;
  const std::vector<Unit> units = plan_units(settings, configs);
  for (const auto& config : configs) {
    ConfigResult sweep;
    std::vector<ConfigResult> loci;
    std::vector<Unit> mine;
    for (const auto& u : units)
      if (u.config == config) mine.push_back(u);
    std::sort(mine.begin(), mine.end(),
              [](const Unit& a, const Unit& b) { return a.locus < b.locus; });
    for (const auto& u : mine) {
      const auto t0 = Clock::now();
      const double cpu0 = own_cpu_seconds();
      if (u.locus >= 0 && !start) start = locus_start_trims(aircraft, settings);
      ConfigResult r = compute_unit(aircraft, settings, u,
                                    start ? *start : std::vector<trim::TrimResult>{}, progress);
      if (u.locus < 0)
        sweep = std::move(r);
      else
        loci.push_back(std::move(r));
      record_time(times, settings, u, seconds_since(t0), own_cpu_seconds() - cpu0);
    }
    const ConfigResult r = combine_parts(std::move(sweep), std::move(loci));
    throw_if_interrupted();  // discard a configuration finished after the signal
    write_atomic(config_file(dir, config), dump_json(config_to_json(r, settings, info)));
  }
  return times;
}

/// The parts of one configuration as its units report, parsed from their files while the other
/// units still run; combined (and the unit files removed) when the last one is in.
struct PendingConfig {
  ConfigResult sweep;
  std::vector<std::pair<int, ConfigResult>> loci;
  std::vector<fs::path> files;
};

/// Reads the file of a finished unit into its configuration's parts.
void take_unit_file(const fs::path& dir, const Unit& u, PendingConfig& pending) {
  pending.files.push_back(unit_file(dir, u));
  ConfigResult part = config_from_json(Json::from_cbor(read_text(pending.files.back())));
  if (u.locus < 0)
    pending.sweep = std::move(part);
  else
    pending.loci.emplace_back(u.locus, std::move(part));
}

/// Writes configs/<config>.json from the parts of a complete configuration (loci in detail-speed
/// order, whatever order they came in) and removes the unit files; returns the configuration.
ConfigResult combine_pending(const fs::path& dir, const StudySettings& settings,
                             const CaseInfo& info, const std::string& config,
                             PendingConfig pending) {
  std::sort(pending.loci.begin(), pending.loci.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<ConfigResult> parts;
  for (auto& [k, part] : pending.loci) parts.push_back(std::move(part));
  ConfigResult r = combine_parts(std::move(pending.sweep), std::move(parts));
  write_atomic(config_file(dir, config), dump_json(config_to_json(r, settings, info)));
  std::error_code ec;
  for (const auto& f : pending.files) fs::remove(f, ec);
  return r;
}

/// What a worker reports after each unit.
struct UnitReport {
  std::int32_t status = 0;  ///< 0 ok, 3 the unit threw, 128 + signal interrupted
  double cpu_s = 0;
  std::int64_t fp_faults = 0;  ///< non-finite evaluations recorded by the unit (--fp-check)
};

bool send_all(int fd, const void* data, std::size_t n) {
  const char* p = static_cast<const char*>(data);
  while (n > 0) {
    const ssize_t k = ::send(fd, p, n, MSG_NOSIGNAL);
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) return false;
    p += k;
    n -= static_cast<std::size_t>(k);
  }
  return true;
}

/// Reads exactly n bytes; false at end of file or on an error (EINTR retried only if
/// `retry_eintr`, so the parent's wait can see a signal).
bool recv_all(int fd, void* data, std::size_t n, bool retry_eintr) {
  char* p = static_cast<char*>(data);
  while (n > 0) {
    const ssize_t k = ::recv(fd, p, n, 0);
    if (k < 0 && errno == EINTR && (retry_eintr || p != data)) continue;
    if (k <= 0) return false;
    p += k;
    n -= static_cast<std::size_t>(k);
  }
  return true;
}

/// The loop of one worker process: unit indices in, a report out after each unit's file is
/// written; ends at end of input. The start trims of the loci are computed on first need.
[[noreturn]] void worker_loop(int fd, const model::Aircraft& aircraft,
                              const StudySettings& settings, const CaseInfo& info,
                              const std::vector<Unit>& units, const fs::path& dir, bool quiet) {
  std::optional<std::vector<trim::TrimResult>> start;
  const Progress progress = progress_of(quiet);
  std::uint32_t index = 0;
  int code = 0;
  while (code == 0 && recv_all(fd, &index, sizeof index, true)) {
    const Unit& u = units.at(index);
    const double cpu0 = own_cpu_seconds();
    const long faults0 = model::fp_fault_count();
    UnitReport report;
    try {
      if (u.locus >= 0 && !start) start = locus_start_trims(aircraft, settings);
      const ConfigResult r = compute_unit(
          aircraft, settings, u, start ? *start : std::vector<trim::TrimResult>{}, progress);
      throw_if_interrupted();  // discard a unit finished after the signal
      write_atomic(unit_file(dir, u), unit_bytes(config_to_json(r, settings, info)));
    } catch (const Interrupted& e) {
      report.status = e.exit_code();
    } catch (const std::exception& e) {
      say_line("worker " + unit_name(settings, u) + ": " + e.what());
      report.status = 3;
    }
    report.cpu_s = own_cpu_seconds() - cpu0;
    report.fp_faults = model::fp_fault_count() - faults0;
    if (!send_all(fd, &report, sizeof report)) break;
    code = report.status;
  }
  _exit(code);  // no static destructors or atexit handlers in the child
}

/// Runs the units of `configs` on `jobs` forked worker processes, longest first, each worker
/// taking the next unit when it is done with one (units are independent, so which worker computes
/// which does not matter); a configuration's file is written (by the parent, from the unit
/// files) as soon as its last unit is done.
ComputeTimes run_workers(const model::Aircraft& aircraft, const StudySettings& settings,
                         const CaseInfo& info, const std::vector<std::string>& configs,
                         const fs::path& dir, int jobs, bool quiet) {
  ComputeTimes times;
  const std::vector<Unit> units = plan_units(settings, configs);
  std::map<std::string, int> remaining;
  for (const auto& u : units) ++remaining[u.config];
  std::map<std::string, PendingConfig> pending;
  jobs = std::min<int>(jobs, static_cast<int>(units.size()));
  struct Worker {
    pid_t pid = -1;
    int fd = -1;
    bool busy = false;
    std::size_t unit = 0;
    Clock::time_point t0;
  };
  std::vector<Worker> workers;
  std::vector<std::string> failures;
  std::size_t next = 0;
  bool stopping = false;
  auto stop = [&] {
    if (stopping) return;
    stopping = true;
    for (auto& w : workers)
      if (w.pid > 0) kill(w.pid, SIGTERM);
  };
  auto retire = [](Worker& w) {
    if (w.fd >= 0) close(w.fd);
    w.fd = -1;
  };
  std::fflush(nullptr);
  std::cout.flush();
  std::cerr.flush();
  for (int k = 0; k < jobs; ++k) {
    int sv[2];
    if (socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, sv) != 0)
      throw std::runtime_error("socketpair failed");
    const pid_t pid = fork();
    if (pid < 0) throw std::runtime_error("fork failed");
    if (pid == 0) {
      close(sv[0]);
      for (auto& w : workers) close(w.fd);  // the other workers' channels
      worker_loop(sv[1], aircraft, settings, info, units, dir, quiet);
    }
    close(sv[1]);
    workers.push_back({pid, sv[0], false, 0, {}});
  }
  auto dispatch = [&](Worker& w) {
    if (stopping || next >= units.size()) {
      retire(w);  // end of input: the worker exits
      return;
    }
    const auto index = static_cast<std::uint32_t>(next);
    if (!send_all(w.fd, &index, sizeof index)) {
      retire(w);
      return;
    }
    w.busy = true;
    w.unit = next++;
    w.t0 = Clock::now();
  };
  for (auto& w : workers) dispatch(w);
  while (true) {
    std::vector<pollfd> fds;
    std::vector<Worker*> who;
    for (auto& w : workers)
      if (w.fd >= 0 && w.busy) {
        fds.push_back({w.fd, POLLIN, 0});
        who.push_back(&w);
      }
    if (fds.empty()) break;
    if (interrupt_signal() != 0) stop();
    const int n = poll(fds.data(), fds.size(), -1);
    if (n < 0) {
      if (errno != EINTR) throw std::runtime_error("poll failed");
      if (interrupt_signal() != 0) stop();
      continue;
    }
    for (std::size_t i = 0; i < fds.size(); ++i) {
      if (fds[i].revents == 0) continue;
      Worker& w = *who[i];
      const Unit& u = units[w.unit];
      UnitReport report;
      w.busy = false;
      if (!recv_all(w.fd, &report, sizeof report, true)) {
        // The worker died (a crash, or killed): its status says how, once reaped.
        int status = 0;
        waitpid(w.pid, &status, 0);
        w.pid = -1;
        retire(w);
        if (!stopping && interrupt_signal() == 0)
          failures.push_back(unit_name(settings, u) + " (" +
                             (WIFEXITED(status) ? "exit " + std::to_string(WEXITSTATUS(status))
                                                : "signal " + std::to_string(WTERMSIG(status))) +
                             ")");
        continue;
      }
      record_time(times, settings, u, seconds_since(w.t0), report.cpu_s);
      model::add_forwarded_fp_faults(static_cast<long>(report.fp_faults));
      if (interrupt_signal() != 0) stop();
      if (report.status != 0) {
        if (!stopping && interrupt_signal() == 0)
          failures.push_back(unit_name(settings, u) + " (exit " + std::to_string(report.status) +
                             ")");
        retire(w);  // the worker exits after a failed unit
        continue;
      }
      // The worker gets its next unit first; then this process reads the finished one (and
      // writes its configuration's file if it was the last), while the workers compute.
      dispatch(w);
      if (!stopping) {
        PendingConfig& part = pending[u.config];
        take_unit_file(dir, u, part);
        if (--remaining[u.config] == 0) {
          times.results[u.config] = combine_pending(dir, settings, info, u.config, std::move(part));
          pending.erase(u.config);
        }
      }
    }
  }
  for (auto& w : workers) {
    retire(w);
    if (w.pid > 0) {
      int status = 0;
      while (waitpid(w.pid, &status, 0) < 0 && errno == EINTR) {
      }
    }
  }
  throw_if_interrupted();
  if (!failures.empty()) {
    std::string msg = "worker process failed for";
    for (const auto& f : failures) msg += " " + f;
    throw std::runtime_error(msg);
  }
  return times;
}

bool has_suffix(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

void remove_matching(const fs::path& folder, const std::vector<std::string>& suffixes) {
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) return;
  std::vector<fs::path> victims;
  for (const auto& e : fs::directory_iterator(folder, ec))
    if (e.is_regular_file())
      for (const auto& s : suffixes)
        if (has_suffix(e.path().filename().string(), s)) victims.push_back(e.path());
  for (const auto& v : victims) fs::remove(v, ec);
}

/// Removes the regular files `folder`/NAME of `names`: exact names, so that a user's
/// draft_report.md or old_trim.csv beside a study's report.md and trim.csv is kept.
void remove_named(const fs::path& folder, const std::vector<std::string>& names) {
  std::error_code ec;
  for (const auto& n : names)
    if (fs::is_regular_file(folder / n, ec)) fs::remove(folder / n, ec);
}

Json shard_json(const StudySettings& settings, const CaseInfo& info, int k, int n,
                const std::vector<std::string>& configs) {
  Json j;
  j["format"] = "heliwake-study-shard";
  j["format_version"] = 1;
  j["shard"] = {{"index", k}, {"count", n}};
  j["configs"] = configs;
  j["case"] = {{"path", info.path}, {"name", info.name}, {"sha256", info.sha256}};
  j["settings"] = settings_to_json(settings);
  return j;
}

}  // namespace

std::vector<std::string> shard_configs(const std::vector<std::string>& configs, int k, int n) {
  if (n < 1 || k < 1 || k > n)
    throw std::invalid_argument("--shard: K/N needs 1 <= K <= N (got " + std::to_string(k) + "/" +
                                std::to_string(n) + ")");
  std::vector<std::string> out;
  for (std::size_t i = 0; i < configs.size(); ++i)
    if (static_cast<int>(i % static_cast<std::size_t>(n)) == k - 1) out.push_back(configs[i]);
  return out;
}

std::pair<int, int> parse_shard(const std::string& text) {
  const auto slash = text.find('/');
  int k = 0, n = 0;
  try {
    std::size_t used_k = 0, used_n = 0;
    if (slash == std::string::npos) throw std::invalid_argument("no slash");
    k = std::stoi(text.substr(0, slash), &used_k);
    n = std::stoi(text.substr(slash + 1), &used_n);
    if (used_k != slash || used_n != text.size() - slash - 1) throw std::invalid_argument("junk");
  } catch (const std::exception&) {
    throw std::invalid_argument("--shard: '" + text + "' is not K/N (e.g. 2/3)");
  }
  shard_configs({}, k, n);  // validates the range
  return {k, n};
}

void clean_study_folder(const fs::path& dir) {
  remove_stale_partials(dir);
  remove_named(dir, {"study.json", "shard.json", "timing.json", "trim.csv", "eigenvalues.csv",
                     "rootlocus.csv", "bode.csv", "time_response.csv", "stability.csv",
                     "stability.md", "component_loads.csv", "wake_geometry.csv", "derivatives.csv",
                     "sensitivity.csv", "handling_qualities.csv", "wake_delay.csv", "report.md"});
  remove_matching(dir / "configs", {".json", ".cbor"});
  remove_matching(dir / "linear_models", {".json"});
  remove_matching(dir / "figures", {".gp", ".svg", ".dat"});
}

FolderSummary assemble_study(const fs::path& dir, const StudySettings& settings,
                             const CaseInfo& info, const FolderOptions& options,
                             std::map<std::string, ConfigResult>* loaded) {
  StudyData d;
  d.settings = settings;
  d.case_info = info;
  d.hq = options.hq;
  const std::string expected = dump_json(settings_to_json(settings));
  for (const auto& config : settings.configs) {
    if (loaded != nullptr) {
      const auto it = loaded->find(config);
      if (it != loaded->end()) {
        d.configs.push_back(std::move(it->second));
        continue;
      }
    }
    const fs::path file = config_file(dir, config);
    Json j;
    try {
      j = Json::parse(read_text(file));
    } catch (const Json::exception& e) {
      throw std::invalid_argument(file.string() + ": not valid JSON (" + e.what() + ")");
    }
    if (dump_json(j.at("settings")) != expected)
      throw std::invalid_argument(file.string() + ": computed with other settings");
    if (j.at("case").at("sha256").get<std::string>() != info.sha256)
      throw std::invalid_argument(file.string() + ": computed from another case file (SHA-256 " +
                                  j.at("case").at("sha256").get<std::string>() + ")");
    d.configs.push_back(config_from_json(j));
    if (d.configs.back().config != config)
      throw std::invalid_argument(file.string() + ": holds configuration '" +
                                  d.configs.back().config + "'");
  }
  return write_study_folder(dir, d, options);
}

StudyOutcome run_study(const StudyRequest& request) {
  install_interrupt_handlers();
  const auto t0 = Clock::now();
  StudyOutcome outcome;

  // The case: load it once (before any fork) and fingerprint the file.
  const model::Aircraft aircraft =
      with_interference(model::load_case(request.case_path), request.settings);
  CaseInfo info{request.case_path, aircraft.name, sha256_file_hex(request.case_path)};
  // The handling-qualities charts: validated before the folder is touched.
  const std::shared_ptr<const HqInput> hq =
      request.hq_boundaries.empty() ? nullptr : load_hq_input(request.hq_boundaries);
  const double init_s = seconds_since(t0);
  const bool shard = request.shard_count > 0;
  fs::path dir = request.out_dir;
  if (dir.empty())
    dir = shard ? fs::path("reports") /
                      (aircraft.name + "_shard" + std::to_string(request.shard_index) + "of" +
                       std::to_string(request.shard_count))
                : fs::path("reports") / aircraft.name;
  outcome.out_dir = dir;
  const std::vector<std::string> configs =
      shard ? shard_configs(request.settings.configs, request.shard_index, request.shard_count)
            : request.settings.configs;
  outcome.computed = configs;
  if (request.jobs < 1) throw std::invalid_argument("--jobs must be >= 1");

  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw std::invalid_argument(dir.string() + ": cannot create (" + ec.message() + ")");
  clean_study_folder(dir);
  if (!request.quiet)
    say_line("study " + aircraft.name + ": " + std::to_string(configs.size()) +
             " configurations x " + std::to_string(request.settings.sweep_speeds_kt.size()) +
             " speeds -> " + dir.string() +
             (shard ? " (shard " + std::to_string(request.shard_index) + "/" +
                          std::to_string(request.shard_count) + ")"
                    : ""));

  // Compute every configuration of this run into configs/<config>.json.
  const int jobs = std::max(request.jobs, 1);
  const double compute_cpu0 = own_cpu_seconds();
  ComputeTimes times =
      jobs <= 1 ? run_in_process(aircraft, request.settings, info, configs, dir, request.quiet)
                : run_workers(aircraft, request.settings, info, configs, dir, jobs, request.quiet);
  const double compute_s = seconds_since(t0) - init_s;
  // This process's own CPU during the compute: with workers, what it spent reading their unit
  // files and writing configs/<config>.json (time the workers could not have).
  const double compute_own_cpu_s = own_cpu_seconds() - compute_cpu0;

  // Shard: record what it holds; the merge assembles the folder.
  double assemble_s = 0;
  Json assemble_phases = Json::object(), assemble_tasks = Json::object();
  if (shard) {
    write_atomic(dir / "shard.json",
                 dump_json(shard_json(request.settings, info, request.shard_index,
                                      request.shard_count, configs)));
    for (const auto& c : configs)
      outcome.failed_points +=
          config_from_json(Json::parse(read_text(config_file(dir, c)))).failed_points();
  } else {
    const auto ta = Clock::now();
    FolderOptions options;
    options.figures = request.figures;
    options.jobs = request.jobs;
    options.hq = hq;
    if (!request.quiet) options.progress = [](const std::string& s) { say_line(s); };
    const FolderSummary summary =
        assemble_study(dir, request.settings, info, options, &times.results);
    outcome.failed_points = summary.failed_points + summary.unlinearized;
    outcome.failures = summary.failures;
    if (request.figures && !summary.figures_rendered && request.quiet)
      say_line("figures: " + summary.figures_note);  // said even when quiet
    assemble_s = seconds_since(ta);
    for (const auto& [name, t] : summary.phases_s) assemble_phases[name] = t;
    for (const auto& [name, t] : summary.tasks_s) assemble_tasks[name] = t;
  }
  outcome.wall_time_s = seconds_since(t0);

  // Wall times and host: timing.json only.
  Json timing;
  timing["format"] = "heliwake-timing";
  timing["command"] = shard ? "study --shard" : "study";
  timing["jobs"] = jobs;
  timing["wall_time_s"] = outcome.wall_time_s;
  timing["init_s"] = init_s;
  timing["compute_s"] = compute_s;
  timing["compute_own_cpu_s"] = compute_own_cpu_s;
  timing["assemble_s"] = assemble_s;
  Json per = Json::object(), cpu = Json::object();
  for (const auto& c : configs) {
    const auto it = times.configs.find(c);
    per[c] = it == times.configs.end() ? 0.0 : it->second.wall_s;
    cpu[c] = it == times.configs.end() ? 0.0 : it->second.cpu_s;
  }
  timing["config_wall_time_s"] = per;
  timing["config_cpu_time_s"] = cpu;
  timing["unit_time_s"] = times.units;
  timing["assemble_phases_s"] = assemble_phases;
  timing["assemble_tasks_s"] = assemble_tasks;
  timing["host"] = host_json();
  write_atomic(dir / "timing.json", dump_json(timing));
  throw_if_interrupted();
  if (!request.quiet)
    say_line("study written to " + dir.string() + " (" +
             format_number(std::round(outcome.wall_time_s * 100) / 100) + " s" +
             (outcome.failed_points > 0
                  ? ", " + std::to_string(outcome.failed_points) + " failed points"
                  : "") +
             ")");
  return outcome;
}

int merge_shards(const std::vector<fs::path>& shards, const fs::path& out, bool figures, bool quiet,
                 const std::string& hq_boundaries) {
  install_interrupt_handlers();
  const auto t0 = Clock::now();
  if (shards.empty()) throw std::invalid_argument("merge: no shard folders given");
  const std::shared_ptr<const HqInput> hq =
      hq_boundaries.empty() ? nullptr : load_hq_input(hq_boundaries);
  std::string settings_text, sha;
  Json first;
  std::map<std::string, fs::path> source;  // config -> shard folder
  Json shard_timing = Json::array();
  std::set<int> indices;
  int count = 0;
  for (const auto& s : shards) {
    const fs::path file = s / "shard.json";
    Json j;
    try {
      j = Json::parse(read_text(file));
    } catch (const Json::exception& e) {
      throw std::invalid_argument(file.string() + ": not valid JSON (" + e.what() + ")");
    }
    if (j.value("format", std::string()) != "heliwake-study-shard")
      throw std::invalid_argument(file.string() + ": not a heliwake shard (run study --shard K/N)");
    const std::string text = dump_json(j.at("settings"));
    const std::string digest = j.at("case").at("sha256").get<std::string>();
    if (first.is_null()) {
      first = j;
      settings_text = text;
      sha = digest;
      count = j.at("shard").at("count").get<int>();
    } else {
      if (digest != sha)
        throw std::invalid_argument(s.string() + ": computed from another case file than " +
                                    shards.front().string());
      if (text != settings_text)
        throw std::invalid_argument(s.string() + ": computed with other settings than " +
                                    shards.front().string());
      if (j.at("shard").at("count").get<int>() != count)
        throw std::invalid_argument(s.string() + ": shard of another split (N differs)");
    }
    const int index = j.at("shard").at("index").get<int>();
    if (!indices.insert(index).second)
      throw std::invalid_argument(s.string() + ": shard " + std::to_string(index) + " given twice");
    for (const auto& c : j.at("configs")) {
      const std::string config = c.get<std::string>();
      if (!source.emplace(config, s).second)
        throw std::invalid_argument("merge: configuration '" + config + "' is in two shards");
    }
    std::error_code ec;
    if (fs::exists(s / "timing.json", ec)) {
      try {
        shard_timing.push_back(Json::parse(read_text(s / "timing.json")));
      } catch (const Json::exception&) {
      }
    }
  }
  const StudySettings settings = settings_from_json(first.at("settings"));
  const CaseInfo info{first.at("case").at("path").get<std::string>(),
                      first.at("case").at("name").get<std::string>(), sha};
  std::vector<std::string> missing;
  for (const auto& c : settings.configs)
    if (!source.count(c)) missing.push_back(c);
  if (!missing.empty()) {
    std::string msg = "merge: no shard holds configuration";
    for (const auto& m : missing) msg += " " + m;
    throw std::invalid_argument(msg + " (all N shards are needed)");
  }

  std::error_code ec;
  fs::create_directories(out, ec);
  clean_study_folder(out);
  for (const auto& c : settings.configs)
    write_atomic(config_file(out, c), read_text(config_file(source[c], c)));
  FolderOptions options;
  options.figures = figures;
  options.hq = hq;
  if (!quiet) options.progress = [](const std::string& s) { say_line(s); };
  const FolderSummary summary = assemble_study(out, settings, info, options);
  Json timing;
  timing["format"] = "heliwake-timing";
  timing["command"] = "merge";
  timing["wall_time_s"] = seconds_since(t0);
  timing["shards"] = shard_timing;
  timing["host"] = host_json();
  write_atomic(out / "timing.json", dump_json(timing));
  throw_if_interrupted();
  if (!quiet) say_line("merged " + std::to_string(shards.size()) + " shards into " + out.string());
  return summary.failed_points + summary.unlinearized;
}

}  // namespace heliwake::reports
