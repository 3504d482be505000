#pragma once
// Case files: JSON -> CaseSpec (mirrors the file, file units) -> compile -> Aircraft (SI,
// radians, derived constants, tables, quadrature). STYLE.md 3-4: strict, all errors at once.

#include <array>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "model/aircraft.hpp"
#include "model/quadrature.hpp"  // gauss_legendre

namespace heliwake::model {

/// Airfoil description in a case file (lift slope, stall, drag polar, flat plate beyond stall).
struct AirfoilSpec {
  double lift_slope_per_rad = 0, zero_lift_angle_deg = 0, stall_angle_deg = 0;
  double drag_0 = 0, drag_2_per_rad2 = 0, flat_plate_normal_coefficient = 0;
};

/// A rotor as the case file gives it (file units: m, deg, rad/s, kg m^2).
struct RotorSpec {
  int blade_count = 2;
  double radius = 1, chord = 0.1, root_cutout = 0, twist_deg = 0, omega = 1, tip_loss = 1;
  double flap_inertia = 1, hub_stiffness = 0, first_moment = 0, induced_power_factor = 1;
  Vec3 hub = Vec3::Zero();
  AirfoilSpec airfoil;
  int radial_points = 8, tip_points = 2, azimuth_points = 24;
  double shaft_tilt_deg = 0, cant_deg = 0;
  bool rates_in_shaft_axes = true;  ///< main rotor: body rates projected on the tilted shaft axes
  bool shaft_rate_in_blade_velocity = true;  ///< main rotor: r_H adds to Omega at the blades
  double rotation_sign = 1;                  ///< right-handed about the positive-thrust axis
  double thrust_side = 1;                    ///< tail rotor: +1 thrust to the right
};

/// The fuselage fits and their split over the three segments, as the file gives them.
struct FuselageSpec {
  struct Segment {
    Vec3 reference_point_m = Vec3::Zero();
    std::array<double, 6> share{};  ///< of X, Y, Z, L, M, N
  };
  double reference_speed_m_s = 1, reference_density_kg_m3 = 1, fit_range_deg = 20,
         blend_width_deg = 15;
  /// Cubics in alpha (X, Z, M) or beta (Y, L, N), rad, N or N m at the reference speed; empty
  /// when the file's entry was invalid (reported).
  std::vector<double> x_force_n, y_force_n, z_force_n, roll_moment_n_m, pitch_moment_n_m,
      yaw_moment_n_m;
  double plan_area_m2 = 1, side_area_m2 = 1, crossflow_drag_coefficient = 1;
  std::array<Segment, 3> segments;  ///< cabin, cowlings, tail boom
};

/// A tail surface (horizontal tail, vertical fin) as the file gives it.
struct SurfaceSpec {
  double area_m2 = 0, incidence_deg = 0;
  Vec3 reference_point_m = Vec3::Zero();
  double side = 1;  ///< vertical fin: +1 side force to the right at positive incidence
  AirfoilSpec airfoil;
};

/// The wake group's meshing choices (the model options go straight to WakeOptions).
struct WakeSpec {
  double mesh_max_edge_m = 0.15;
  int disc_segments = 36, disc_rings = 4, disc_strips = 0, disc_chords = 0;
  std::array<std::vector<Vec3>, kWakeTargetCount> outlines;      ///< per wake target, m
  std::array<std::string, kWakeTargetCount> outline_path;        ///< JSON path, for mesh errors
  std::array<std::array<int, 2>, kWakeTargetCount> divisions{};  ///< quad mesh, 0: edge rule
};

/// A case file read and checked, before compilation: every field in the file's own units
/// (MuJoCo's spec -> compile split). Reading reports every violation of the file at once;
/// compiling adds the derived constants, tables, quadrature and wake meshes.
struct CaseSpec {
  std::string name, source_file;
  double mass_kg = 1, gravity_m_s2 = 9.80665;
  double ixx_kg_m2 = 1, iyy_kg_m2 = 1, izz_kg_m2 = 1, ixz_kg_m2 = 0;
  RotorSpec main_rotor, tail_rotor;
  InflowModel inflow_model = InflowModel::pitt_peters;
  FuselageSpec fuselage;
  SurfaceSpec horizontal_tail, vertical_fin;
  std::array<double, 4> control_min_deg{}, control_max_deg{};  ///< theta0, 1s, 1c, theta0_tr
  std::vector<DragItem> drag_items;                            ///< SI already (m^2, m)
  PowerLosses power_losses;                                    ///< SI already (W)
  InterferenceOptions interference;
  WakeOptions wake_options;
  std::array<bool, kComponentCount> wake_affected{};
  WakeSpec wake;
};

/// Options for building the compiled aircraft that are not in the file (test hooks).
struct CompileOptions {
  bool small_angle_rotor = false;
};

/// Reads and checks a case file into its spec. Throws InputError listing every violation.
CaseSpec read_case(const std::string& path);
/// The same for the text of a case file; `name` stands for the file name in the messages.
CaseSpec read_case_text(const std::string& json_text, const std::string& name);
/// The same for a parsed document (read_json_file / parse_json_text) named `path`.
CaseSpec read_case_document(const nlohmann::json& doc, const std::string& path);

/// Compiles a checked spec into the aircraft the model evaluates (SI, radians, tables,
/// quadrature, wake meshes). Throws InputError if a wake outline cannot be meshed.
Aircraft compile_case(const CaseSpec& spec, const CompileOptions& options = {});

/// Loads and compiles a case file: compile_case(read_case(path), options).
Aircraft load_case(const std::string& path, const CompileOptions& options = {});
/// compile_case(read_case_text(json_text, name), options) (the Python module's load_case_text).
Aircraft load_case_text(const std::string& json_text, const std::string& name,
                        const CompileOptions& options = {});

/// Builds an airfoil table over the full circle: linear lift and parabolic drag up to the stall
/// angle, flat-plate model beyond (normal force C_N, chordwise friction drag_0:
/// cl = (C_N - drag_0) sin a cos a, cd = C_N sin^2 a + drag_0 cos^2 a),
/// joined by a smoothstep blend over 10 degrees so the table is continuous (docs/model.md).
AirfoilTable build_airfoil(const AirfoilSpec& spec);

/// Mirror image of an aircraft in its x-z plane: every lateral offset, table and direction of
/// rotation reversed (S = diag(1, -1, 1)). Used by the symmetry tests and studies.
Aircraft mirrored(const Aircraft& aircraft);

}  // namespace heliwake::model
