#include "model/airframe.hpp"

#include <algorithm>
#include <cmath>

namespace heliwake::model {

FlowAngles flow_angles(const Vec3& v_B) noexcept {
  FlowAngles a;
  a.speed = v_B.norm();
  if (a.speed == 0.0) return a;
  a.alpha = std::atan2(v_B.z(), v_B.x());
  a.beta = std::asin(std::clamp(v_B.y() / a.speed, -1.0, 1.0));
  return a;
}

namespace {
double fuselage_cubic(const std::array<double, 4>& c, double x) noexcept {
  return c[0] + x * (c[1] + x * (c[2] + x * c[3]));
}
double fuselage_smoothstep(double t) noexcept {
  t = std::clamp(t, 0.0, 1.0);
  return t * t * (3.0 - 2.0 * t);
}
}  // namespace

Loads segment_loads(const BodySegment& segment, const Vec3& v_air_B, double density) noexcept {
  Loads out;
  const FlowAngles a = flow_angles(v_air_B);
  if (a.speed == 0.0) return out;
  const double q = 0.5 * density * a.speed * a.speed;
  const FuselageFit& fit = segment.fit;
  const auto& c = fit.cubic;
  // The fit: forces, and moments about the cg moved to the segment's reference point.
  const Vec3 f_in(fuselage_cubic(c[0], a.alpha), fuselage_cubic(c[1], a.beta),
                  fuselage_cubic(c[2], a.alpha));
  const Vec3 m_in = Vec3(fuselage_cubic(c[3], a.beta), fuselage_cubic(c[4], a.alpha),
                         fuselage_cubic(c[5], a.beta)) -
                    segment.ref_B.cross(f_in);
  // Cross flow: drag area per body axis, quadratic in the flow's direction cosine.
  const Vec3 d = v_air_B / a.speed;
  const Vec3 f_cross = -fit.cross_area.cwiseProduct(d.cwiseProduct(d.cwiseAbs()));
  const double w =
      fuselage_smoothstep(1.0 - (std::abs(a.alpha) - fit.fit_range) / fit.blend_width) *
      fuselage_smoothstep(1.0 - (std::abs(a.beta) - fit.fit_range) / fit.blend_width);
  out.force_B = q * (w * f_in + (1.0 - w) * f_cross);
  out.moment_B = q * (w * m_in) + segment.ref_B.cross(out.force_B);
  return out;
}

Loads surface_loads(const LiftingSurface& surface, const Vec3& v_air_B, double density) noexcept {
  Loads out;
  const Vec3 v_S = surface.R_SB * v_air_B;
  const double vn2 = v_S.x() * v_S.x() + v_S.z() * v_S.z();
  if (vn2 == 0.0) return out;
  const double vn = std::sqrt(vn2);
  const double alpha = std::atan2(v_S.z(), v_S.x());
  const auto c = surface.airfoil(alpha);
  const double q_area_over_v = 0.5 * density * vn * surface.area;  // q S / |V_n|
  const Vec3 f_S =
      q_area_over_v * (c[0] * Vec3(v_S.z(), 0.0, -v_S.x()) - c[1] * Vec3(v_S.x(), 0.0, v_S.z()));
  out.force_B = surface.R_SB.transpose() * f_S;
  out.moment_B = surface.ref_B.cross(out.force_B);
  return out;
}

}  // namespace heliwake::model
