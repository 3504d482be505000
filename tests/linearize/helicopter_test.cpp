// Tests of linearize/helicopter: the Bo105 linearized about trims at hover and 40 kt (wake off).
// Region vs central as the amplitudes shrink, the condensation against re-equilibrating the rotor
// by Newton, DC gains, hover damping signs, mirror symmetry, exact decoupling of heading and
// position, determinism, and the amplitudes file.

#include "linearize/helicopter.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <memory>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "linearize/test_support.hpp"
#include "model/case_loader.hpp"
#include "model/json_reader.hpp"
#include "model/units.hpp"

namespace {

namespace hl = heliwake::linearize;
namespace model = heliwake::model;
namespace trim = heliwake::trim;
namespace sx = model::sx;
namespace cu = model::cu;

using heliwake::kDeg;
using heliwake::kKnot;

using heliwake::test::same_bits;

/// Worst entry of |actual - expected| / scale_i, with the per-row scale scale_i =
/// max(max_j |expected(i, j)| * column_size_j, floor); column_size_j is the size of variable j
/// (its amplitude), so the comparison is of f changes in each equation's own units, not of raw
/// entries in mixed units. Prints the worst entry on failure.
struct Worst {
  double value = 0.0;
  Eigen::Index row = -1, col = -1;
};
Worst scaled_error(const Eigen::MatrixXd& actual, const Eigen::MatrixXd& expected,
                   const Eigen::VectorXd& column_size, double floor = 1e-300) {
  Worst w;
  for (Eigen::Index i = 0; i < expected.rows(); ++i) {
    double scale = floor;
    for (Eigen::Index j = 0; j < expected.cols(); ++j)
      scale = std::max(scale, std::abs(expected(i, j)) * column_size(j));
    for (Eigen::Index j = 0; j < expected.cols(); ++j) {
      const double e = std::abs(actual(i, j) - expected(i, j)) * column_size(j) / scale;
      if (!(e <= w.value)) w = {e, i, j};
    }
  }
  return w;
}
std::string sci(double v) {
  std::ostringstream os;
  os.precision(3);
  os << v;
  return os.str();
}
std::string describe(const Worst& w, const Eigen::MatrixXd& actual,
                     const Eigen::MatrixXd& expected) {
  if (w.row < 0) return "no entries";
  return "worst scaled error " + sci(w.value) + " at (" + std::to_string(w.row) + ", " +
         std::to_string(w.col) + "): " + sci(actual(w.row, w.col)) + " vs " +
         sci(expected(w.row, w.col));
}

double derivative(const hl::HelicopterLinearization& lin, const std::string& name) {
  for (const auto& d : lin.derivatives)
    if (d.name == name) return d.value;
  ADD_FAILURE() << "no derivative " << name;
  return std::numeric_limits<double>::quiet_NaN();
}

/// Reduced-model amplitudes (paper order) and control amplitudes.
Eigen::VectorXd body_amplitudes(const hl::Amplitudes& a) {
  Eigen::VectorXd v(8);
  for (int k = 0; k < 8; ++k)
    v(k) = a.state[model::kFlightMechanicsStates[static_cast<std::size_t>(k)]];
  return v;
}

/// The Bo105 and its trims, shared by the suite (trimming is the slow part).
class Bo105 : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    aircraft_ = std::make_unique<model::Aircraft>(
        model::load_case(std::string(HELIWAKE_SOURCE_DIR) + "/cases/bo105.json"));
    trim::Trimmer trimmer(*aircraft_);
    std::vector<double> speeds{0.0, 10 * kKnot, 20 * kKnot, 30 * kKnot, 40 * kKnot};
    const auto sweep = trimmer.sweep(speeds, {}, model::WakeActivation::off());
    hover_ = std::make_unique<trim::TrimResult>(sweep.front());
    forward_ = std::make_unique<trim::TrimResult>(sweep.back());
  }
  static void TearDownTestSuite() {
    aircraft_.reset();
    hover_.reset();
    forward_.reset();
  }
  void SetUp() override {
    ASSERT_TRUE(hover_->converged) << hover_->message;
    ASSERT_TRUE(forward_->converged) << forward_->message;
  }
  static const model::Aircraft& ac() { return *aircraft_; }
  static const trim::TrimResult& hover() { return *hover_; }
  static const trim::TrimResult& forward() { return *forward_; }

  static hl::LinearizationOptions central(double fraction = 1e-3) {
    hl::LinearizationOptions o;
    o.method = hl::Method::central;
    o.central_step_fraction = fraction;
    return o;
  }

 private:
  static inline std::unique_ptr<model::Aircraft> aircraft_;
  static inline std::unique_ptr<trim::TrimResult> hover_, forward_;
};

TEST_F(Bo105, ModelsHaveTheStateTableNamesAndThePaperOrder) {
  const hl::HelicopterLinearization lin = hl::linearize_trim(ac(), forward());
  EXPECT_EQ(lin.full.A.rows(), 22);
  EXPECT_EQ(lin.full.B.cols(), 4);
  EXPECT_TRUE(same_bits(lin.full.C, Eigen::MatrixXd::Identity(22, 22)));
  EXPECT_EQ(lin.full.states[sx::beta1c_dot].name, "beta1c_dot");
  EXPECT_EQ(lin.full.states[sx::u].unit, "m/s");
  EXPECT_EQ(lin.full.inputs[cu::theta0_tr].name, "theta0_tr");
  EXPECT_EQ(lin.without_heading_position.A.rows(), 18);  // 22 minus psi, x, y, z
  EXPECT_EQ(lin.without_heading_position.output_count(), 18);
  const std::vector<std::string> paper{"phi", "theta", "p", "q", "r", "u", "v", "w"};
  EXPECT_EQ(lin.reduced.states.names(), paper);
  EXPECT_EQ(lin.reduced.outputs.names(), paper);
  EXPECT_TRUE(same_bits(lin.reduced.C, Eigen::MatrixXd::Identity(8, 8)));
  EXPECT_TRUE(same_bits(lin.reduced.D, Eigen::MatrixXd::Zero(8, 4)));

  // Descriptors. Every state of the 18-state model is the table row of its name, with that row's
  // unit and group and the kind the row's VariableKind and group give; its order is the table's
  // less psi, x, y, z.
  const hl::Layout& mid = lin.without_heading_position.states;
  ASSERT_EQ(mid.size(), 18u);
  int previous = -1;
  for (const hl::Variable& v : mid) {
    ASSERT_TRUE(v.is_state()) << v.name;
    const model::VariableInfo& row = model::kStateTable[static_cast<std::size_t>(v.table_index)];
    EXPECT_EQ(v.name, row.name);
    EXPECT_EQ(v.unit, row.unit) << v.name;
    EXPECT_EQ(v.group, row.group) << v.name;
    EXPECT_GT(v.table_index, previous) << v.name;
    previous = v.table_index;
    EXPECT_EQ(hl::is_rigid_body(v.kind), row.group == "rigid_body") << v.name;
    EXPECT_EQ(hl::is_fast(v.kind), row.group == "rotor" || row.group == "inflow") << v.name;
    switch (row.kind) {
      case model::VariableKind::angle:
        EXPECT_EQ(v.kind, hl::Kind::attitude) << v.name;
        break;
      case model::VariableKind::rate:
        EXPECT_EQ(v.kind, hl::Kind::rate) << v.name;
        break;
      case model::VariableKind::velocity:
        EXPECT_EQ(v.kind, hl::Kind::velocity) << v.name;
        break;
      case model::VariableKind::flap:
        EXPECT_EQ(v.kind, hl::Kind::flapping) << v.name;
        break;
      case model::VariableKind::flap_rate:
        EXPECT_EQ(v.kind, hl::Kind::flapping_rate) << v.name;
        break;
      case model::VariableKind::inflow:
        // The tail-rotor inflow is the one inflow state named for the tail rotor ("_tr").
        EXPECT_EQ(v.kind, v.name.ends_with("_tr") ? hl::Kind::inflow_tail : hl::Kind::inflow_main)
            << v.name;
        break;
      default:
        ADD_FAILURE() << v.name << ": not an 18-state kind";
    }
  }
  EXPECT_EQ(mid.find_state(sx::psi), -1);
  EXPECT_EQ(mid.positions(hl::is_fast).size(), model::kRotorStates.size());
  // The 8-state model's descriptors are the rigid-body subset of the 18, in the paper order.
  const std::vector<int> rigid = mid.positions(hl::is_rigid_body);
  ASSERT_EQ(rigid.size(), 8u);
  EXPECT_EQ(lin.reduced.states, mid.select(rigid));
  EXPECT_EQ(lin.reduced.states, hl::Layout::of_states({model::kFlightMechanicsStates.begin(),
                                                       model::kFlightMechanicsStates.end()}));
  EXPECT_EQ(lin.reduced.outputs, lin.reduced.states);
  EXPECT_EQ(lin.reduced.inputs, hl::Layout::all_controls());
  EXPECT_EQ(lin.full.states, hl::Layout::all_states());
  // The descriptors come back from the names and units (what a record file keeps).
  EXPECT_EQ(hl::Layout::from_names(mid.names(), mid.units(), /*controls=*/false, "test"), mid);
  EXPECT_EQ(hl::Layout::from_names(lin.without_heading_position.inputs.names(),
                                   lin.without_heading_position.inputs.units(),
                                   /*controls=*/true, "test"),
            lin.without_heading_position.inputs);
  EXPECT_EQ(lin.condensation.fast.size(), 10u);
  EXPECT_EQ(lin.derivatives.size(), 60u);
  // Reduced A entries are the derivative table's raw entries: M_q is A(q', q).
  EXPECT_EQ(derivative(lin, "M_q"), lin.reduced.A(3, 3));
  EXPECT_EQ(derivative(lin, "L_theta1c"), lin.reduced.B(2, cu::theta1c));
  // Region: 1 + 4 nodes x 26 variables; central: 1 + 2 x 26.
  EXPECT_EQ(lin.evaluations, 105);
  EXPECT_EQ(hl::linearize_trim(ac(), forward(), central()).evaluations, 53);
}

TEST_F(Bo105, FrozenEnvironmentReproducesTheTrimEvaluation) {
  // A trim in a wind, so that freezing the wind in body axes matters.
  trim::Trimmer trimmer(ac());
  trim::FlightCondition c;
  c.airspeed_m_s = 20 * kKnot;
  c.wind_E = model::Vec3(4.0, -3.0, 0.5);
  c.altitude_m = 500.0;
  const trim::TrimResult t = trimmer.solve(c, model::WakeActivation::off());
  ASSERT_TRUE(t.converged) << t.message;
  const model::Environment env = hl::frozen_environment(t.operating_point());
  EXPECT_FALSE(env.density_from_altitude);
  EXPECT_TRUE(env.wind_in_body);
  EXPECT_EQ(env.density_kg_m3, t.evaluation.density);
  const hl::HelicopterLinearization lin = hl::linearize_trim(ac(), t);
  // The frozen environment is the trim's environment at the trim point: same x_dot, bit for bit
  // (density and body wind are computed by the same operations).
  for (int i = 0; i < model::kStateCount; ++i) EXPECT_EQ(lin.f0[i], t.evaluation.x_dot[i]) << i;
  EXPECT_LT(lin.trim_residual, 1e-8);  // the trim tolerance is 1e-9 scaled

  // With the free environment a heading change would move the wind in body axes (and a height
  // change the density); frozen, those columns vanish exactly.
  model::State x = t.x;
  x[sx::psi] += 0.1;
  const model::State free_dot = model::evaluate(ac(), x, t.u, t.environment, t.activation).x_dot;
  const model::State frozen_dot = model::evaluate(ac(), x, t.u, env, t.activation).x_dot;
  EXPECT_GT(std::abs(free_dot[sx::u] - t.evaluation.x_dot[sx::u]), 1e-3);
  EXPECT_EQ(frozen_dot[sx::u], t.evaluation.x_dot[sx::u]);
  // Removed columns: the measure is exactly zero (tolerance of the brief: 1e-12 relative).
  EXPECT_LE(lin.decoupling.relative, 1e-12);
  EXPECT_EQ(lin.decoupling.removed, (std::vector<std::string>{"psi", "x", "y", "z"}));
  for (int j : {sx::psi, sx::x, sx::y, sx::z}) {
    for (int i = 0; i < model::kStateCount; ++i) {
      if (i == sx::x || i == sx::y || i == sx::z || i == sx::psi) continue;  // removed rows
      EXPECT_EQ(lin.full.A(i, j), 0.0)
          << lin.full.states[i].name << " / " << lin.full.states[j].name;
    }
  }
}

TEST_F(Bo105, SteadyTurnWithSideslipAndClimbLinearizesAboutATrueTrim) {
  // Beyond level flight (issue: more flight conditions): a climbing right turn with sideslip.
  // The heading rate is part of the trim, so the removed heading and position rows are not zero,
  // but the 18 kept equations are at equilibrium (trim bias below 1e-8, as in level flight) and
  // heading and position still do not feed back (exactly zero columns).
  trim::Trimmer trimmer(ac());
  trim::FlightCondition c;
  c.airspeed_m_s = 60 * kKnot;
  c.flight_path_rad = 3.0 * std::numbers::pi / 180.0;
  c.sideslip_rad = 5.0 * std::numbers::pi / 180.0;
  c.turn_rate_rad_s = 6.0 * std::numbers::pi / 180.0;
  for (const auto& a : {model::WakeActivation::off(), model::WakeActivation::all()}) {
    const trim::TrimResult t = trimmer.solve(c, a);
    ASSERT_TRUE(t.converged) << t.message;
    const hl::HelicopterLinearization lin = hl::linearize_trim(ac(), t);
    EXPECT_LT(lin.trim_residual, 1e-8);
    EXPECT_NEAR(lin.f0[sx::psi], c.turn_rate_rad_s, 1e-9);  // the heading rate is the turn rate
    EXPECT_LE(lin.decoupling.relative, 1e-12);
    EXPECT_EQ(lin.reduced.A.rows(), 8);
    EXPECT_TRUE(lin.reduced.A.allFinite());
  }
}

TEST_F(Bo105, RegionApproachesCentralAsTheAmplitudesShrink) {
  // 40 kt, wake off: a smooth point (no tables near a breakpoint, no reversed-flow onset).
  const hl::HelicopterLinearization ref = hl::linearize_trim(ac(), forward(), central());
  const hl::Amplitudes base = hl::Amplitudes::from_kinds();
  Eigen::VectorXd size(26);
  size << Eigen::VectorXd(base.state), Eigen::VectorXd(base.controls);
  Eigen::MatrixXd ref_ab(22, 26);
  ref_ab << ref.full.A, ref.full.B;
  std::vector<double> errors;
  for (double scale : {1.0, 0.1, 0.01, 0.001}) {
    hl::LinearizationOptions o;
    hl::KindAmplitudes k;
    for (auto kind :
         {model::VariableKind::angle, model::VariableKind::rate, model::VariableKind::velocity,
          model::VariableKind::position, model::VariableKind::flap, model::VariableKind::flap_rate,
          model::VariableKind::inflow, model::VariableKind::control})
      k.of(kind) *= scale;
    o.amplitudes = hl::Amplitudes::from_kinds(k);
    const hl::HelicopterLinearization lin = hl::linearize_trim(ac(), forward(), o);
    Eigen::MatrixXd ab(22, 26);
    ab << lin.full.A, lin.full.B;
    const Worst w = scaled_error(ab, ref_ab, size);
    errors.push_back(w.value);
    RecordProperty("scaled_error_scale_" + sci(scale), describe(w, ab, ref_ab));
  }
  // The region slope differs from the tangent by O(a^2) where f is smooth, but the airfoil tables
  // are linear between 0.5 deg breakpoints: while the ladder spans several breakpoints (a >~ 0.1
  // of the defaults for M_w through the tail's angle of attack) it sees their average slope, and
  // the O(a^2) convergence starts below that; between, the share of blade elements whose ladder
  // straddles a breakpoint falls only like a (about 10x per decade: the Bo105 case of issue 21
  // gains 72x from 1 to 0.01). So: monotone, and three decades gain at least 100 ...
  EXPECT_LE(errors[1], errors[0]);
  EXPECT_LE(errors[2], errors[1]);
  EXPECT_LT(errors[3], errors[0] / 100.0);
  // ... and at 1% of the default amplitudes the two agree to 1e-4 of each equation's scale (the
  // remaining O(a^2) term plus the central method's own O(h^2) error).
  EXPECT_LT(errors[2], 1e-4);
}

/// Jacobian of the 8 body equations when the 10 fast states are re-equilibrated (f_fast = 0,
/// solved by Newton) after each perturbation of a body state or control: central differences
/// with steps `step_fraction` times the amplitudes. Heading and position stay at trim.
struct QuasiStatic {
  Eigen::MatrixXd A, B;
};
QuasiStatic quasi_static_jacobian(const model::Aircraft& ac, const trim::TrimResult& t,
                                  const hl::HelicopterLinearization& lin, double step_fraction) {
  const model::Environment env = hl::frozen_environment(t.operating_point());
  Eigen::MatrixXd a_ff(10, 10);
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 10; ++j)
      a_ff(i, j) = lin.full.A(model::kRotorStates[static_cast<std::size_t>(i)],
                              model::kRotorStates[static_cast<std::size_t>(j)]);
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(a_ff);
  // Body equations at (x_s, u) with the rotor and inflow at equilibrium.
  auto body_rates = [&](model::State x, const model::Controls& u) {
    for (int it = 0; it < 30; ++it) {
      const model::State xd = model::evaluate(ac, x, u, env, t.activation).x_dot;
      Eigen::VectorXd r(10);
      for (int k = 0; k < 10; ++k) r(k) = xd[model::kRotorStates[static_cast<std::size_t>(k)]];
      const Eigen::VectorXd dx = lu.solve(r);  // chord Newton: A_ff at trim
      double worst = 0.0;
      for (int k = 0; k < 10; ++k) {
        const int s = model::kRotorStates[static_cast<std::size_t>(k)];
        x[s] -= dx(k);
        worst = std::max(worst, std::abs(dx(k)) / lin.amplitudes.state[s]);
      }
      if (worst < 1e-15) break;  // update below rounding of the fast states
    }
    const model::State xd = model::evaluate(ac, x, u, env, t.activation).x_dot;
    Eigen::VectorXd g(8);
    for (int k = 0; k < 8; ++k)
      g(k) = xd[model::kFlightMechanicsStates[static_cast<std::size_t>(k)]];
    return g;
  };
  QuasiStatic q{Eigen::MatrixXd(8, 8), Eigen::MatrixXd(8, 4)};
  for (int j = 0; j < 8; ++j) {
    const int s = model::kFlightMechanicsStates[static_cast<std::size_t>(j)];
    const double h = step_fraction * lin.amplitudes.state[s];
    model::State xp = t.x, xm = t.x;
    xp[s] += h;
    xm[s] -= h;
    q.A.col(j) = (body_rates(xp, t.u) - body_rates(xm, t.u)) / (xp[s] - xm[s]);
  }
  for (int k = 0; k < 4; ++k) {
    const double h = step_fraction * lin.amplitudes.controls[k];
    model::Controls up = t.u, um = t.u;
    up[k] += h;
    um[k] -= h;
    q.B.col(k) = (body_rates(t.x, up) - body_rates(t.x, um)) / (up[k] - um[k]);
  }
  return q;
}

TEST_F(Bo105, CondensationEqualsTheJacobianWithTheRotorReEquilibrated) {
  for (const trim::TrimResult* t : {&hover(), &forward()}) {
    // Steps 1e-4 of the amplitudes on both routes: truncation O(h^2) ~1e-8 of the equation
    // scales, rounding ~1e-12 (f ~ 1 evaluated to 1e-16 over h ~ 1e-4).
    const hl::HelicopterLinearization lin = hl::linearize_trim(ac(), *t, central(1e-4));
    const QuasiStatic q = quasi_static_jacobian(ac(), *t, lin, 1e-4);
    const Eigen::VectorXd xs = body_amplitudes(lin.amplitudes);
    const Eigen::VectorXd us = Eigen::VectorXd(lin.amplitudes.controls);
    // Both routes are central differences with the same steps, so they differ by their O(h^2)
    // truncation terms (different third derivatives; measured <= 7e-8 of each equation's scale)
    // plus the Newton residual, converged to rounding. 1e-6 leaves a margin of ~15 and still
    // catches any condensation error (a missing A_sf A_ff^-1 A_fs term changes entries by O(1)).
    const Worst wa = scaled_error(lin.reduced.A, q.A, xs, 1e-12);
    const Worst wb = scaled_error(lin.reduced.B, q.B, us, 1e-12);
    EXPECT_LT(wa.value, 1e-6) << t->condition.airspeed_m_s
                              << " m/s: " << describe(wa, lin.reduced.A, q.A);
    EXPECT_LT(wb.value, 1e-6) << t->condition.airspeed_m_s
                              << " m/s: " << describe(wb, lin.reduced.B, q.B);
    RecordProperty("quasi_static_error_A_" + sci(t->condition.airspeed_m_s),
                   describe(wa, lin.reduced.A, q.A));
    RecordProperty("quasi_static_error_B_" + sci(t->condition.airspeed_m_s),
                   describe(wb, lin.reduced.B, q.B));
  }
}

TEST_F(Bo105, DcGainsOfTheFullAndReducedModelsAgree) {
  for (const trim::TrimResult* t : {&hover(), &forward()}) {
    const hl::HelicopterLinearization lin = hl::linearize_trim(ac(), *t);
    const Eigen::MatrixXd full = hl::dc_gain(lin.without_heading_position);  // 18 x 4
    const Eigen::MatrixXd reduced = hl::dc_gain(lin.reduced);                // 8 x 4
    Eigen::MatrixXd full_body(8, 4);
    for (int k = 0; k < 8; ++k) {
      const int state = lin.reduced.states[static_cast<std::size_t>(k)].table_index;
      full_body.row(k) = full.row(lin.without_heading_position.outputs.find_state(state));
    }
    // The Schur complement is exact algebra: the two steady states differ only by rounding
    // amplified by the conditioning of A_ff (~3e3) and A_red (slow phugoid and spiral). Measured
    // ~1e-14 of each output's largest gain; 1e-11 allows a thousandfold worse conditioning.
    double worst = 0.0;
    for (int k = 0; k < 8; ++k) {
      const double scale = full_body.row(k).cwiseAbs().maxCoeff();
      for (int c = 0; c < 4; ++c) {
        worst = std::max(worst, std::abs(reduced(k, c) - full_body(k, c)) / scale);
        EXPECT_LE(std::abs(reduced(k, c) - full_body(k, c)), 1e-11 * scale)
            << lin.reduced.states[static_cast<std::size_t>(k)].name << " / "
            << lin.reduced.inputs[static_cast<std::size_t>(c)].name << ": " << reduced(k, c)
            << " vs " << full_body(k, c);
      }
    }
    RecordProperty("dc_gain_error_" + sci(t->condition.airspeed_m_s), sci(worst));
  }
}

TEST_F(Bo105, HoverDampingDerivativesAreNegative) {
  const hl::HelicopterLinearization lin = hl::linearize_trim(ac(), hover());
  // Physical signs (Padfield ch. 4): roll, pitch, heave and yaw damping.
  EXPECT_LT(derivative(lin, "L_p"), 0.0);
  EXPECT_LT(derivative(lin, "M_q"), 0.0);
  EXPECT_LT(derivative(lin, "Z_w"), 0.0);
  EXPECT_LT(derivative(lin, "N_r"), 0.0);
  // Speed stability: a forward gust flaps the disc back (M_u > 0) and the drag grows (X_u < 0).
  EXPECT_GT(derivative(lin, "M_u"), 0.0);
  EXPECT_LT(derivative(lin, "X_u"), 0.0);
  // A hingeless rotor residualised: fast roll subsidence, slower pitch (I_xx << I_yy).
  EXPECT_LT(derivative(lin, "L_p"), derivative(lin, "M_q"));
}

TEST_F(Bo105, MirroredAircraftFlipsTheCouplingTerms) {
  const model::Aircraft mir = model::mirrored(ac());
  trim::Trimmer trimmer(mir);
  const trim::TrimResult mt = trimmer.solve({}, model::WakeActivation::off());
  ASSERT_TRUE(mt.converged) << mt.message;
  const hl::HelicopterLinearization a = hl::linearize_trim(ac(), hover());
  const hl::HelicopterLinearization b = hl::linearize_trim(mir, mt);
  // Mirror in the x-z plane: phi, p, r, v change sign; the controls keep theirs (each rotor's
  // hub frame is mirrored with it, so theta1c still means "its" lateral cyclic).
  const Eigen::VectorXd s = (Eigen::VectorXd(8) << -1, 1, -1, 1, -1, 1, -1, 1).finished();
  const Eigen::MatrixXd sas = s.asDiagonal() * a.reduced.A * s.asDiagonal();
  const Eigen::MatrixXd sb = s.asDiagonal() * a.reduced.B;
  // The two trims are separate Ipopt solves converged to 1e-9 (scaled), so they may differ at
  // that level; times a sensitivity margin of 10 that bounds the difference of the linear models:
  // 1e-8 of each equation's scale (floor 1e-9 for the kinematic rows, whose entries are tiny).
  // Measured: 3e-14 (the Ipopt path is mirror-symmetric to rounding).
  const Eigen::VectorXd xs = body_amplitudes(a.amplitudes);
  const Worst wa = scaled_error(b.reduced.A, sas, xs, 1e-9);
  const Worst wb = scaled_error(b.reduced.B, sb, Eigen::VectorXd(a.amplitudes.controls), 1e-9);
  EXPECT_LT(wa.value, 1e-8) << describe(wa, b.reduced.A, sas);
  EXPECT_LT(wb.value, 1e-8) << describe(wb, b.reduced.B, sb);
  RecordProperty("mirror_error_A", describe(wa, b.reduced.A, sas));
  RecordProperty("mirror_error_B", describe(wb, b.reduced.B, sb));
  // The named hover couplings: significant, and of opposite sign in the mirror image.
  struct Entry {
    const char* what;
    double original, mirror;
  };
  const Entry entries[] = {
      {"A(p', u) = L_u", a.reduced.A(2, 5), b.reduced.A(2, 5)},
      {"A(q', v) = M_v", a.reduced.A(3, 6), b.reduced.A(3, 6)},
      {"A(q', p) = M_p", a.reduced.A(3, 2), b.reduced.A(3, 2)},
      {"B(p', theta1s) = L_theta1s", a.reduced.B(2, 1), b.reduced.B(2, 1)},
      {"B(r', theta0) = N_theta0 (torque reaction)", a.reduced.B(4, 0), b.reduced.B(4, 0)}};
  for (const Entry& e : entries) {
    EXPECT_GT(std::abs(e.original), 1e-3) << e.what << " is too small to test a sign";
    EXPECT_LT(e.original * e.mirror, 0.0) << e.what << ": " << e.original << " vs " << e.mirror;
  }
  // Direct terms keep their sign and value; so does the pitch response to lateral cyclic, which
  // is a longitudinal response to a control that keeps its sign.
  EXPECT_NEAR(b.reduced.A(2, 2), a.reduced.A(2, 2), 1e-8 * std::abs(a.reduced.A(2, 2)));  // L_p
  EXPECT_NEAR(b.reduced.A(3, 3), a.reduced.A(3, 3), 1e-8 * std::abs(a.reduced.A(3, 3)));  // M_q
}

TEST_F(Bo105, RepeatedRunsAreBitIdenticalAndLeaveTheInputsUntouched) {
  const trim::TrimResult copy = forward();
  for (hl::Method m : {hl::Method::region, hl::Method::central}) {
    hl::LinearizationOptions o;
    o.method = m;
    const hl::HelicopterLinearization a = hl::linearize_trim(ac(), forward(), o);
    const hl::HelicopterLinearization b = hl::linearize_trim(ac(), forward(), o);
    EXPECT_TRUE(same_bits(a.full.A, b.full.A));
    EXPECT_TRUE(same_bits(a.full.B, b.full.B));
    EXPECT_TRUE(same_bits(a.reduced.A, b.reduced.A));
    EXPECT_TRUE(same_bits(a.reduced.B, b.reduced.B));
    EXPECT_TRUE(same_bits(a.without_heading_position.A, b.without_heading_position.A));
    EXPECT_TRUE(same_bits(a.without_heading_position.B, b.without_heading_position.B));
    EXPECT_EQ(
        std::memcmp(&a.condensation.mismatch.value, &b.condensation.mismatch.value, sizeof(double)),
        0);
  }
  EXPECT_TRUE(same_bits(copy.x, forward().x));
  EXPECT_TRUE(same_bits(copy.u, forward().u));
  EXPECT_TRUE(same_bits(copy.evaluation.x_dot, forward().evaluation.x_dot));
  EXPECT_EQ(copy.environment.density_from_altitude, forward().environment.density_from_altitude);
  EXPECT_EQ(copy.environment.wind_in_body, forward().environment.wind_in_body);
}

TEST_F(Bo105, CentralStepsAreAFractionOfTheAmplitudes) {
  hl::LinearizationOptions o = central(1e-3);
  o.amplitudes.state[sx::u] = 2.0;
  const hl::HelicopterLinearization lin = hl::linearize_trim(ac(), forward(), o);
  EXPECT_EQ(lin.full.method, "central");
  EXPECT_EQ(lin.full.state_amplitudes(sx::u), 1e-3 * 2.0);
  EXPECT_EQ(lin.amplitudes.state[sx::u], 2.0);
  EXPECT_EQ(lin.reduced.state_amplitudes(5), 1e-3 * 2.0);  // u, paper order
  const hl::HelicopterLinearization region = hl::linearize_trim(ac(), forward());
  EXPECT_EQ(region.full.state_amplitudes(sx::p), 5.0 * kDeg);
  EXPECT_EQ(region.full.input_amplitudes(cu::theta0), 0.5 * kDeg);
}

TEST_F(Bo105, InvalidAmplitudesAndOptionsAreRejectedByName) {
  hl::LinearizationOptions o;
  o.amplitudes.state[sx::lambda1c] = 0.0;
  try {
    hl::linearize_trim(ac(), hover(), o);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("lambda1c"), std::string::npos) << e.what();
  }
  hl::LinearizationOptions c = central(0.0);
  EXPECT_THROW(hl::linearize_trim(ac(), hover(), c), std::invalid_argument);
  hl::LinearizationOptions n;
  n.nodes = 9;  // perturb() accepts 2..8
  EXPECT_THROW(hl::linearize_trim(ac(), hover(), n), std::invalid_argument);
}

}  // namespace
