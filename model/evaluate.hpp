#pragma once
// The model: x_dot = f(x, u) for the full 22-state helicopter (DESIGN.md §3).
//
// evaluate() is a pure function of its arguments: no globals, no allocation, thread-safe.

#include <array>
#include <optional>
#include <vector>

#include "model/aircraft.hpp"
#include "model/airframe.hpp"
#include "model/inflow.hpp"
#include "model/rotor.hpp"
#include "model/state.hpp"
#include "model/wake.hpp"

namespace heliwake::model {

/// The air the aircraft flies in.
struct Environment {
  /// If true, density is ISA at the altitude -z of the state (plus `temperature_offset_k`);
  /// otherwise `density_kg_m3` is used (frozen density, e.g. for linearization).
  bool density_from_altitude = true;
  double density_kg_m3 = 1.225;
  double temperature_offset_k = 0.0;
  /// Wind (air velocity over the ground) in NED axes, m/s; if `wind_in_body` is true the wind is
  /// `wind_B` in body axes instead (frozen in body axes, e.g. for linearization).
  Vec3 wind_E = Vec3::Zero();
  bool wind_in_body = false;
  Vec3 wind_B = Vec3::Zero();
};

/// Wake activation a in [0, 1] per wake target (HT, VF, TR, TB, CW); 0 = wake off.
struct WakeActivation {
  std::array<double, kWakeTargetCount> a{};
  /// Main-rotor inflow ratio whose wake each target sees (order of WakeTarget). Empty (the
  /// default, and the paper): the current state lambda0. Set by callers modelling the wake
  /// transport delay (InterferenceOptions::transport_delay): lambda0(t - tau_t), from the
  /// integrator's history or, in the linearizer, an input held at trim.
  std::optional<std::array<double, kWakeTargetCount>> wake_lambda0;
  static WakeActivation off() { return {}; }
  static WakeActivation all(double value = 1.0) {
    WakeActivation w;
    w.a.fill(value);
    return w;
  }
  double operator[](WakeTarget t) const { return a[static_cast<std::size_t>(t)]; }
};

/// Per-component result: loads about the cg in body axes, influence factor and the
/// wake-induced velocity at its reference point (body axes).
struct ComponentResult {
  Loads loads;
  double factor = 0.0;
  Vec3 induced_B = Vec3::Zero();
};

/// Rotor summary for reports.
struct RotorSummary {
  double thrust_n = 0, torque_nm = 0, power_w = 0, ct = 0, mu = 0, mu_z = 0;
  double skew_rad = 0, v_total = 0, v_mass = 0;
  Vec3 tpp_normal_B = Vec3(0, 0, -1);  ///< upward normal of the tip-path plane, body axes
};

/// Result of one model evaluation.
struct Evaluation {
  State x_dot = State::Zero();
  std::array<ComponentResult, kComponentCount> components{};
  Loads gravity;  ///< weight, body axes (moment zero: applied at the cg)
  Loads total;    ///< sum of all external loads about the cg, body axes
  RotorSummary main_rotor, tail_rotor;
  /// Total (engine) power: (main_rotor.power_w + tail_rotor.power_w) / eta + P_accessory with the
  /// case's power_losses (total_power()), W.
  double total_power_w = 0.0;
  /// Main-rotor aerodynamic flap moments (m0, m1c, m1s; the Omega^2 [m ...] terms of the flap
  /// equations, DESIGN.md §3.3), for acceleration_parts().
  std::array<double, 3> main_rotor_flap_moments{};
  double density = 0.0;  ///< kg/m^3 used
  /// First model stage whose output was not finite (NaN or inf), or nullptr: "input state",
  /// "main-rotor loads", "tail_boom segment loads", ... (model/fp_check.hpp).
  const char* non_finite_source = nullptr;
};

/// Total (engine) power from the rotors' aerodynamic powers (W) and the aircraft's drive-train
/// losses: (main_rotor_w + tail_rotor_w) / transmission_efficiency + accessory_power.
double total_power(const Aircraft& aircraft, double main_rotor_w, double tail_rotor_w) noexcept;

/// Loads of the aircraft's drag items (component drag_items) for the cg's air velocity v_air_B
/// and body rates omega_B: each item D = -rho |V| V f / 2 with V = v_air_B + omega_B x r, moment
/// about the cg r x D.
Loads drag_item_loads(const Aircraft& aircraft, const Vec3& v_air_B, const Vec3& omega_B,
                      double density) noexcept;

/// Bulky per-evaluation data for figures and cross-checks, in caller-owned storage.
struct EvaluationDetail {
  std::vector<RotorElement> main_rotor_elements;  ///< azimuth-major, hub axes
  std::vector<RotorElement> tail_rotor_elements;
  InflowDiagnostics main_rotor_inflow;
  /// Wake geometry (always built by evaluate_detail, whatever the activation), TPP transform and
  /// per-triangle data of each wake target's mesh (order of WakeTarget).
  WakeGeometry wake;
  TppTransform tpp;
  std::array<std::vector<WakeTriangleDetail>, kWakeTargetCount> triangles;
  /// Geometric influence factor and induced velocity (body axes) of each wake target.
  std::array<double, kWakeTargetCount> factor{};
  std::array<Vec3, kWakeTargetCount> induced_B{};
};

/// Working storage of evaluate(): the wake geometries it builds (about 25 kB each, fixed
/// storage). Every call overwrites what it reads back, so nothing carries from one call to the
/// next and the result does not depend on the scratch's history. A caller that evaluates in a
/// loop keeps one (one per thread: it is written by every call) and saves zeroing 50 kB per
/// wake-on evaluation.
struct EvaluationScratch {
  WakeGeometry wake;  ///< the wake of the current inflow
  WakeGeometry
      delayed_wake;  ///< a target's wake from its delayed inflow (WakeActivation::wake_lambda0)
};

/// Motion of a rotor's hub in its canonical hub frame: velocity through the air
/// R_HB (v_air_B + omega_B x r_hub) and angular velocity mirror * R_rates_HB * omega_B (the body
/// rates projected on the shaft axes unless the case opts out: aircraft.hpp, R_rates_HB).
HubMotion hub_motion(const RotorParams& rotor, const Vec3& v_air_B, const Vec3& omega_B,
                     double density) noexcept;

/// Evaluates the state derivative and the component loads. Body and flap accelerations are
/// solved together (mass-matrix form M x_dot = F; DESIGN.md §3.3). The wake, when some target is
/// active, is built in `scratch`.
Evaluation evaluate(const Aircraft& aircraft, const State& x, const Controls& u,
                    const Environment& env, const WakeActivation& activation,
                    EvaluationScratch& scratch) noexcept;

/// The same, with its own scratch (made only when the wake is needed): for single evaluations.
Evaluation evaluate(const Aircraft& aircraft, const State& x, const Controls& u,
                    const Environment& env, const WakeActivation& activation) noexcept;

/// The same computation as evaluate(), also filling `detail` (resized as needed; reuse one
/// EvaluationDetail across calls to avoid reallocation). Not for the hot path.
Evaluation evaluate_detail(const Aircraft& aircraft, const State& x, const Controls& u,
                           const Environment& env, const WakeActivation& activation,
                           EvaluationDetail& detail);

/// Number of parts of acceleration_parts(): the components (order of Component), then the
/// loads-free part.
inline constexpr int kAccelerationPartCount = kComponentCount + 1;

/// The rigid-body rows of x_dot split by the load that drives them (for the derivative breakdown
/// of linearize/; not for the hot path). Part c < kComponentCount: the solution of the coupled
/// body and flap mass-matrix system (evaluate(); DESIGN.md §3.3) with only component c's loads on
/// the right-hand side (its force and moment about the cg; for the main rotor also its
/// aerodynamic flap moments). Part kComponentCount ("kinematic"): the same with every component
/// load removed: gravity, the inertial terms -m omega x v and -omega x I omega, the flap-equation
/// spring, Coriolis and hub-acceleration terms, and the Euler-angle kinematics (rows phi, theta,
/// psi, which no load enters). Filled rows: phi, theta, psi, p, q, r, u, v, w; every other row 0.
/// The parts sum to ev.x_dot on those rows to rounding (the mass matrix is constant). `ev` must
/// be evaluate()'s result for the same aircraft, x and u.
std::array<State, kAccelerationPartCount> acceleration_parts(const Aircraft& aircraft,
                                                             const State& x,
                                                             const Evaluation& ev) noexcept;

/// Wake transport delay of each wake target (s, order of WakeTarget) at state x: the convection
/// time of the wake built from the current state (model/wake.hpp wake_transport_time) from the
/// disc to the depth of the target's reference point below the tip-path plane; 0 for a target on
/// or above the TPP. Independent of InterferenceOptions::transport_delay (callers decide whether
/// to use it).
std::array<double, kWakeTargetCount> wake_transport_delays(const Aircraft& aircraft, const State& x,
                                                           const Environment& env) noexcept;

/// ISA density (kg/m^3) at geometric altitude h (m), troposphere, with a temperature offset.
double isa_density(double altitude_m, double temperature_offset_k = 0.0) noexcept;

/// The density evaluate() uses at state x in `env` (Evaluation::density, kg/m^3): ISA at the
/// altitude -z plus the temperature offset when env.density_from_altitude, else
/// env.density_kg_m3 (the expression evaluate() computes; a test holds them equal bit for bit).
double air_density(const Environment& env, const State& x) noexcept;

/// Rotation earth (NED) -> body for Euler angles (Z-Y-X: psi, theta, phi).
Mat3 earth_to_body(double phi, double theta, double psi) noexcept;

}  // namespace heliwake::model
