#pragma once
// Compiled (runtime) aircraft parameters: SI units and radians, derived constants computed,
// tables and quadrature built. Produced once by the case compiler (model/case_loader.hpp) and
// then immutable; evaluate() only reads it.
//
// Frames (docs/model.md): body B (origin cg, x forward, y right, z down); the canonical hub
// frame H of each rotor (x "forward" reference, y, z down the shaft, opposite to positive
// thrust) in which the rotor always turns anticlockwise seen from -z_H (Padfield's convention).
// For a rotor turning the other way, H is the mirror image (det R_HB = -1): polar vectors map
// as v_H = R_HB v_B, axial vectors (rates, moments) as w_H = det(R_HB) R_HB w_B.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <string>
#include <vector>

#include "model/tables.hpp"

namespace heliwake::model {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

/// Airframe components whose loads are reported separately (and may be wake-affected).
enum class Component : int {
  main_rotor,
  tail_rotor,
  cabin,
  cowlings,
  tail_boom,
  horizontal_tail,
  vertical_fin,
  drag_items,  ///< flat-plate drag areas at points (rotor hub, landing gear): Aircraft::drag_items
  count
};
inline constexpr int kComponentCount = static_cast<int>(Component::count);
inline constexpr std::array<const char*, kComponentCount> kComponentNames{
    "main_rotor", "tail_rotor",      "cabin",        "cowlings",
    "tail_boom",  "horizontal_tail", "vertical_fin", "drag_items"};

/// Components the wake model can act on, in the paper's order (HT, VF, TR, TB, CW).
enum class WakeTarget : int { ht, vf, tr, tb, cw, count };
inline constexpr int kWakeTargetCount = static_cast<int>(WakeTarget::count);
inline constexpr std::array<const char*, kWakeTargetCount> kWakeTargetNames{"ht", "vf", "tr", "tb",
                                                                            "cw"};
/// The airframe component of each wake target.
inline constexpr std::array<Component, kWakeTargetCount> kWakeTargetComponent{
    Component::horizontal_tail, Component::vertical_fin, Component::tail_rotor,
    Component::tail_boom, Component::cowlings};

/// Lift and drag coefficients versus angle of attack over the full circle (channels cl, cd).
using AirfoilTable = PeriodicTable<2>;

/// Blade-element rotor (main or tail), rigid blades on a centre spring.
struct RotorParams {
  int blade_count = 0;
  double radius = 0.0;       ///< R, m
  double chord = 0.0;        ///< c, m
  double root_cutout = 0.0;  ///< x_root = r_root / R, -
  double twist = 0.0;        ///< theta_tw, rad (linear, root to tip)
  double omega = 0.0;        ///< rotor speed, rad/s (governed, constant)
  double tip_loss = 1.0;     ///< B: lift acts only on x <= B
  /// kappa: the inflow is kappa times what the momentum (Pitt-Peters) relation gives for the
  /// rotor's loads, with the same dynamics (model/inflow.hpp); induced power kappa T v_i. 1: none.
  double induced_power_factor = 1.0;
  bool flapping = true;             ///< false: rigid, unflapped blades (tail rotor)
  double flap_inertia = 0.0;        ///< I_beta about the hub, kg m^2
  double hub_stiffness = 0.0;       ///< K_beta, N m/rad (centre-spring model)
  double blade_first_moment = 0.0;  ///< S_beta = integral of m r dr, kg m
  // Derived constants.
  double solidity = 0.0;        ///< sigma = Nb c / (pi R)
  double lock_number = 0.0;     ///< gamma = rho0 a0 c R^4 / I_beta (rho0 = 1.225)
  double lambda_beta_sq = 1.0;  ///< 1 + K_beta / (I_beta Omega^2)
  double lift_slope = 0.0;      ///< a0 of the airfoil's linear range, 1/rad (for gamma, reports)
  double tip_speed = 0.0;       ///< Omega R, m/s
  double disc_area = 0.0;       ///< pi R^2, m^2
  // Geometry.
  Vec3 hub_B = Vec3::Zero();     ///< hub position relative to the cg, body axes, m
  Mat3 R_HB = Mat3::Identity();  ///< body -> canonical hub frame (rows: hub axes in body)
  double mirror = 1.0;           ///< det(R_HB): +1 or -1
  /// Body -> canonical hub frame for the body angular velocity (the rotor sees
  /// omega_H = mirror * R_rates_HB * omega_B). Equal to R_HB (the rates projected on the tilted
  /// shaft axes: p_H = p cos gs + r sin gs for a forward tilt gs, the rigid-body kinematics) unless
  /// the case sets main_rotor.rate_coupling_in_shaft_axes = "no": then R_HB without the shaft
  /// tilt (p_H = p, q_H = q, r_H = r), a modelling option for reproducing a formulation that
  /// feeds the body rates to the flapping unrotated (docs/validation.md, Helisim-reproduction
  /// case). Hub velocities always use R_HB.
  Mat3 R_rates_HB = Mat3::Identity();
  /// 1: the body rate about the shaft (omega_H.z) adds to the rotor speed in the blade-element
  /// velocities, the rigid-body kinematics (the rotor is governed relative to the airframe, so it
  /// turns at Omega - r_H through the air). 0: the blades see Omega alone, a modelling option
  /// (main_rotor.shaft_rate_in_blade_velocity = "no") for reproducing a formulation whose blade
  /// velocities carry no yaw-rate term (docs/validation.md, Helisim-reproduction case). The flap
  /// equations' inertial terms use Omega alone in either case (docs/model.md section 3).
  double shaft_rate_in_blade_velocity = 1.0;
  AirfoilTable airfoil;
  // Quadrature (built by the compiler): radial Gauss-Legendre nodes x_k and weights (sum to the
  // integrated span) for the lifting part [x_root, B] and the drag-only tip part [B, 1];
  // azimuth samples psi_j = 2 pi j / N with cos/sin tables.
  std::vector<double> radial_x, radial_w;
  std::vector<unsigned char> radial_lifting;  ///< 1: lifting, 0: drag-only (a byte, not
                                              ///< vector<bool>: read at every blade element)
  std::vector<double> azimuth_cos, azimuth_sin;
  bool small_angle = false;  ///< test hook: classical linear small-angle element aerodynamics
};

/// Inflow model choice for the main rotor (DESIGN.md §3.3).
enum class InflowModel { pitt_peters, uniform_dynamic };

/// A fuselage segment's share of the fuselage fit, evaluated in closed form at the flow angles
/// (docs/model.md §5): inside +-fit_range the fit's cubics (X, Z, M in alpha; Y, L, N in
/// beta), blended by a smoothstep over blend_width into a quadratic cross-flow drag outside.
/// Evaluated exactly rather than from a sampled table, so its derivatives are the polynomial's
/// own tangent (a 1-degree table with linear interpolation made them the slope of the cell the
/// trim lies in, up to 4 % off at 80 kt: docs/linearization.md §5.2).
struct FuselageFit {
  /// c0 + c1 x + c2 x^2 + c3 x^3 (x in rad) for X, Y, Z (force/q, m^2) and L, M, N (moment/q
  /// about the fit's reference point, the cg, m^3): the fit divided by q_ref and multiplied by
  /// the segment's share of each channel.
  std::array<std::array<double, 4>, 6> cubic{};
  Vec3 cross_area = Vec3::Zero();  ///< cross-flow drag areas along x_B, y_B, z_B (m^2)
  double fit_range = 0.0;          ///< rad: the fit alone inside |alpha|, |beta| < fit_range
  double blend_width = 1.0;        ///< rad: the fit blends into cross flow over this width
};

/// A fuselage segment (cabin, cowlings, tail boom): its share of the fuselage fit, with the
/// cross-flow forces acting at its reference point.
struct BodySegment {
  Component id = Component::cabin;
  Vec3 ref_B = Vec3::Zero();
  FuselageFit fit;
};

/// A lifting surface (horizontal tail, vertical fin): section lift and drag from an airfoil
/// table in the surface's own plane; spanwise flow ignored.
struct LiftingSurface {
  Component id = Component::horizontal_tail;
  Vec3 ref_B = Vec3::Zero();
  double area = 0.0;             ///< m^2
  Mat3 R_SB = Mat3::Identity();  ///< body -> surface axes (x chordwise forward, z normal)
  AirfoilTable airfoil;
};

/// A parasite-drag item (rotor hub, landing gear): drag D = rho |V| V A / 2 against the local
/// air velocity V = v_air + omega x r of its point (wake not applied), no lift, no own moment;
/// its moment about the cg is r x D.
struct DragItem {
  std::string name;
  Vec3 point_B = Vec3::Zero();  ///< body axes, relative to the cg, m
  double area = 0.0;            ///< equivalent flat-plate area f = D / q, m^2
};

/// Drive-train losses turning rotor power into total (engine) power:
/// P_total = (P_main_rotor + P_tail_rotor) / transmission_efficiency + accessory_power
/// (docs/model.md §9). Defaults: no losses (P_total = P_MR + P_TR).
struct PowerLosses {
  double transmission_efficiency = 1.0;  ///< (0, 1]
  double accessory_power = 0.0;          ///< W, constant
};

/// A compact group of a mesh's triangles with a common bound (model/wake.cpp culls whole
/// blocks wholly inside or outside the wake before any per-triangle work).
struct MeshBlock {
  std::size_t begin = 0, end = 0;   ///< entries [begin, end) of SurfaceMesh::block_order
  Vec3 centre = Vec3::Zero();       ///< centre of the vertices' bounding box, body axes, m
  double vertex_radius = 0.0;       ///< largest centre-vertex distance, m
  Vec3 vertex_half = Vec3::Zero();  ///< half extents of the vertices' box about `centre`, m
  Vec3 incentre_half =
      Vec3::Zero();   ///< largest |incentre - centre| per axis, m (the circles' depths)
  double area = 0.0;  ///< sum of the true triangle areas, m^2
};

inline constexpr std::size_t kMeshBlockSize = 16;

/// A surface mesh for the wake-interference model: triangles in body axes (m).
struct SurfaceMesh {
  std::vector<std::array<Vec3, 3>> triangles;
  std::vector<double> areas;  ///< true (3-D) triangle areas, m^2
  double total_area = 0.0;
  /// Per triangle (filled by precompute_mesh_bounds, model/wake.hpp): 3-D incentre (body axes,
  /// invariant under the rigid body -> TPP motion) and the largest incentre-vertex distance, used
  /// to cull triangles wholly inside or outside the wake circle before any exact geometry.
  std::vector<Vec3> incentres;
  std::vector<double> bound_radii;
  /// Axis-aligned bounding box of the whole mesh (body axes): lets a surface wholly inside or
  /// outside the wake skip the per-triangle loop with the same result.
  Vec3 box_lo = Vec3::Zero(), box_hi = Vec3::Zero();
  bool has_box = false;
  /// Spatial blocks of at most kMeshBlockSize triangles (precompute_mesh_bounds: recursive
  /// median splits of the incentres along the longest axis) and the triangle indices by block.
  std::vector<MeshBlock> blocks;
  std::vector<std::size_t> block_order;
};

// Wake-model options (the case's `wake` group); the wake model itself is model/wake.hpp.
/// Largest number of wake steps (stations = steps + 1) a WakeGeometry holds.
inline constexpr int kMaxWakeSteps = 400;
/// The paper's step count (one rotor radius in twenty steps).
inline constexpr int kDefaultWakeSteps = 20;
/// Departure-angle guard: delta = kDepartureGuardFraction (|V| + |v_i0|) (see the file comment).
inline constexpr double kDepartureGuardFraction = 0.02;
/// Contraction guard: blend band width as a fraction of |V_n| + |v_i0| (see the file comment).
inline constexpr double kContractionBlendFraction = 0.1;

/// Contraction law of the wake cross-section.
enum class WakeContraction { continuity, paper_eq2 };
/// Argument of McCormick's k: depth below the TPP (paper) or arc length along the midline.
enum class WakeKArgument { depth, arc_length };

/// Wake-building options (case options). build_wake clamps out-of-range values (steps to
/// [1, kMaxWakeSteps], a non-positive or non-finite extent to 1); validate them at case
/// compile time with wake_options_errors.
struct WakeOptions {
  int steps = kDefaultWakeSteps;    ///< N, number of equal depth steps
  double extent_over_radius = 1.0;  ///< depth of the built wake / R (paper: 1)
  WakeContraction contraction = WakeContraction::continuity;
  WakeKArgument k_argument = WakeKArgument::depth;
};

/// Which interference model turns the wake into a factor and an induced velocity per target
/// (case `interference.model`; docs/wake.md "Reference interference models"):
///   paper     the seed paper's exact circle/triangle factors and McCormick's k at each target's
///             reference depth (default);
///   helisim   Padfield's Helisim empirical tailplane downwash: only the horizontal tail, immersed
///             (factor 1) while the wake skew angle chi lies between the angles at which the
///             rigid skewed-cylinder wake reaches (chi1) and leaves (chi2) its reference point,
///             downwash K v_i0 with K = K_max (tan chi - tan chi1) / (tan chi2 - tan chi1);
///             every other target sees no wake. The ramp's form and K_max (default 1.5) are
///             unverified recollections of Padfield (2007) §3.2.5 (see docs/wake.md);
///   immersed  every wake-affected target fully in the fully developed wake: factor 1 and
///             downwash k(inf) v_i0 = 2 v_i0 (an upper bound of the paper's model).
enum class InterferenceModel { paper, helisim, immersed };

struct InterferenceOptions {
  InterferenceModel model = InterferenceModel::paper;
  double helisim_downwash_ratio = 1.5;  ///< K_max of the helisim ramp (case field, [0.01, 3])
  /// Wake transport delay (case `interference.transport_delay`: "off" | "convection"; docs/wake.md
  /// §7). Off (default, the paper): every target sees the wake of the current main-rotor inflow.
  /// Convection: target t sees the wake built from lambda0(t - tau_t), tau_t the convection time
  /// of the wake from the disc to the target's reference depth (model/wake.hpp
  /// wake_transport_time). evaluate() itself is memoryless: the delayed inflow reaches it through
  /// WakeActivation::wake_lambda0, filled by the time integrator (analysis/simulate.hpp) and
  /// treated as an input by the linearizer (linearize/helicopter.hpp).
  bool transport_delay = false;
};

/// A disc wake target (the tail rotor) integrated along its iso-depth chords
/// (model/wake.hpp disc_wake_factor). `chords` = 0: the target uses its triangle mesh instead.
/// The node tables are filled by precompute_disc_nodes (model/wake.hpp) once at load.
struct WakeDisc {
  Vec3 centre_B = Vec3::Zero();  ///< disc centre (the tail-rotor hub), body axes, m
  Vec3 axis_B = Vec3::UnitY();   ///< unit disc normal, body axes
  double radius = 0.0;           ///< m
  int chords = 0;                ///< number of chords (quadrature cells)
  std::vector<double> node_cos;  ///< cos(phi_k) at the cell midpoints phi_k = (k + 1/2) pi / N
  std::vector<double> node_sin;  ///< sin(phi_k)
  std::vector<double>
      cell_weight;  ///< exact cell areas: integral of 2 r^2 sin^2(phi) over the cell, m^2
  std::vector<double> edge_cos;  ///< cos(k pi / N), k = 0..N: the cells' edges
};

/// The wake-interference configuration: options and one mesh per wake target (HT, VF, TR, TB,
/// CW, body axes), plus the point whose depth sets each target's induced velocity.
struct WakeConfig {
  WakeOptions options;
  InterferenceOptions interference;
  std::array<SurfaceMesh, kWakeTargetCount> meshes;
  WakeDisc tail_rotor_disc;  ///< used for the tr target when chords > 0 (meshes[tr] is then unused)
  std::array<Vec3, kWakeTargetCount> reference_B{};
};

/// Everything evaluate() needs, in SI units.
struct Aircraft {
  std::string name;
  std::string source_file;
  double mass = 0.0;                ///< kg
  Mat3 inertia = Mat3::Identity();  ///< about the cg, body axes, kg m^2 (Ixz off-diagonal)
  Mat3 inertia_inverse = Mat3::Identity();
  double gravity = 9.80665;  ///< m/s^2
  RotorParams main_rotor, tail_rotor;
  InflowModel inflow_model = InflowModel::pitt_peters;
  std::array<BodySegment, 3> segments;     ///< cabin, cowlings, tail boom
  std::array<LiftingSurface, 2> surfaces;  ///< horizontal tail, vertical fin
  std::vector<DragItem> drag_items;        ///< hub, gear, ...: component drag_items (may be empty)
  PowerLosses power_losses;
  std::array<bool, kComponentCount> wake_affected{};  ///< per component, from the case
  WakeConfig wake;
  /// Control limits (rad), order of kControlTable.
  std::array<double, 4> control_min{}, control_max{};
};

}  // namespace heliwake::model
