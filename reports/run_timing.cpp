#include "reports/run_timing.hpp"

#include <sys/resource.h>
#include <sys/utsname.h>
#include <unistd.h>

#include <thread>

namespace heliwake::reports {

namespace {

double cpu_seconds(const rusage& ru) {
  return static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
}

}  // namespace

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

}  // namespace heliwake::reports
