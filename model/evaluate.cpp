#include "model/evaluate.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <span>

#include "model/fp_check.hpp"

namespace heliwake::model {

double isa_density(double altitude_m, double temperature_offset_k) noexcept {
  // ISA troposphere (ICAO Doc 7488): T = T0 - L h, p = p0 (T_std/T0)^(g/(R L)); the offset shifts
  // the temperature at constant pressure.
  constexpr double T0 = 288.15, L = 0.0065, p0 = 101325.0, R = 287.05287, g0 = 9.80665;
  const double T_std = T0 - L * altitude_m;
  const double p = p0 * std::pow(T_std / T0, g0 / (R * L));
  return p / (R * (T_std + temperature_offset_k));
}

double air_density(const Environment& env, const State& x) noexcept {
  return env.density_from_altitude ? isa_density(-x[sx::z], env.temperature_offset_k)
                                   : env.density_kg_m3;
}

Mat3 earth_to_body(double phi, double theta, double psi) noexcept {
  const double cf = std::cos(phi), sf = std::sin(phi);
  const double ct = std::cos(theta), st = std::sin(theta);
  const double cp = std::cos(psi), sp = std::sin(psi);
  Mat3 R;
  R << ct * cp, ct * sp, -st,                                   //
      sf * st * cp - cf * sp, sf * st * sp + cf * cp, sf * ct,  //
      cf * st * cp + sf * sp, cf * st * sp - sf * cp, cf * ct;
  return R;
}

namespace {

Mat3 skew(const Vec3& r) {
  Mat3 S;
  S << 0, -r.z(), r.y(), r.z(), 0, -r.x(), -r.y(), r.x(), 0;
  return S;
}

// Loads of one rotor mapped to body axes about the cg.
Loads rotor_body_loads(const RotorParams& rotor, const RotorLoads& l) {
  Loads out;
  out.force_B = rotor.R_HB.transpose() * l.force_H;
  out.moment_B =
      rotor.mirror * (rotor.R_HB.transpose() * l.moment_H) + rotor.hub_B.cross(out.force_B);
  return out;
}

// Blend of two load sets: (1 - w) free + w wake.
Loads blend(const Loads& free, const Loads& wake, double w) {
  Loads out;
  out.force_B = (1.0 - w) * free.force_B + w * wake.force_B;
  out.moment_B = (1.0 - w) * free.moment_B + w * wake.moment_B;
  return out;
}

RotorLoads blend(const RotorLoads& a, const RotorLoads& b, double w) {
  RotorLoads o = a;
  o.force_H = (1.0 - w) * a.force_H + w * b.force_H;
  o.moment_H = (1.0 - w) * a.moment_H + w * b.moment_H;
  o.aero_moment_H = (1.0 - w) * a.aero_moment_H + w * b.aero_moment_H;
  o.thrust = (1.0 - w) * a.thrust + w * b.thrust;
  o.torque = (1.0 - w) * a.torque + w * b.torque;
  o.power = (1.0 - w) * a.power + w * b.power;
  o.ct = (1.0 - w) * a.ct + w * b.ct;
  o.c_roll = (1.0 - w) * a.c_roll + w * b.c_roll;
  o.c_pitch = (1.0 - w) * a.c_pitch + w * b.c_pitch;
  o.mu = (1.0 - w) * a.mu + w * b.mu;
  o.mu_z = (1.0 - w) * a.mu_z + w * b.mu_z;
  return o;
}

// Body -> TPP transform (x aft, y right, z up) from the TPP's upward normal and the shaft's
// forward reference.
TppTransform tpp_transform(const RotorParams& mr, const Vec3& normal_B) {
  TppTransform t;
  const Vec3 aft = -mr.R_HB.row(0).transpose();
  const Vec3 x = (aft - aft.dot(normal_B) * normal_B).normalized();
  t.R_TB.row(0) = x;
  t.R_TB.row(1) = normal_B.cross(x);
  t.R_TB.row(2) = normal_B;
  t.hub_B = mr.hub_B;
  return t;
}

// The wake's frame and flow at a state: TPP transform from the flapping, air velocity at the hub,
// disc induced velocity v_i0 = lambda0 Omega R (shared by evaluate and wake_transport_delays).
struct WakeFrame {
  TppTransform tpp;
  WakeFlow flow;
};
WakeFrame wake_frame(const RotorParams& mr, const FlapState& flap, double lambda0,
                     const Vec3& v_air_B, const Vec3& omega_B) {
  WakeFrame w;
  w.tpp = tpp_transform(mr, mr.R_HB.transpose() * tpp_normal_H(flap));
  const Vec3 hub_air_T = w.tpp.R_TB * (v_air_B + omega_B.cross(mr.hub_B));
  w.flow = wake_flow_from_air_velocity(mr.radius, lambda0 * mr.tip_speed, -hub_air_T);
  return w;
}

// Mass matrix of the coupled body and flap accelerations y = [v_dot, omega_dot, beta_ddot]
// (constant: depends on the aircraft only; see evaluate_impl).
Eigen::Matrix<double, 9, 9> coupled_mass_matrix(const Aircraft& ac) {
  const RotorParams& mr = ac.main_rotor;
  const double S_over_I = mr.blade_first_moment / mr.flap_inertia;
  const Vec3 e_B = mr.R_HB.row(2).transpose();
  const double Nb_S = mr.blade_count * mr.blade_first_moment;
  Eigen::Matrix<double, 9, 9> M = Eigen::Matrix<double, 9, 9>::Zero();
  M.block<3, 3>(0, 0) = ac.mass * Mat3::Identity();
  M.block<3, 1>(0, 6) = -Nb_S * e_B;
  M.block<3, 3>(3, 3) = ac.inertia;
  M.block<3, 1>(3, 6) = -mr.hub_B.cross(Nb_S * e_B);
  // Row 6: omega_dot x r = -[r]x omega_dot.
  M.block<1, 3>(6, 0) = -S_over_I * e_B.transpose();
  M.block<1, 3>(6, 3) = S_over_I * e_B.transpose() * skew(mr.hub_B);
  M(6, 6) = 1.0;
  // Rows 7, 8: q_dot_H and p_dot_H are rows of det(R) R omega_dot (R = R_rates_HB, the map of
  // the hub rates: hub_motion).
  M.block<1, 3>(7, 3) = -mr.mirror * mr.R_rates_HB.row(1);
  M(7, 7) = 1.0;
  M.block<1, 3>(8, 3) = -mr.mirror * mr.R_rates_HB.row(0);
  M(8, 8) = 1.0;
  return M;
}

FlapState flap_of(const State& x) {
  return FlapState{x[sx::beta0],     x[sx::beta1c],     x[sx::beta1s],
                   x[sx::beta0_dot], x[sx::beta1c_dot], x[sx::beta1s_dot]};
}

}  // namespace

double total_power(const Aircraft& ac, double main_rotor_w, double tail_rotor_w) noexcept {
  return (main_rotor_w + tail_rotor_w) / ac.power_losses.transmission_efficiency +
         ac.power_losses.accessory_power;
}

Loads drag_item_loads(const Aircraft& ac, const Vec3& v_air_B, const Vec3& omega_B,
                      double density) noexcept {
  Loads out;
  for (const DragItem& item : ac.drag_items) {
    const Vec3 v = v_air_B + omega_B.cross(item.point_B);
    const Vec3 f = -0.5 * density * item.area * v.norm() * v;
    out.force_B += f;
    out.moment_B += item.point_B.cross(f);
  }
  return out;
}

HubMotion hub_motion(const RotorParams& rotor, const Vec3& v_air_B, const Vec3& omega_B,
                     double density) noexcept {
  HubMotion h;
  h.velocity_H = rotor.R_HB * (v_air_B + omega_B.cross(rotor.hub_B));
  h.omega_H = rotor.mirror * (rotor.R_rates_HB * omega_B);
  h.density = density;
  return h;
}

namespace {
// Stage names for Evaluation::non_finite_source (string literals: the fault record keeps them).
constexpr std::array<const char*, kComponentCount> kLoadStage{
    "main-rotor loads",           "tail-rotor loads",        "cabin segment loads",
    "cowlings segment loads",     "tail_boom segment loads", "horizontal_tail surface loads",
    "vertical_fin surface loads", "drag_items loads"};
constexpr std::array<const char*, kWakeTargetCount> kWakeStage{
    "wake factor and induced velocity (ht)", "wake factor and induced velocity (vf)",
    "wake factor and induced velocity (tr)", "wake factor and induced velocity (tb)",
    "wake factor and induced velocity (cw)"};

bool finite_loads(const Loads& l) noexcept {
  return l.force_B.allFinite() && l.moment_B.allFinite();
}

// Whether some wake-affected target is active: the wake is built only then (or for the detail).
bool wake_needed(const Aircraft& ac, const WakeActivation& activation) noexcept {
  for (int t = 0; t < kWakeTargetCount; ++t) {
    const auto ts = static_cast<std::size_t>(t);
    if (activation.a[ts] > 0.0 &&
        ac.wake_affected[static_cast<std::size_t>(kWakeTargetComponent[ts])])
      return true;
  }
  return false;
}
}  // namespace

namespace {
// Records the first model stage whose output is not finite (model/fp_check.hpp).
void note_finite(Evaluation& ev, bool finite, const char* stage) noexcept {
  if (!finite && ev.non_finite_source == nullptr) ev.non_finite_source = stage;
}

// Stage 0: the flight state the loads see.
struct FlightState {
  double rho = 0.0;
  Mat3 R_BE = Mat3::Identity();
  Vec3 omega_B = Vec3::Zero(), v_B = Vec3::Zero();
  Vec3 v_air_B = Vec3::Zero();  ///< velocity of the cg through the air
};
FlightState flight_state(const State& x, const Environment& env) noexcept {
  FlightState s;
  s.omega_B = Vec3(x[sx::p], x[sx::q], x[sx::r]);
  s.v_B = Vec3(x[sx::u], x[sx::v], x[sx::w]);
  s.R_BE = earth_to_body(x[sx::phi], x[sx::theta], x[sx::psi]);
  s.rho = air_density(env, x);
  const Vec3 wind_B = env.wind_in_body ? env.wind_B : Vec3(s.R_BE * env.wind_E);
  s.v_air_B = s.v_B - wind_B;
  return s;
}

// Stage 1: main-rotor loads and inflow dynamics.
struct MainRotorStage {
  HubMotion hub;
  FlapState flap;
  RotorLoads loads;
  InflowState inflow_dot;
  InflowDiagnostics diag;
};
MainRotorStage main_rotor_stage(const Aircraft& ac, const State& x, const Controls& u,
                                const FlightState& fs, EvaluationDetail* detail,
                                Evaluation& ev) noexcept {
  const RotorParams& mr = ac.main_rotor;
  MainRotorStage s;
  s.hub = hub_motion(mr, fs.v_air_B, fs.omega_B, fs.rho);
  s.flap = flap_of(x);
  const InflowState inflow{x[sx::lambda0], x[sx::lambda1c], x[sx::lambda1s]};
  const BladePitch pitch{u[cu::theta0], u[cu::theta1c], u[cu::theta1s]};
  s.loads = rotor_loads(mr, s.hub, s.flap, inflow, pitch,
                        detail != nullptr ? detail->main_rotor_elements.data() : nullptr);
  ev.components[static_cast<int>(Component::main_rotor)].loads = rotor_body_loads(mr, s.loads);
  note_finite(ev,
              s.loads.force_H.allFinite() && s.loads.moment_H.allFinite() &&
                  std::isfinite(s.loads.flap_m0) && std::isfinite(s.loads.flap_m1c) &&
                  std::isfinite(s.loads.flap_m1s),
              kLoadStage[static_cast<int>(Component::main_rotor)]);
  s.inflow_dot = inflow_derivative(ac.inflow_model, mr, s.loads, inflow, s.hub, &s.diag);
  note_finite(ev,
              std::isfinite(s.inflow_dot.lambda0) && std::isfinite(s.inflow_dot.lambda1c) &&
                  std::isfinite(s.inflow_dot.lambda1s),
              "main-rotor inflow derivative");
  return s;
}

// Stage 2: the wake's blend weight w = a * f and induced velocity (body axes) per target (paper
// §2; DESIGN.md §3.4). Built only when some wake-affected target is active, or for
// evaluate_detail(); otherwise every weight is zero.
struct WakeBlend {
  std::array<double, kWakeTargetCount> weight{};
  std::array<Vec3, kWakeTargetCount> induced_B{};
};
WakeBlend wake_blend(const Aircraft& ac, const State& x, const WakeActivation& activation,
                     const FlightState& fs, const FlapState& flap, EvaluationScratch* scratch,
                     EvaluationDetail* detail, Evaluation& ev) noexcept {
  WakeBlend out;
  if (!wake_needed(ac, activation) && detail == nullptr) return out;
  const RotorParams& mr = ac.main_rotor;
  const WakeFrame frame = wake_frame(mr, flap, x[sx::lambda0], fs.v_air_B, fs.omega_B);
  const TppTransform& tpp = frame.tpp;
  // The wake is built in the caller's scratch (evaluation loops keep one: zeroing a fresh
  // 50 kB per call was 2 % of a wake-on evaluation). build_wake overwrites every field it
  // reads back (count, step, the valid stations), so the scratch's history does not matter.
  WakeGeometry& delayed_wake = scratch->delayed_wake;
  WakeGeometry& current_wake = detail != nullptr ? detail->wake : scratch->wake;
  build_wake(frame.flow, ac.wake.options, current_wake);
  // With a transport delay each target sees the wake of its own (delayed) inflow.
  for (int t = 0; t < kWakeTargetCount; ++t) {
    const auto ts = static_cast<std::size_t>(t);
    const Component comp = kWakeTargetComponent[ts];
    const bool affected = ac.wake_affected[static_cast<std::size_t>(comp)];
    const bool active = affected && activation.a[ts] > 0.0;
    if (!active && detail == nullptr) continue;
    WakeFlow flow = frame.flow;
    const WakeGeometry* wake_ptr = &current_wake;
    if (activation.wake_lambda0) {
      flow.v_i0 = (*activation.wake_lambda0)[ts] * mr.tip_speed;
      build_wake(flow, ac.wake.options, delayed_wake);
      wake_ptr = &delayed_wake;
    }
    const WakeGeometry& wake = *wake_ptr;
    std::span<WakeTriangleDetail> tri;
    if (detail != nullptr) {
      detail->triangles[ts].resize(wake_target_elements(ac.wake, t));
      tri = detail->triangles[ts];
    }
    const Vec3 p_T = tpp.R_TB * (ac.wake.reference_B[ts] - tpp.hub_B);
    double f = 0.0;
    Vec3 induced_T = Vec3::Zero();
    switch (ac.wake.interference.model) {
      case InterferenceModel::paper:
        f = target_wake_factor(wake, ac.wake, t, tpp, tri);
        induced_T = wake.induced_velocity_T(p_T);
        break;
      case InterferenceModel::immersed:
        // evaluate_detail still shows the paper's per-triangle geometry; the factor is 1.
        if (detail != nullptr) (void)target_wake_factor(wake, ac.wake, t, tpp, tri);
        f = 1.0;
        induced_T = Vec3(0.0, 0.0, -2.0 * flow.v_i0);
        break;
      case InterferenceModel::helisim:
        if (detail != nullptr) (void)target_wake_factor(wake, ac.wake, t, tpp, tri);
        if (static_cast<WakeTarget>(t) == WakeTarget::ht) {
          const double k =
              helisim_downwash_ratio(flow, p_T, ac.wake.interference.helisim_downwash_ratio);
          f = k > 0.0 ? 1.0 : 0.0;
          induced_T = Vec3(0.0, 0.0, -k * flow.v_i0);
        }
        break;
    }
    out.induced_B[ts] = tpp.R_TB.transpose() * induced_T;
    if (detail != nullptr) {
      detail->factor[ts] = f;
      detail->induced_B[ts] = out.induced_B[ts];
    }
    auto& result = ev.components[static_cast<std::size_t>(comp)];
    result.factor = f;
    result.induced_B = out.induced_B[ts];
    out.weight[ts] = active ? std::clamp(activation.a[ts], 0.0, 1.0) * f : 0.0;
    note_finite(ev, std::isfinite(f) && out.induced_B[ts].allFinite(), kWakeStage[ts]);
  }
  if (detail != nullptr) detail->tpp = tpp;
  return out;
}

// Stage 3: tail rotor (rigid blades, uniform inflow); in the wake its hub sees the induced
// velocity.
struct TailRotorStage {
  RotorLoads loads;
  double inflow_dot = 0.0;
};
TailRotorStage tail_rotor_stage(const Aircraft& ac, const State& x, const Controls& u,
                                const FlightState& fs, const WakeBlend& wb,
                                EvaluationDetail* detail, Evaluation& ev) noexcept {
  const RotorParams& tr = ac.tail_rotor;
  const InflowState inflow{x[sx::lambda0_tr], 0.0, 0.0};
  const BladePitch pitch{u[cu::theta0_tr], 0.0, 0.0};
  // A target wholly in the wake with full activation (w == 1) needs only its wake-side loads:
  // (1 - 1) F_free + 1 F_wake is F_wake exactly, so the free-side evaluation is skipped on the
  // hot path (evaluate_detail still computes it: its per-element data are the free side's).
  const HubMotion hub = hub_motion(tr, fs.v_air_B, fs.omega_B, fs.rho);
  const auto t = static_cast<std::size_t>(WakeTarget::tr);
  const double w = wb.weight[t];
  TailRotorStage s;
  if (w < 1.0 || detail != nullptr)
    s.loads = rotor_loads(tr, hub, FlapState{}, inflow, pitch,
                          detail != nullptr ? detail->tail_rotor_elements.data() : nullptr);
  HubMotion hub_used = hub;
  if (w > 0.0) {
    const HubMotion hub_wake = hub_motion(tr, fs.v_air_B - wb.induced_B[t], fs.omega_B, fs.rho);
    const RotorLoads wake_loads = rotor_loads(tr, hub_wake, FlapState{}, inflow, pitch);
    if (w < 1.0) {
      s.loads = blend(s.loads, wake_loads, w);
      hub_used.velocity_H = (1.0 - w) * hub.velocity_H + w * hub_wake.velocity_H;
    } else {
      s.loads = wake_loads;
      hub_used.velocity_H = hub_wake.velocity_H;
    }
  }
  auto& result = ev.components[static_cast<int>(Component::tail_rotor)];
  result.loads = rotor_body_loads(tr, s.loads);
  note_finite(ev, finite_loads(result.loads), kLoadStage[static_cast<int>(Component::tail_rotor)]);
  s.inflow_dot = uniform_inflow_derivative(tr, s.loads, x[sx::lambda0_tr], hub_used);
  note_finite(ev, std::isfinite(s.inflow_dot), "tail-rotor inflow derivative");
  return s;
}

// Stage 4: the airframe. Fuselage segments and lifting surfaces, each in its local flow, wake
// targets blended; drag items (hub, landing gear; not wake targets).
void airframe_stage(const Aircraft& ac, const FlightState& fs, const WakeBlend& wb,
                    Evaluation& ev) noexcept {
  auto target_of = [](Component c) -> int {
    for (int t = 0; t < kWakeTargetCount; ++t)
      if (kWakeTargetComponent[static_cast<std::size_t>(t)] == c) return t;
    return -1;
  };
  // Loads of one part in its local flow, blended with its wake-side loads by the target weight.
  auto blended = [&](Component id, const Vec3& ref_B, auto&& loads_at) {
    const Vec3 v_local = fs.v_air_B + fs.omega_B.cross(ref_B);
    const int t = target_of(id);
    const double w = t >= 0 ? wb.weight[static_cast<std::size_t>(t)] : 0.0;
    Loads loads;
    if (w > 0.0) {
      const Loads wake = loads_at(v_local - wb.induced_B[static_cast<std::size_t>(t)]);
      loads = w < 1.0 ? blend(loads_at(v_local), wake, w) : wake;
    } else {
      loads = loads_at(v_local);
    }
    ev.components[static_cast<std::size_t>(id)].loads = loads;
    note_finite(ev, finite_loads(loads), kLoadStage[static_cast<std::size_t>(id)]);
  };
  for (const BodySegment& seg : ac.segments)
    blended(seg.id, seg.ref_B, [&](const Vec3& v) { return segment_loads(seg, v, fs.rho); });
  for (const LiftingSurface& surf : ac.surfaces)
    blended(surf.id, surf.ref_B, [&](const Vec3& v) { return surface_loads(surf, v, fs.rho); });
  const Loads items = drag_item_loads(ac, fs.v_air_B, fs.omega_B, fs.rho);
  ev.components[static_cast<int>(Component::drag_items)].loads = items;
  note_finite(ev, finite_loads(items), kLoadStage[static_cast<int>(Component::drag_items)]);
}

// Stage 5: totals, the coupled body and flap accelerations and the kinematics.
// Unknowns y = [v_dot (3), omega_dot (3), beta_ddot (3)]:
//   m v_dot - Nb S_beta e_B beta0_ddot                        = F - m omega x v
//   I omega_dot - r_hub x (Nb S_beta e_B) beta0_ddot          = M - omega x I omega
//   beta0_ddot - (S/I_b) e_H^T R (v_dot + omega_dot x r_hub)  = Omega^2 [m0 - lb2 beta0]
//                                + (S/I_b)(e_H^T R (omega x v + omega x (omega x r_hub)) - g_z)
//   beta1c_ddot - qdot_H = Omega^2 [m1c - (lb2 - 1) beta1c] - 2 Omega beta1s_dot + 2 Omega p_H
//   beta1s_ddot - pdot_H = Omega^2 [m1s - (lb2 - 1) beta1s] + 2 Omega beta1c_dot - 2 Omega q_H
// (e_H = z_H, e_B = R^T z_H: the collective blade inertia acts down the shaft.)
void coupled_accelerations(const Aircraft& ac, const State& x, const FlightState& fs,
                           const MainRotorStage& mrs, double tr_inflow_dot,
                           Evaluation& ev) noexcept {
  const double phi = x[sx::phi], theta = x[sx::theta];
  const Vec3& omega_B = fs.omega_B;
  const Vec3& v_B = fs.v_B;
  const Vec3 g_B = ac.gravity * Vec3(-std::sin(theta), std::sin(phi) * std::cos(theta),
                                     std::cos(phi) * std::cos(theta));
  ev.gravity.force_B = ac.mass * g_B;
  ev.total = ev.gravity;
  for (const auto& c : ev.components) ev.total += c.loads;

  const RotorParams& mr = ac.main_rotor;
  const FlapState& flap = mrs.flap;
  const double Om = mr.omega, Om2 = Om * Om;
  const double lb2 = mr.lambda_beta_sq;
  const double S_over_I = mr.blade_first_moment / mr.flap_inertia;
  const Vec3 e_B = mr.R_HB.row(2).transpose();
  const Vec3 omega_H = mrs.hub.omega_H;

  const Eigen::Matrix<double, 9, 9> M = coupled_mass_matrix(ac);
  Eigen::Matrix<double, 9, 1> rhs;
  rhs.segment<3>(0) = ev.total.force_B - ac.mass * omega_B.cross(v_B);
  rhs.segment<3>(3) = ev.total.moment_B - omega_B.cross(ac.inertia * omega_B);
  const double a_known_z = e_B.dot(omega_B.cross(v_B) + omega_B.cross(omega_B.cross(mr.hub_B)));
  const double g_z = e_B.dot(g_B);
  rhs(6) = Om2 * (mrs.loads.flap_m0 - lb2 * flap.beta0) + S_over_I * (a_known_z - g_z);
  rhs(7) = Om2 * (mrs.loads.flap_m1c - (lb2 - 1.0) * flap.beta1c) - 2.0 * Om * flap.beta1s_dot +
           2.0 * Om * omega_H.x();
  rhs(8) = Om2 * (mrs.loads.flap_m1s - (lb2 - 1.0) * flap.beta1s) + 2.0 * Om * flap.beta1c_dot -
           2.0 * Om * omega_H.y();
  const Eigen::Matrix<double, 9, 1> acc = M.partialPivLu().solve(rhs);
  note_finite(ev, acc.allFinite(), "body and flap accelerations (coupled 9x9 solve)");

  // Kinematics.
  const double cf = std::cos(phi), sf = std::sin(phi), ct = std::cos(theta), tt = std::tan(theta);
  State& xd = ev.x_dot;
  xd[sx::phi] = omega_B.x() + (omega_B.y() * sf + omega_B.z() * cf) * tt;
  xd[sx::theta] = omega_B.y() * cf - omega_B.z() * sf;
  xd[sx::psi] = (omega_B.y() * sf + omega_B.z() * cf) / ct;
  xd.segment<3>(sx::p) = acc.segment<3>(3);
  xd.segment<3>(sx::u) = acc.segment<3>(0);
  xd.segment<3>(sx::x) = fs.R_BE.transpose() * v_B;
  xd[sx::beta0] = flap.beta0_dot;
  xd[sx::beta1c] = flap.beta1c_dot;
  xd[sx::beta1s] = flap.beta1s_dot;
  xd[sx::beta0_dot] = acc(6);
  xd[sx::beta1c_dot] = acc(7);
  xd[sx::beta1s_dot] = acc(8);
  xd[sx::lambda0] = mrs.inflow_dot.lambda0;
  xd[sx::lambda1c] = mrs.inflow_dot.lambda1c;
  xd[sx::lambda1s] = mrs.inflow_dot.lambda1s;
  xd[sx::lambda0_tr] = tr_inflow_dot;
}

RotorSummary rotor_summary(const RotorLoads& l) noexcept {
  RotorSummary s;
  s.thrust_n = l.thrust;
  s.torque_nm = l.torque;
  s.power_w = l.power;
  s.ct = l.ct;
  s.mu = l.mu;
  s.mu_z = l.mu_z;
  return s;
}

// The model as named stages: flight state, main rotor (loads and inflow), wake blend, tail
// rotor, airframe, coupled accelerations and kinematics, summaries. `scratch` may be null only
// when the wake is not built (wake_needed false, no detail).
Evaluation evaluate_impl(const Aircraft& ac, const State& x, const Controls& u,
                         const Environment& env, const WakeActivation& activation,
                         EvaluationScratch* scratch, EvaluationDetail* detail) noexcept {
  Evaluation ev;
  note_finite(ev, x.allFinite(), "input state");
  note_finite(ev, u.allFinite(), "input controls");
  const FlightState fs = flight_state(x, env);
  ev.density = fs.rho;
  const MainRotorStage mrs = main_rotor_stage(ac, x, u, fs, detail, ev);
  const WakeBlend wb = wake_blend(ac, x, activation, fs, mrs.flap, scratch, detail, ev);
  const TailRotorStage trs = tail_rotor_stage(ac, x, u, fs, wb, detail, ev);
  airframe_stage(ac, fs, wb, ev);
  coupled_accelerations(ac, x, fs, mrs, trs.inflow_dot, ev);

  // Summaries.
  ev.main_rotor = rotor_summary(mrs.loads);
  ev.main_rotor_flap_moments = {mrs.loads.flap_m0, mrs.loads.flap_m1c, mrs.loads.flap_m1s};
  ev.tail_rotor = rotor_summary(trs.loads);
  ev.total_power_w = total_power(ac, ev.main_rotor.power_w, ev.tail_rotor.power_w);
  ev.main_rotor.skew_rad = mrs.diag.skew;
  ev.main_rotor.v_total = mrs.diag.v_total;
  ev.main_rotor.v_mass = mrs.diag.v_mass;
  ev.main_rotor.tpp_normal_B = ac.main_rotor.R_HB.transpose() * tpp_normal_H(mrs.flap);
  if (detail != nullptr) detail->main_rotor_inflow = mrs.diag;
  note_finite(ev, ev.x_dot.allFinite(), "kinematics");
  if (ev.non_finite_source != nullptr && fp_check_enabled())
    record_fp_fault(ev.non_finite_source, x, u);
  return ev;
}
}  // namespace

Evaluation evaluate(const Aircraft& ac, const State& x, const Controls& u, const Environment& env,
                    const WakeActivation& activation, EvaluationScratch& scratch) noexcept {
  return evaluate_impl(ac, x, u, env, activation, &scratch, nullptr);
}

Evaluation evaluate(const Aircraft& ac, const State& x, const Controls& u, const Environment& env,
                    const WakeActivation& activation) noexcept {
  if (!wake_needed(ac, activation))
    return evaluate_impl(ac, x, u, env, activation, nullptr, nullptr);
  EvaluationScratch scratch;
  return evaluate_impl(ac, x, u, env, activation, &scratch, nullptr);
}

Evaluation evaluate_detail(const Aircraft& ac, const State& x, const Controls& u,
                           const Environment& env, const WakeActivation& activation,
                           EvaluationDetail& detail) {
  detail.main_rotor_elements.resize(ac.main_rotor.azimuth_cos.size() *
                                    ac.main_rotor.radial_x.size());
  detail.tail_rotor_elements.resize(ac.tail_rotor.azimuth_cos.size() *
                                    ac.tail_rotor.radial_x.size());
  EvaluationScratch scratch;  // its delayed wake (the current one is the detail's)
  return evaluate_impl(ac, x, u, env, activation, &scratch, &detail);
}

std::array<State, kAccelerationPartCount> acceleration_parts(const Aircraft& ac, const State& x,
                                                             const Evaluation& ev) noexcept {
  // Right-hand sides of the coupled system of evaluate_impl, one column per part.
  const RotorParams& mr = ac.main_rotor;
  const double Om = mr.omega, Om2 = Om * Om;
  const double lb2 = mr.lambda_beta_sq;
  const double S_over_I = mr.blade_first_moment / mr.flap_inertia;
  const Vec3 e_B = mr.R_HB.row(2).transpose();
  const double phi = x[sx::phi], theta = x[sx::theta];
  const Vec3 omega_B(x[sx::p], x[sx::q], x[sx::r]);
  const Vec3 v_B(x[sx::u], x[sx::v], x[sx::w]);
  const Vec3 omega_H = hub_motion(mr, Vec3::Zero(), omega_B, 0.0).omega_H;  // as evaluate_impl
  const FlapState flap = flap_of(x);
  Eigen::Matrix<double, 9, kAccelerationPartCount> rhs =
      Eigen::Matrix<double, 9, kAccelerationPartCount>::Zero();
  for (int c = 0; c < kComponentCount; ++c) {
    const Loads& l = ev.components[static_cast<std::size_t>(c)].loads;
    rhs.block<3, 1>(0, c) = l.force_B;
    rhs.block<3, 1>(3, c) = l.moment_B;
  }
  const int mr_part = static_cast<int>(Component::main_rotor);
  rhs(6, mr_part) = Om2 * ev.main_rotor_flap_moments[0];
  rhs(7, mr_part) = Om2 * ev.main_rotor_flap_moments[1];
  rhs(8, mr_part) = Om2 * ev.main_rotor_flap_moments[2];
  // The loads-free part: gravity, inertial terms, flap spring, Coriolis and hub acceleration.
  const int k = kComponentCount;
  const Vec3 g_B = ac.gravity * Vec3(-std::sin(theta), std::sin(phi) * std::cos(theta),
                                     std::cos(phi) * std::cos(theta));
  rhs.block<3, 1>(0, k) = ac.mass * g_B - ac.mass * omega_B.cross(v_B);
  rhs.block<3, 1>(3, k) = -omega_B.cross(ac.inertia * omega_B);
  const double a_known_z = e_B.dot(omega_B.cross(v_B) + omega_B.cross(omega_B.cross(mr.hub_B)));
  rhs(6, k) = -Om2 * lb2 * flap.beta0 + S_over_I * (a_known_z - e_B.dot(g_B));
  rhs(7, k) =
      -Om2 * (lb2 - 1.0) * flap.beta1c - 2.0 * Om * flap.beta1s_dot + 2.0 * Om * omega_H.x();
  rhs(8, k) =
      -Om2 * (lb2 - 1.0) * flap.beta1s + 2.0 * Om * flap.beta1c_dot - 2.0 * Om * omega_H.y();
  const Eigen::Matrix<double, 9, kAccelerationPartCount> acc =
      coupled_mass_matrix(ac).partialPivLu().solve(rhs);

  std::array<State, kAccelerationPartCount> parts{};
  for (int c = 0; c < kAccelerationPartCount; ++c) {
    State& xd = parts[static_cast<std::size_t>(c)];
    xd.setZero();
    xd.segment<3>(sx::p) = acc.block<3, 1>(3, c);
    xd.segment<3>(sx::u) = acc.block<3, 1>(0, c);
  }
  // Euler-angle kinematics (as evaluate_impl): no load enters them.
  const double cf = std::cos(phi), sf = std::sin(phi), ct = std::cos(theta), tt = std::tan(theta);
  State& kin = parts[static_cast<std::size_t>(k)];
  kin[sx::phi] = omega_B.x() + (omega_B.y() * sf + omega_B.z() * cf) * tt;
  kin[sx::theta] = omega_B.y() * cf - omega_B.z() * sf;
  kin[sx::psi] = (omega_B.y() * sf + omega_B.z() * cf) / ct;
  return parts;
}

std::array<double, kWakeTargetCount> wake_transport_delays(const Aircraft& ac, const State& x,
                                                           const Environment& env) noexcept {
  const Vec3 omega_B(x[sx::p], x[sx::q], x[sx::r]);
  const Vec3 v_B(x[sx::u], x[sx::v], x[sx::w]);
  const Vec3 wind_B = env.wind_in_body
                          ? env.wind_B
                          : Vec3(earth_to_body(x[sx::phi], x[sx::theta], x[sx::psi]) * env.wind_E);
  const RotorParams& mr = ac.main_rotor;
  const WakeFrame frame = wake_frame(mr, flap_of(x), x[sx::lambda0], v_B - wind_B, omega_B);
  WakeGeometry wake;
  build_wake(frame.flow, ac.wake.options, wake);
  std::array<double, kWakeTargetCount> tau{};
  for (std::size_t t = 0; t < tau.size(); ++t)
    tau[t] = wake_transport_time(frame.flow, wake, -frame.tpp.to_tpp(ac.wake.reference_B[t]).z());
  return tau;
}

}  // namespace heliwake::model
