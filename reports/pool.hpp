#pragma once
// A small pool for the assembly of a study folder (reports/folder.cpp): independent tasks, each
// a C++ function or an external program (gnuplot), longest first. Programs run in child
// processes (posix_spawnp), up to `jobs` at a time; C++ tasks run in this process, one at a time
// on the calling thread, with up to jobs - 1 programs beside them that a second thread starts and
// reaps (the assembly's C++ tasks take milliseconds; a process with a copy of the study's data
// would cost more than that).

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace heliwake::reports {

struct PoolTask {
  std::string name;
  double cost = 0;  ///< estimated seconds: the pool starts the longest first
  std::function<void()>
      body;  ///< C++ task (writes its own files, runs in this process); or, if empty:
  std::vector<std::string> argv;      ///< program and arguments, run with stdout/stderr discarded
  std::filesystem::path working_dir;  ///< of the program ("" = unchanged)
};

struct PoolOutcome {
  int status = 0;     ///< 0 ok; program: its exit status (127 if it cannot be started,
                      ///< 128 + signal)
  double wall_s = 0;  ///< from start to reaped
};

/// Runs every task; outcomes in task order. jobs <= 1: one at a time. A C++ task's exception
/// propagates (after the running programs are waited for). Waits for every child even when
/// interrupted (SIGINT/SIGTERM only set the flag of reports/interrupt.hpp).
std::vector<PoolOutcome> run_pool(const std::vector<PoolTask>& tasks, int jobs);

}  // namespace heliwake::reports
