// Tests of linearize/condense and linearize/linear_model: quasi-static condensation, state
// removal, frequency responses, JSON round trip and the Padfield derivative table.

#include "linearize/condense.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <complex>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

#include "linearize/linear_model.hpp"
#include "linearize/test_support.hpp"

namespace hl = heliwake::linearize;

namespace {

using heliwake::test::Rng;
using heliwake::test::same_bits;

double rel_err(const Eigen::MatrixXd& est, const Eigen::MatrixXd& ref) {
  return (est - ref).lpNorm<Eigen::Infinity>() / ref.lpNorm<Eigen::Infinity>();
}

using heliwake::test::kFast;
using heliwake::test::kSlow;
using heliwake::test::two_time_scale;

}  // namespace

// ---------------------------------------------------------------------------------------------
// Condensation

TEST(Condense, ReducedMatricesEqualReequilibratedJacobians) {
  const hl::LinearModel full = two_time_scale(40.0);
  const hl::CondenseResult res = hl::condense(full, {5, 1, 4});  // any order
  ASSERT_EQ(res.kept, kSlow);
  ASSERT_EQ(res.fast, kFast);
  const hl::LinearModel& red = res.model;

  // Independent reference: for each unit slow perturbation (or unit input), solve
  // A_ff x_f = -(A_fs x_s + B_f u) for the re-equilibrated fast states with a different
  // factorisation (Householder QR) and evaluate the slow equations and outputs.
  Eigen::MatrixXd a_ff(3, 3);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) a_ff(i, j) = full.A(kFast[i], kFast[j]);
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(a_ff);
  auto respond = [&](const Eigen::VectorXd& x_s, const Eigen::VectorXd& u, Eigen::VectorXd& xs_dot,
                     Eigen::VectorXd& y) {
    Eigen::VectorXd x = Eigen::VectorXd::Zero(7);
    for (int i = 0; i < 4; ++i) x(kSlow[i]) = x_s(i);
    Eigen::VectorXd rhs(3);
    for (int i = 0; i < 3; ++i) rhs(i) = -(full.A.row(kFast[i]) * x + full.B.row(kFast[i]) * u)(0);
    const Eigen::VectorXd x_f = qr.solve(rhs);
    for (int i = 0; i < 3; ++i) x(kFast[i]) = x_f(i);
    const Eigen::VectorXd xdot = full.A * x + full.B * u;
    xs_dot.resize(4);
    for (int i = 0; i < 4; ++i) xs_dot(i) = xdot(kSlow[i]);
    y = full.C * x + full.D * u;
  };
  Eigen::MatrixXd a_ref(4, 4), b_ref(4, 2), c_ref(3, 4), d_ref(3, 2);
  Eigen::VectorXd xs_dot, y;
  for (int j = 0; j < 4; ++j) {
    respond(Eigen::VectorXd::Unit(4, j), Eigen::VectorXd::Zero(2), xs_dot, y);
    a_ref.col(j) = xs_dot;
    c_ref.col(j) = y;
  }
  for (int k = 0; k < 2; ++k) {
    respond(Eigen::VectorXd::Zero(4), Eigen::VectorXd::Unit(2, k), xs_dot, y);
    b_ref.col(k) = xs_dot;
    d_ref.col(k) = y;
  }
  // Tolerance 1e-10: two different backward-stable solves of a cond ~10 system, entries O(100).
  EXPECT_LT(rel_err(red.A, a_ref), 1e-10);
  EXPECT_LT(rel_err(red.B, b_ref), 1e-10);
  EXPECT_LT(rel_err(red.C, c_ref), 1e-10);
  EXPECT_LT(rel_err(red.D, d_ref), 1e-10);

  // Metadata follows the kept states; inputs and outputs are unchanged.
  EXPECT_EQ(red.states.names(), (std::vector<std::string>{"x0", "x2", "x3", "x6"}));
  EXPECT_EQ(red.outputs, full.outputs);
  EXPECT_EQ(red.inputs, full.inputs);
  ASSERT_EQ(red.x0.size(), 4);
  EXPECT_EQ(red.x0(1), full.x0(2));
  ASSERT_EQ(red.state_fits.size(), 4u);
  EXPECT_EQ(red.state_fits[3].amplitude, full.state_fits[6].amplitude);
  EXPECT_EQ(red.state_amplitudes(2), full.state_amplitudes(3));
  EXPECT_GT(res.condition_estimate, 1.0);
  EXPECT_LT(res.condition_estimate, 100.0);
}

TEST(Condense, DcGainsOfFullAndReducedModelsAgree) {
  const hl::LinearModel full = two_time_scale(40.0);
  const hl::CondenseResult res = hl::condense(full, kFast);
  const Eigen::MatrixXd g_full = hl::dc_gain(full);
  const Eigen::MatrixXd g_red = hl::dc_gain(res.model);
  // Residualisation preserves the static gain exactly; tolerance 1e-10 covers the solves.
  EXPECT_LT(rel_err(g_red, g_full), 1e-10);
  // Cross-check dc_gain against the definition -C A^-1 B + D with an explicit inverse.
  const Eigen::MatrixXd g_def = full.D - full.C * full.A.inverse() * full.B;
  EXPECT_LT(rel_err(g_full, g_def), 1e-10);
  // And the frequency response at a very low frequency approaches it.
  const Eigen::MatrixXcd h = hl::frequency_response(full, 1e-9);
  EXPECT_LT((h.real() - g_full).lpNorm<Eigen::Infinity>(), 1e-6);  // O(omega) imaginary drift
}

TEST(Condense, TimeScaleSeparationAndFrequencyMismatch) {
  const hl::CondenseResult weak = hl::condense(two_time_scale(10.0), kFast);
  const hl::CondenseResult strong = hl::condense(two_time_scale(1000.0), kFast);
  // min |eig(A_ff)| scales with the fast rate; the reduced dynamics stay O(1) to O(10).
  EXPECT_GT(strong.time_scale_separation, 10.0 * weak.time_scale_separation);
  EXPECT_GT(strong.time_scale_separation, 10.0);
  // Independent evaluation of the definition for the strong case.
  const hl::LinearModel full = two_time_scale(1000.0);
  Eigen::MatrixXd a_ff(3, 3);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) a_ff(i, j) = full.A(kFast[i], kFast[j]);
  const double fmin = Eigen::EigenSolver<Eigen::MatrixXd>(a_ff).eigenvalues().cwiseAbs().minCoeff();
  const double smax =
      Eigen::EigenSolver<Eigen::MatrixXd>(strong.model.A).eigenvalues().cwiseAbs().maxCoeff();
  EXPECT_NEAR(strong.time_scale_separation, fmin / smax, 1e-12 * fmin / smax);  // same algorithm
  // The quasi-static error shrinks like omega / |lambda_fast|.
  EXPECT_LT(strong.mismatch.value, 0.05);
  EXPECT_LT(strong.mismatch.value, weak.mismatch.value / 10.0);
  EXPECT_GE(strong.mismatch.omega, 0.01);
  EXPECT_LE(strong.mismatch.omega, 10.0);
  EXPECT_GE(strong.mismatch.output, 0);
  EXPECT_GE(strong.mismatch.input, 0);
  // A model compared with itself has no mismatch.
  EXPECT_EQ(hl::frequency_mismatch(full, full).value, 0.0);
}

TEST(Condense, MismatchesForSeveralFloorsEqualOnePassEach) {
  // frequency_mismatches shares one set of responses between the floors; each entry must be
  // exactly what a pass of its own gives (same arithmetic, so bitwise), and condense's
  // peak-normalised measure is the relative_floor = 1 one.
  const hl::LinearModel full = two_time_scale(30.0);
  const hl::CondenseResult r = hl::condense(full, kFast);
  hl::CondenseOptions o;
  const std::vector<double> floors = {1e-6, 1e-2, 1.0};
  const std::vector<hl::FrequencyMismatch> all = hl::frequency_mismatches(full, r.model, o, floors);
  ASSERT_EQ(all.size(), floors.size());
  for (std::size_t k = 0; k < floors.size(); ++k) {
    o.relative_floor = floors[k];
    const hl::FrequencyMismatch one = hl::frequency_mismatch(full, r.model, o);
    EXPECT_EQ(all[k].value, one.value) << floors[k];
    EXPECT_EQ(all[k].omega, one.omega) << floors[k];
    EXPECT_EQ(all[k].output, one.output) << floors[k];
    EXPECT_EQ(all[k].input, one.input) << floors[k];
  }
  // A higher floor can only lower a relative error.
  EXPECT_GE(all[0].value, all[1].value);
  EXPECT_GE(all[1].value, all[2].value);
  EXPECT_GT(all[2].value, 0.0);
  EXPECT_EQ(r.mismatch.value, all[0].value);
  EXPECT_EQ(r.peak_mismatch.value, all[2].value);
  EXPECT_EQ(r.peak_mismatch.omega, all[2].omega);
}

TEST(Condense, FrequencyResponseOfFirstOrderSystem) {
  hl::LinearModel m;
  m.A = Eigen::MatrixXd::Constant(1, 1, -2.0);
  m.B = Eigen::MatrixXd::Constant(1, 1, 3.0);
  m.C = Eigen::MatrixXd::Constant(1, 1, 0.5);
  m.D = Eigen::MatrixXd::Constant(1, 1, 0.25);
  m.x0 = Eigen::VectorXd::Zero(1);
  m.u0 = Eigen::VectorXd::Zero(1);
  for (double w : {0.01, 1.0, 7.0}) {
    const std::complex<double> exact = 0.5 * 3.0 / std::complex<double>(2.0, w) + 0.25;
    EXPECT_LT(std::abs(hl::frequency_response(m, w)(0, 0) - exact), 1e-15);  // a few roundings
  }
}

TEST(Condense, SingularFastBlockThrowsClearError) {
  hl::LinearModel m = two_time_scale(40.0);
  for (int j = 0; j < 7; ++j) m.A(kFast[1], j) = 0.0;  // fast state 4 has no dynamics
  try {
    hl::condense(m, kFast);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("singular"), std::string::npos) << msg;
    EXPECT_NE(msg.find("x4"), std::string::npos) << msg;
  }
}

TEST(Condense, RejectsBadIndices) {
  const hl::LinearModel m = two_time_scale(40.0);
  EXPECT_THROW(hl::condense(m, {1, 7}), std::invalid_argument);
  EXPECT_THROW(hl::condense(m, {1, 1}), std::invalid_argument);
  EXPECT_THROW(hl::condense(m, {-1}), std::invalid_argument);
  EXPECT_THROW(hl::condense(m, {0, 1, 2, 3, 4, 5, 6}), std::invalid_argument);
  const hl::CondenseResult none = hl::condense(m, {});
  EXPECT_TRUE(same_bits(none.model.A, m.A));
}

// ---------------------------------------------------------------------------------------------
// remove_states

TEST(RemoveStates, ExactRemovalOfDecoupledState) {
  hl::LinearModel m = two_time_scale(40.0);
  m.C = Eigen::MatrixXd::Identity(7, 7);  // outputs = states
  m.D = Eigen::MatrixXd::Zero(7, 2);
  m.outputs = m.states;
  for (int i = 0; i < 7; ++i)
    if (i != 3) m.A(i, 3) = 0.0;  // only state 3's own row depends on it: dropped, not checked
  const hl::RemovalResult r = hl::remove_states(m, {3});
  EXPECT_EQ(r.max_abs_column_entry, 0.0);
  EXPECT_EQ(r.max_abs_output_entry, 0.0);
  EXPECT_EQ(r.kept, (std::vector<int>{0, 1, 2, 4, 5, 6}));
  ASSERT_EQ(r.model.state_count(), 6);
  EXPECT_EQ(r.model.A(3, 4), m.A(4, 5));
  EXPECT_EQ(r.model.B(2, 1), m.B(2, 1));
  EXPECT_EQ(r.model.B(3, 1), m.B(4, 1));
  // The output that observed only x3 is dropped with it.
  EXPECT_EQ(r.model.output_count(), 6);
  EXPECT_EQ(r.model.outputs, r.model.states);
  EXPECT_TRUE(same_bits(r.model.C, Eigen::MatrixXd::Identity(6, 6)));
  // Removing an exactly decoupled state leaves the response unchanged (up to the dropped output).
  EXPECT_NO_THROW(hl::remove_states(m, {3}, 0.0));
}

TEST(RemoveStates, DetectsNonZeroColumn) {
  hl::LinearModel m = two_time_scale(40.0);
  for (int i = 0; i < 7; ++i) m.A(i, 2) = 0.0;
  m.A(6, 2) = -0.125;  // kept row 6 depends on removed state 2
  m.A(2, 2) = 99.0;    // own row: ignored
  const hl::RemovalResult r = hl::remove_states(m, {2});
  EXPECT_EQ(r.max_abs_column_entry, 0.125);
  EXPECT_EQ(r.worst_row, 6);
  EXPECT_EQ(r.worst_column, 2);
  EXPECT_GT(r.max_abs_output_entry, 0.0);  // C is dense here: kept outputs see x2
  try {
    hl::remove_states(m, {2}, 1e-3);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("x2"), std::string::npos) << msg;
    EXPECT_NE(msg.find("0.125"), std::string::npos) << msg;
  }
  EXPECT_THROW(hl::remove_states(m, {9}), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------------
// Padfield derivative names

TEST(Padfield, NamesValuesAndUnits) {
  hl::LinearModel m;
  m.A.resize(8, 8);
  m.B.resize(8, 4);
  for (int i = 0; i < 8; ++i) {
    for (int j = 0; j < 8; ++j) m.A(i, j) = 10.0 * i + j;
    for (int k = 0; k < 4; ++k) m.B(i, k) = -(10.0 * i + k);
  }
  m.C = Eigen::MatrixXd::Identity(8, 8);
  m.D = Eigen::MatrixXd::Zero(8, 4);
  m.x0 = Eigen::VectorXd::Zero(8);
  m.u0 = Eigen::VectorXd::Zero(4);
  m.states = hl::state_layout({"phi", "theta", "p", "q", "r", "u", "v", "w"});
  m.inputs = hl::input_layout({"theta0", "theta1s", "theta1c", "theta0_tr"});
  const std::vector<hl::Derivative> d = hl::padfield_derivatives(m);
  ASSERT_EQ(d.size(), 60u);
  auto find = [&](const std::string& name) -> const hl::Derivative& {
    for (const hl::Derivative& x : d)
      if (x.name == name) return x;
    throw std::out_of_range(name);
  };
  // Fixed order: first and last of each block.
  EXPECT_EQ(d[0].name, "X_u");
  EXPECT_EQ(d[1].name, "X_v");
  EXPECT_EQ(d[5].name, "X_r");
  EXPECT_EQ(d[6].name, "Y_u");
  EXPECT_EQ(d[35].name, "N_r");
  EXPECT_EQ(d[36].name, "X_theta0");
  EXPECT_EQ(d[59].name, "N_theta0_tr");
  // Rows: u', v', w' = 5, 6, 7 -> X, Y, Z; p', q', r' = 2, 3, 4 -> L, M, N. Raw A entries.
  EXPECT_EQ(find("X_u").value, m.A(5, 5));
  EXPECT_EQ(find("X_w").value, m.A(5, 7));
  EXPECT_EQ(find("X_q").value, m.A(5, 3));  // includes the kinematic -W_e by convention
  EXPECT_EQ(find("Z_w").value, m.A(7, 7));
  EXPECT_EQ(find("M_q").value, m.A(3, 3));
  EXPECT_EQ(find("M_u").value, m.A(3, 5));
  EXPECT_EQ(find("M_w").value, m.A(3, 7));
  EXPECT_EQ(find("L_p").value, m.A(2, 2));
  EXPECT_EQ(find("L_v").value, m.A(2, 6));
  EXPECT_EQ(find("N_v").value, m.A(4, 6));
  EXPECT_EQ(find("N_r").value, m.A(4, 4));
  EXPECT_EQ(find("Y_v").value, m.A(6, 6));
  EXPECT_EQ(find("Z_theta0").value, m.B(7, 0));
  EXPECT_EQ(find("M_theta1s").value, m.B(3, 1));
  EXPECT_EQ(find("L_theta1c").value, m.B(2, 2));
  EXPECT_EQ(find("N_theta0_tr").value, m.B(4, 3));
  // Units.
  EXPECT_EQ(find("X_u").unit, "1/s");
  EXPECT_EQ(find("M_q").unit, "1/s");
  EXPECT_EQ(find("X_q").unit, "m/(s rad)");
  EXPECT_EQ(find("M_w").unit, "rad/(m s)");
  EXPECT_EQ(find("Z_theta0").unit, "m/(s^2 rad)");
  EXPECT_EQ(find("N_theta0_tr").unit, "1/s^2");
  // Names must match the required order when present.
  hl::LinearModel swapped = m;
  swapped.states = m.states.select({0, 1, 2, 3, 4, 6, 5, 7});
  EXPECT_THROW(hl::padfield_derivatives(swapped), std::invalid_argument);
  hl::LinearModel unnamed = m;
  unnamed.states = {};
  unnamed.inputs = {};
  EXPECT_EQ(hl::padfield_derivatives(unnamed).size(), 60u);
  hl::LinearModel wrong = two_time_scale(40.0);
  EXPECT_THROW(hl::padfield_derivatives(wrong), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------------
// Perturbation -> model -> condensation chain on a linear two-time-scale f.

TEST(Condense, ChainFromPerturbation) {
  const hl::LinearModel ref = two_time_scale(40.0);
  const hl::Dynamics f = [&](const Eigen::VectorXd& x, const Eigen::VectorXd& u,
                             Eigen::VectorXd& xdot) { xdot = ref.A * x + ref.B * u; };
  hl::PerturbOptions o;
  o.state_amplitudes = Eigen::VectorXd::Constant(7, 0.5);
  o.input_amplitudes = Eigen::VectorXd::Constant(2, 0.5);
  const hl::LinearModel m = hl::make_linear_model(hl::perturb(f, ref.x0, ref.u0, o));
  EXPECT_EQ(m.method, "region");
  EXPECT_EQ(m.ladder_nodes, 4);
  EXPECT_LT(rel_err(m.A, ref.A), 1e-12);  // linear f: rounding only
  const hl::CondenseResult c = hl::condense(m, kFast);
  EXPECT_EQ(c.model.output_count(), 7);  // C = I: fast outputs report their quasi-static values
  EXPECT_LT(rel_err(hl::dc_gain(c.model), hl::dc_gain(m)), 1e-10);
}
