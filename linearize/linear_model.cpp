#include "linearize/linear_model.hpp"

#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

namespace heliwake::linearize {

namespace {

void check_list(std::size_t size, Eigen::Index expected, const char* what) {
  if (size != 0 && size != static_cast<std::size_t>(expected)) {
    throw std::invalid_argument(std::string("LinearModel: ") + what + " has " +
                                std::to_string(size) + " entries, expected " +
                                std::to_string(expected) + " (or none)");
  }
}

void check_shape(const Eigen::MatrixXd& m, Eigen::Index rows, Eigen::Index cols, const char* what) {
  if (m.rows() != rows || m.cols() != cols) {
    throw std::invalid_argument(std::string("LinearModel: ") + what + " is " +
                                std::to_string(m.rows()) + "x" + std::to_string(m.cols()) +
                                ", expected " + std::to_string(rows) + "x" + std::to_string(cols));
  }
}

}  // namespace

void validate(const LinearModel& m) {
  const Eigen::Index nx = m.A.rows();
  const Eigen::Index nu = m.B.cols();
  const Eigen::Index ny = m.C.rows();
  check_shape(m.A, nx, nx, "A");
  check_shape(m.B, nx, nu, "B");
  check_shape(m.C, ny, nx, "C");
  check_shape(m.D, ny, nu, "D");
  if (m.x0.size() != nx || m.u0.size() != nu) {
    throw std::invalid_argument("LinearModel: operating point has " + std::to_string(m.x0.size()) +
                                " states and " + std::to_string(m.u0.size()) +
                                " inputs, expected " + std::to_string(nx) + " and " +
                                std::to_string(nu));
  }
  check_list(m.states.size(), nx, "states");
  check_list(m.inputs.size(), nu, "inputs");
  check_list(m.outputs.size(), ny, "outputs");
  check_list(static_cast<std::size_t>(m.state_amplitudes.size()), nx, "state_amplitudes");
  check_list(static_cast<std::size_t>(m.input_amplitudes.size()), nu, "input_amplitudes");
  check_list(m.state_fits.size(), nx, "state_fits");
  check_list(m.input_fits.size(), nu, "input_fits");
}

LinearModel make_linear_model(const PerturbResult& r, Layout states, Layout inputs) {
  LinearModel m;
  const Eigen::Index nx = r.A.rows();
  m.A = r.A;
  m.B = r.B;
  m.C = Eigen::MatrixXd::Identity(nx, nx);
  m.D = Eigen::MatrixXd::Zero(nx, r.B.cols());
  m.outputs = states;
  m.states = std::move(states);
  m.inputs = std::move(inputs);
  m.x0 = r.x0;
  m.u0 = r.u0;
  m.method = to_string(r.method);
  m.ladder_nodes = r.nodes;
  m.state_amplitudes = r.state_amplitudes;
  m.input_amplitudes = r.input_amplitudes;
  m.state_fits = r.state_fits;
  m.input_fits = r.input_fits;
  validate(m);
  return m;
}

std::vector<Derivative> padfield_derivatives(const LinearModel& m) {
  validate(m);
  static const std::array<const char*, 8> kStates{"phi", "theta", "p", "q", "r", "u", "v", "w"};
  static const std::array<const char*, 4> kInputs{"theta0", "theta1s", "theta1c", "theta0_tr"};
  if (m.state_count() != 8 || m.input_count() != 4) {
    throw std::invalid_argument(
        "padfield_derivatives: need 8 states {phi, theta, p, q, r, u, v, w} "
        "and 4 inputs {theta0, theta1s, theta1c, theta0_tr}, got " +
        std::to_string(m.state_count()) + " states and " + std::to_string(m.input_count()) +
        " inputs");
  }
  // A layout that names its variables must be the table rows of that order.
  const bool named_states = !m.states.names().empty();
  for (std::size_t i = 0; named_states && i < m.states.size(); ++i) {
    const Variable& v = m.states[i];
    if (!v.is_state() || v.table_index != model::kFlightMechanicsStates[i]) {
      throw std::invalid_argument("padfield_derivatives: state " + std::to_string(i) + " is '" +
                                  v.name + "', expected '" + kStates[i] +
                                  "' (order {phi, theta, p, q, r, u, v, w})");
    }
  }
  const bool named_inputs = !m.inputs.names().empty();
  for (std::size_t i = 0; named_inputs && i < m.inputs.size(); ++i) {
    const Variable& v = m.inputs[i];
    if (!v.is_control() || v.table_index != static_cast<int>(i)) {
      throw std::invalid_argument("padfield_derivatives: input " + std::to_string(i) + " is '" +
                                  v.name + "', expected '" + kInputs[i] +
                                  "' (order {theta0, theta1s, theta1c, theta0_tr})");
    }
  }

  // Row (equation) letter and index in the state vector; force rows first.
  struct Row {
    const char* letter;
    Eigen::Index index;
    bool force;
  };
  static const std::array<Row, 6> kRows{{{"X", 5, true},
                                         {"Y", 6, true},
                                         {"Z", 7, true},
                                         {"L", 2, false},
                                         {"M", 3, false},
                                         {"N", 4, false}}};
  struct Col {
    const char* suffix;
    Eigen::Index index;
    bool velocity;
  };
  static const std::array<Col, 6> kCols{{{"u", 5, true},
                                         {"v", 6, true},
                                         {"w", 7, true},
                                         {"p", 2, false},
                                         {"q", 3, false},
                                         {"r", 4, false}}};

  std::vector<Derivative> out;
  out.reserve(60);
  for (const Row& row : kRows) {
    for (const Col& col : kCols) {
      std::string unit;
      if (row.force)
        unit = col.velocity ? "1/s" : "m/(s rad)";
      else
        unit = col.velocity ? "rad/(m s)" : "1/s";
      out.push_back({std::string(row.letter) + "_" + col.suffix, m.A(row.index, col.index), unit});
    }
  }
  for (const Row& row : kRows) {
    for (Eigen::Index k = 0; k < 4; ++k) {
      out.push_back({std::string(row.letter) + "_" + kInputs[static_cast<std::size_t>(k)],
                     m.B(row.index, k), row.force ? "m/(s^2 rad)" : "1/s^2"});
    }
  }
  return out;
}

}  // namespace heliwake::linearize
