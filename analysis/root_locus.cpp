#include "analysis/root_locus.hpp"

#include <chrono>
#include <cmath>
#include <stdexcept>

namespace heliwake::analysis {

namespace {

void check_activation(const model::WakeActivation& activation, const std::string& name) {
  for (double a : activation.a)
    if (!(a >= 0.0 && a <= 1.0))
      throw std::invalid_argument("root_locus: configuration '" + name +
                                  "' has an activation outside [0, 1]");
}

}  // namespace

std::vector<WakeConfiguration> paper_wake_configurations() {
  std::vector<WakeConfiguration> configurations;
  for (int k = 0; k < model::kWakeTargetCount; ++k) {
    WakeConfiguration c;
    c.name = model::kWakeTargetNames[static_cast<std::size_t>(k)];
    c.activation.a[static_cast<std::size_t>(k)] = 1.0;
    configurations.push_back(c);
  }
  configurations.push_back({"all", model::WakeActivation::all(1.0)});
  return configurations;
}

WakeConfiguration wake_configuration(const std::string& name) {
  for (const WakeConfiguration& c : paper_wake_configurations())
    if (c.name == name) return c;
  throw std::invalid_argument("unknown wake configuration '" + name +
                              "' (expected ht, vf, tr, tb, cw or all)");
}

model::WakeActivation scaled_activation(const model::WakeActivation& activation, double a) {
  model::WakeActivation out;
  for (std::size_t k = 0; k < out.a.size(); ++k) out.a[k] = a * activation.a[k];
  return out;
}

LinearizedPoint make_linearized_point(const model::Aircraft& aircraft, const trim::TrimResult& trim,
                                      const linearize::LinearizationOptions& linearization,
                                      const ModalScaling& scaling) {
  LinearizedPoint point;
  point.trim = trim;
  point.linearization = linearize::linearize_trim(aircraft, trim, linearization);
  point.modes = helicopter_modes(point.linearization.reduced, aircraft, scaling);
  return point;
}

RootLocus root_locus(const model::Aircraft& aircraft, const trim::TrimResult& wake_off_trim,
                     const RootLocusOptions& options) {
  if (!wake_off_trim.converged)
    throw std::invalid_argument("root_locus: the wake-off trim is not converged (" +
                                std::string(trim::to_string(wake_off_trim.status)) + ")");
  for (double a : wake_off_trim.activation.a)
    if (a != 0.0) throw std::invalid_argument("root_locus: the start trim must be wake off");
  if (options.activation_steps < 0 || options.activation_steps == 1)
    throw std::invalid_argument("root_locus: activation_steps must be 0 or >= 2, got " +
                                std::to_string(options.activation_steps));
  for (const WakeConfiguration& c : options.configurations) check_activation(c.activation, c.name);

  const auto t0 = std::chrono::steady_clock::now();
  RootLocus out;
  out.airspeed_m_s = wake_off_trim.condition.airspeed_m_s;
  out.configurations = options.configurations;
  out.wake_off =
      make_linearized_point(aircraft, wake_off_trim, options.linearization, options.scaling);
  trim::Trimmer trimmer(aircraft, options.trim);
  const trim::FlightCondition& condition = wake_off_trim.condition;

  for (const WakeConfiguration& config : options.configurations) {
    // Continuous locus: a_k = k / (n - 1), each trim warm-started from the previous one.
    ActivationLocus locus;
    locus.configuration = config;
    const int n = options.activation_steps;
    const trim::TrimResult* previous = &wake_off_trim;
    trim::TrimResult current;
    for (int k = 0; k < n; ++k) {
      LocusStep step;
      step.activation = n > 1 ? static_cast<double>(k) / (n - 1) : 1.0;
      current =
          trimmer.solve(condition, scaled_activation(config.activation, step.activation), previous);
      step.converged = current.converged;
      step.trim_status = current.status;
      step.trim_iterations = current.iterations;
      step.x = current.x;
      step.u = current.u;
      if (!current.converged) {
        locus.message = "trim failed at a = " + std::to_string(step.activation) + " (" +
                        std::string(trim::to_string(current.status)) + "): " + current.message;
        locus.steps.push_back(std::move(step));
        break;
      }
      const linearize::HelicopterLinearization lin =
          linearize::linearize_trim(aircraft, current, options.linearization);
      step.modes = helicopter_modes(lin.reduced, aircraft, options.scaling);
      locus.steps.push_back(std::move(step));
      ++locus.converged_steps;
      locus.final_trim = current;
      previous = &locus.final_trim;
    }
    locus.complete = n > 0 && locus.converged_steps == n;
    if (locus.converged_steps > 0) {
      std::vector<ModalAnalysis> sweep;
      for (int k = 0; k < locus.converged_steps; ++k)
        sweep.push_back(locus.steps[static_cast<std::size_t>(k)].modes);
      locus.tracking = track_modes(sweep, options.tracking);
    }

    // 'o' poles: the fully active configuration trimmed directly from the wake-off trim.
    const trim::TrimResult direct = trimmer.solve(condition, config.activation, &wake_off_trim);
    if (direct.converged) {
      out.wake_on.push_back(
          make_linearized_point(aircraft, direct, options.linearization, options.scaling));
      out.wake_on_source.emplace_back("direct");
    } else if (locus.complete) {
      out.wake_on.push_back(make_linearized_point(aircraft, locus.final_trim, options.linearization,
                                                  options.scaling));
      out.wake_on_source.emplace_back("locus");
    } else {
      LinearizedPoint failed;
      failed.trim = direct;
      out.wake_on.push_back(std::move(failed));
      out.wake_on_source.emplace_back("failed");
    }
    if (n > 0) out.loci.push_back(std::move(locus));
  }
  out.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

double max_branch_jump(const Branch& branch, int* step) {
  double worst = 0.0;
  int at = -1;
  for (int k = branch.first_step; k < branch.last_step; ++k) {
    const double jump = std::abs(branch.eigenvalue[static_cast<std::size_t>(k + 1)] -
                                 branch.eigenvalue[static_cast<std::size_t>(k)]);
    if (jump > worst) {
      worst = jump;
      at = k;
    }
  }
  if (step != nullptr) *step = at;
  return worst;
}

}  // namespace heliwake::analysis
