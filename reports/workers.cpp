#include "reports/workers.hpp"

#include <poll.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <iostream>
#include <map>
#include <optional>
#include <stdexcept>

#include "model/fp_check.hpp"
#include "model/timing.hpp"
#include "reports/config_json.hpp"
#include "reports/files.hpp"
#include "reports/interrupt.hpp"
#include "reports/stderr_line.hpp"

namespace heliwake::reports {

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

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

}  // namespace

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

}  // namespace heliwake::reports
