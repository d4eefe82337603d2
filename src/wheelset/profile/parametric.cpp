#include "wheelset/profile/parametric.hpp"

#include <fmt/format.h>

#include <array>
#include <cmath>
#include <limits>
#include <numbers>

#include "wheelset/core/error.hpp"
#include "wheelset/core/roots.hpp"

namespace wheelset::profile {
namespace {

constexpr double kInch = 0.0254;
constexpr double kDeg = std::numbers::pi / 180;

/// A straight line z = z0 + m (t - t0) with its upward unit normal n = (-m, 1)/sqrt(1 + m^2).
struct Line {
  double t0, z0, m;
  double nt() const { return -m / std::sqrt(1 + m * m); }
  double nz() const { return 1 / std::sqrt(1 + m * m); }
  double c() const { return nt() * t0 + nz() * z0; }
  double at(double t) const { return z0 + m * (t - t0); }
};

struct Point {
  double t, z;
};

/// Centre of the circle of radius R tangent to two lines, on side s1 of line 1 and s2 of line 2 (+1 = above, along
/// the upward normal). Throws if the lines are parallel.
Point fillet_centre(const Line& a, double sa, const Line& b, double sb, double R) {
  const double a11 = a.nt(), a12 = a.nz(), a21 = b.nt(), a22 = b.nz();
  const double r1 = a.c() + sa * R, r2 = b.c() + sb * R;
  const double det = a11 * a22 - a12 * a21;
  if (std::abs(det) < 1e-14) throw InputError("profile construction: two tangent lines are parallel");
  return {(r1 * a22 - a12 * r2) / det, (a11 * r2 - r1 * a21) / det};
}

/// Foot of the perpendicular from p on the line (the tangency point of a fillet centred at p).
Point foot(const Line& l, Point p) {
  const double d = l.nt() * p.t + l.nz() * p.z - l.c();
  return {p.t - d * l.nt(), p.z - d * l.nz()};
}

void require_order(const std::array<double, 8>& t, const char* what) {
  for (std::size_t i = 1; i < t.size(); ++i)
    if (!(t[i] > t[i - 1]))
      throw InputError(fmt::format("{}: inconsistent dimensions (the profile parts overlap: tangency points {} and {} "
                                   "at t = {} mm and {} mm)",
                                   what, i - 1, i, format_value(t[i - 1] * 1e3), format_value(t[i] * 1e3)));
}

/// Builds the flanged wheel with the flank line placed at t = t_flank on the level z = -thickness_depth.
Curve build_flanged(const FlangedWheelDims& d, double t_flank) {
  const double h = d.flange_height;
  const Line tread{0, 0, d.taper};
  const Line flank{t_flank, -d.thickness_depth, std::tan(d.flange_angle)};
  const Line crown{0, -h, 0};
  const Line back{d.flange_back, -d.thickness_depth, -std::tan(d.back_face_angle)};
  const Point c_throat = fillet_centre(flank, -1, tread, -1, d.throat_radius);  // centre below: upper-branch arc
  const Point c_tip = fillet_centre(crown, +1, flank, +1, d.tip_radius);         // centre above: lower-branch arc
  const Point c_back = fillet_centre(back, +1, crown, +1, d.back_radius);
  const Point p_back0{d.flange_back - d.thickness_depth / std::tan(d.back_face_angle), 0.0};  // back face at z = 0
  const Point p_back1 = foot(back, c_back), p_crown0 = foot(crown, c_back), p_crown1 = foot(crown, c_tip);
  const Point p_flank0 = foot(flank, c_tip), p_flank1 = foot(flank, c_throat), p_tread0 = foot(tread, c_throat);
  const std::array<double, 8> order{p_back0.t, p_back1.t, p_crown0.t, p_crown1.t, p_flank0.t, p_flank1.t, p_tread0.t,
                                    d.field_width};
  require_order(order, "flanged wheel");
  if (p_tread0.t > 0)
    throw InputError(fmt::format("flanged wheel: the throat reaches past the taping line (to t = {} mm); increase the "
                                 "flange back distance or reduce the throat radius",
                                 format_value(p_tread0.t * 1e3)));
  std::vector<Piece> pieces;
  pieces.push_back(Piece::line(p_back0.t, p_back1.t, p_back0.z, back.m));
  pieces.push_back(Piece::arc(p_back1.t, p_crown0.t, c_back.t, c_back.z, d.back_radius, -1));
  if (p_crown1.t - p_crown0.t > 1e-9) pieces.push_back(Piece::line(p_crown0.t, p_crown1.t, -h, 0));
  pieces.push_back(Piece::arc(pieces.back().t1, p_flank0.t, c_tip.t, c_tip.z, d.tip_radius, -1));
  pieces.push_back(Piece::line(p_flank0.t, p_flank1.t, p_flank0.z, flank.m));
  pieces.push_back(Piece::arc(p_flank1.t, p_tread0.t, c_throat.t, c_throat.z, d.throat_radius, +1));
  pieces.push_back(Piece::line(p_tread0.t, d.field_width, tread.at(p_tread0.t), d.taper));
  return Curve(std::move(pieces));
}

/// t where the wheel curve crosses z = level between the flange tip and the taping line.
double flank_crossing(const Curve& c, double tip, double level) {
  double a = tip, b = 0;
  if (!(c.eval(a).f < level && c.eval(b).f > level)) return std::numeric_limits<double>::quiet_NaN();
  for (int it = 0; it < 200 && b - a > 1e-14; ++it) {
    const double m = 0.5 * (a + b);
    (c.eval(m).f < level ? a : b) = m;
  }
  return 0.5 * (a + b);
}

void check_flanged(const FlangedWheelDims& d) {
  require_finite(d.taper, "taper", "-");
  if (d.taper < 0 || d.taper > 0.5) throw InputError(fmt::format("taper must be in [0, 0.5], got {}", format_value(d.taper)));
  require_positive(d.field_width, "field-side tread width", "m");
  if (!(d.flange_back < 0)) throw InputError(fmt::format("flange back position must be < 0 m, got {} m", format_value(d.flange_back)));
  require_positive(d.flange_height, "flange height", "m");
  require_open_interval(d.flange_angle, std::atan(d.taper), 89 * kDeg, "flange angle", "rad");
  require_positive(d.throat_radius, "throat radius", "m");
  require_positive(d.tip_radius, "flange tip radius", "m");
  require_positive(d.back_radius, "flange back-corner radius", "m");
  require_positive(d.flange_thickness, "flange thickness", "m");
  require_open_interval(d.thickness_depth, 0, d.flange_height, "thickness measuring depth", "m");
  require_open_interval(d.back_face_angle, 45 * kDeg, 89.9 * kDeg, "back face angle", "rad");
}

}  // namespace

Profile flanged_wheel(const FlangedWheelDims& d, std::string name, std::string source) {
  check_flanged(d);
  // Place the flank so that the thickness measured on the curve (flank or throat) is the requested one. Trial
  // positions whose parts would overlap are skipped; a sign change is bracketed on a 0.25 mm grid, then refined.
  auto thickness_error = [&](double t_flank) {
    try {
      const Curve c = build_flanged(d, t_flank);
      const double tip = c.argmin(c.t_min(), 0.0);
      return flank_crossing(c, tip, -d.thickness_depth) - d.flange_back - d.flange_thickness;
    } catch (const InputError&) {
      return std::numeric_limits<double>::quiet_NaN();
    }
  };
  const double guess = d.flange_back + d.flange_thickness;
  double t_flank = guess;
  const double e0 = thickness_error(guess);
  if (!(std::abs(e0) <= 1e-12)) {
    bool found = false;
    double prev_t = guess, prev_e = e0;
    for (int k = 1; k <= 48 && !found; ++k) {
      const double t = guess - 0.25e-3 * k;  // the throat lies on the tread side of the flank line: move it inwards
      const double e = thickness_error(t);
      if (std::isfinite(e) && std::isfinite(prev_e) && (e > 0) != (prev_e > 0)) {
        const auto r = core::brent(thickness_error, t, prev_t, 1e-13);
        if (r.converged) {
          t_flank = r.x;
          found = true;
        }
      }
      prev_t = t;
      prev_e = e;
    }
    if (!found)
      throw InputError(fmt::format("flanged wheel '{}': no flank position gives a flange thickness of {} mm at {} mm "
                                   "depth with these radii (the flange would be too thin at the top)",
                                   name, format_value(d.flange_thickness * 1e3), format_value(d.thickness_depth * 1e3)));
  }
  Profile p(ProfileKind::wheel, build_flanged(d, t_flank), std::move(name), std::move(source));
  p.set_flange_back(d.flange_back);
  return p;
}

Profile cone_wheel(double taper, double flange_back, double flange_height) {
  FlangedWheelDims d;
  d.taper = taper;
  d.flange_back = flange_back;
  d.flange_height = flange_height;
  return flanged_wheel(d, fmt::format("cone 1:{:.4g} with flange", taper > 0 ? 1 / taper : 0.0),
                       fmt::format("parametric: cone, taper {}, flange height {} m, flange back {} m, flange angle 70 "
                                   "deg, throat 15 mm, tip 12 mm, thickness 32.5 mm at 10 mm",
                                   format_value(taper), format_value(flange_height), format_value(flange_back)));
}

Profile plain_cone_wheel(double taper, double t_min, double t_max) {
  if (!(t_min < 0 && t_max > 0)) throw InputError("plain cone: need t_min < 0 < t_max");
  Profile p(ProfileKind::wheel, Curve({Piece::line(t_min, t_max, taper * t_min, taper)}),
            fmt::format("plain cone {}", format_value(taper)),
            fmt::format("parametric: cone without flange, taper {}", format_value(taper)));
  p.set_flange_back(t_min);
  return p;
}

Profile knife_edge_rail(double tip_radius) {
  require_positive(tip_radius, "knife-edge tip radius", "m");
  const double R = tip_radius;
  return Profile(ProfileKind::rail, Curve({Piece::arc(-R, R, 0, -R, R, +1)}), "knife edge",
                 fmt::format("parametric: knife edge (half circle of radius {} m)", format_value(R)));
}

Profile circular_rail(double R, double half_width) {
  require_positive(R, "rail head radius", "m");
  require_open_interval(half_width, 0, R, "rail head half width", "m");
  return Profile(ProfileKind::rail, Curve({Piece::arc(-half_width, half_width, 0, -R, R, +1)}),
                 fmt::format("circular rail R {} m", format_value(R)),
                 fmt::format("parametric: circular rail head, radius {} m, half width {} m", format_value(R),
                             format_value(half_width)));
}

Profile circular_wheel(double R, double delta0, double t_min, double t_max) {
  require_positive(R, "wheel profile radius", "m");
  require_open_interval(delta0, -1.5, 1.5, "contact angle at the taping line", "rad");
  const double tc = R * std::sin(delta0), zc = -R * std::cos(delta0);
  if (!(t_min < 0 && t_max > 0 && t_min > tc - R && t_max < tc + R))
    throw InputError("circular wheel: the domain must contain 0 and stay inside the circle");
  Profile p(ProfileKind::wheel, Curve({Piece::arc(t_min, t_max, tc, zc, R, +1)}),
            fmt::format("circular wheel R {} m", format_value(R)),
            fmt::format("parametric: circular (concave) wheel profile, radius {} m, contact angle {} rad at the taping "
                        "line",
                        format_value(R), format_value(delta0)));
  p.set_flange_back(t_min);
  return p;
}

FlangedWheelDims aar_1in20_dims() {
  FlangedWheelDims d;
  d.taper = 1.0 / 20;                    // [C2] TTCI 2018 slide 6; List 1970
  d.flange_angle = 70 * kDeg;            // [C1] TTCI 2018 slide 6
  d.throat_radius = 0.75 * kInch;        // [C1] TTCI 2018 slide 6 (single flange fillet radius)
  d.flange_height = 1.0 * kInch;         // [U] "about 25 mm"; regulatory minimum 1 in
  d.flange_thickness = 1.3125 * kInch;   // [U] placeholder (wide flange "~35 mm" [U]; condemning limit 15/16 in)
  d.thickness_depth = 0.375 * kInch;     // [C2] gauged 3/8 in from the tread (49 CFR 229.75(f), FRA MC-3)
  d.tip_radius = 0.5 * kInch;            // [U] not published
  d.back_radius = 0.25 * kInch;          // [U] not published
  d.flange_back = -2.75 * kInch;         // [U] tape line ~2-3/4 in from the rim back face (recollection)
  d.field_width = (5.75 - 2.75) * kInch; // [U] rim width 5-3/4 in (recollection)
  d.back_face_angle = 85 * kDeg;         // representation: a function z(t) cannot hold the vertical back face
  return d;
}

Profile aar_1in20_wheel(const FlangedWheelDims& d) {
  Profile p = flanged_wheel(
      d, "AAR 1:20 (reconstruction)",
      fmt::format("parametric: AAR 1:20 new wheel, taper 1:20 [C2], flange angle {:.4g} deg [C1], throat radius {:.4g} "
                  "mm [C1], flange height {:.4g} mm [U], flange thickness {:.4g} mm at {:.4g} mm [U], tip radius {:.4g} "
                  "mm [U], back radius {:.4g} mm [U], back face to taping line {:.4g} mm [U], field width {:.4g} mm [U]",
                  d.flange_angle / kDeg, d.throat_radius * 1e3, d.flange_height * 1e3, d.flange_thickness * 1e3,
                  d.thickness_depth * 1e3, d.tip_radius * 1e3, d.back_radius * 1e3, -d.flange_back * 1e3,
                  d.field_width * 1e3));
  p.add_note("AAR 1:20: no public coordinate table or dimensioned drawing exists; taper, flange angle and throat "
             "radius are published, the other dimensions are placeholders marked [U]");
  return p;
}

Profile rail_head(const RailHeadDims& d, std::string name, std::string source) {
  require_positive(d.head_width, "rail head width", "m");
  require_positive(d.crown_radius, "crown radius", "m");
  require_positive(d.intermediate_radius, "intermediate radius", "m");
  require_positive(d.corner_radius, "gauge-corner radius", "m");
  require_open_interval(d.crown_half_width, 0, 0.5 * d.head_width, "crown arc half width", "m");
  require_open_interval(d.side_angle, 60 * kDeg, 89.9 * kDeg, "head side angle", "rad");
  require_positive(d.depth, "rail head drawing depth", "m");
  const double R1 = d.crown_radius, R2 = d.intermediate_radius, R3 = d.corner_radius, w = 0.5 * d.head_width;
  if (!(R1 > R2 && R2 > R3))
    throw InputError("rail head: the radii must decrease from the crown to the gauge corner");
  const double th1 = std::asin(d.crown_half_width / R1);
  const double c2t = -(R1 - R2) * std::sin(th1), c2z = -R1 + (R1 - R2) * std::cos(th1);
  const double th3 = d.side_angle;
  const double s2 = (w + c2t - R3 * std::sin(th3)) / (R2 - R3);
  if (!(s2 > std::sin(th1) && s2 < std::sin(th3)))
    throw InputError(fmt::format("rail head '{}': no intermediate arc joins a crown arc of half width {} mm to a gauge "
                                 "corner of radius {} mm at a head width of {} mm",
                                 name, format_value(d.crown_half_width * 1e3), format_value(R3 * 1e3),
                                 format_value(d.head_width * 1e3)));
  const double th2 = std::asin(s2);
  const double c3t = c2t - (R2 - R3) * std::sin(th2), c3z = c2z + (R2 - R3) * std::cos(th2);
  // Gauge-side (t < 0) half: side line, corner arc, intermediate arc, then the crown arc across; mirrored.
  const double t3 = c3t - R3 * std::sin(th3), z3 = c3z + R3 * std::cos(th3);  // corner arc end, side start
  const double t2 = c2t - R2 * std::sin(th2);                                // intermediate / corner joint
  const double t1 = -d.crown_half_width;
  const double m = std::tan(th3);
  const double z_bottom = -d.depth;
  if (!(z_bottom < z3)) throw InputError("rail head: the drawing depth ends above the head side");
  const double t_bottom = t3 + (z_bottom - z3) / m;
  std::vector<Piece> pc;
  pc.push_back(Piece::line(t_bottom, t3, z_bottom, m));
  pc.push_back(Piece::arc(t3, t2, c3t, c3z, R3, +1));
  pc.push_back(Piece::arc(t2, t1, c2t, c2z, R2, +1));
  pc.push_back(Piece::arc(t1, -t1, 0, -R1, R1, +1));
  pc.push_back(Piece::arc(-t1, -t2, -c2t, c2z, R2, +1));
  pc.push_back(Piece::arc(-t2, -t3, -c3t, c3z, R3, +1));
  pc.push_back(Piece::line(-t3, -t_bottom, z3, -m));
  return Profile(ProfileKind::rail, Curve(std::move(pc)), std::move(name), std::move(source));
}

RailHeadDims arema_136re_dims() {
  RailHeadDims d;
  d.head_width = 2.9375 * kInch;     // 2-15/16 in = 74.61 mm [C2] (Wirth, rail section table, GNEE)
  d.crown_radius = 10 * kInch;       // [U] unconfirmed notes (may describe the 136-10 head)
  d.intermediate_radius = 1.25 * kInch;  // [U]
  d.corner_radius = 0.4375 * kInch;  // 7/16 in [U]
  d.crown_half_width = 0.5 * kInch;  // [U] not published: chosen here
  d.side_angle = 88 * kDeg;          // [U] head side slope not published; "vertical" (a function needs < 90 deg)
  d.depth = 1.25 * kInch;
  return d;
}

RailHeadDims arema_132re_dims() {
  RailHeadDims d = arema_136re_dims();
  d.head_width = 3.0 * kInch;        // 76.20 mm [C1] (Wirth)
  return d;                          // radii: no source at all; the 136RE values are reused [U]
}

namespace {
std::string rail_source(const char* section, const RailHeadDims& d, const char* width_tag) {
  return fmt::format("parametric: AREMA {} head reconstruction, head width {:.4g} mm {}, crown radius {:.4g} mm [U], "
                     "intermediate radius {:.4g} mm [U], gauge-corner radius {:.4g} mm [U], crown arc half width {:.4g} "
                     "mm [U], side angle {:.4g} deg [U]",
                     section, d.head_width * 1e3, width_tag, d.crown_radius * 1e3, d.intermediate_radius * 1e3,
                     d.corner_radius * 1e3, d.crown_half_width * 1e3, d.side_angle / kDeg);
}
}  // namespace

Profile arema_136re_rail() {
  const auto d = arema_136re_dims();
  Profile p = rail_head(d, "AREMA 136RE (reconstruction)", rail_source("136RE", d, "[C2]"));
  p.add_note("136RE: only the overall dimensions are published; the head radii are unconfirmed [U]");
  return p;
}

Profile arema_132re_rail() {
  const auto d = arema_132re_dims();
  Profile p = rail_head(d, "AREMA 132RE (reconstruction)", rail_source("132RE", d, "[C1]"));
  p.add_note("132RE: only the overall dimensions are published; the head radii are those assumed for 136RE [U]");
  return p;
}

// ---- S1002 -------------------------------------------------------------------------------------------------------

namespace {
// Coefficients as printed (F and S in mm); header of data/profiles/wheel_S1002.txt.
constexpr double AA = 1.364323640, BA = 0.066666667;
constexpr double BB = 3.358537058e-02, CB = 1.565681624e-03, DB = 2.810427944e-05, EB = 5.844240864e-08,
                 FB = 1.562379023e-08, GB = 5.309217349e-15, HB = 5.957839843e-12, IB = 2.646656573e-13;
constexpr double AC = 4.320221063e+03, BC = 1.038384026e+03, CC = 1.065501873e+02, DC = 6.051367875,
                 EC = 2.054332446e-01, FC = 4.169739389e-03, GC = 4.687195829e-05, HC = 2.252755540e-07;
constexpr double AD = 16.446, BD = 13, CD = 26.210665;
constexpr double AE = 93.576667419, BE = 2.747477419;
constexpr double AF = 8.834924130, BF = 20, CF = 58.558326413;
constexpr double AG = 16, BG = 12, CG = 55;
constexpr double AH = 9.519259302, BH = 20.5, CH = 49.5;
constexpr double S_AB = 32.15796, S_BC = -26, S_CD = -35, S_DE = -38.426669071, S_EF = -39.764473993,
                 S_FG = -49.662510381, S_GH = -62.764705882;

double poly_b(double S) {
  return -BB * S + CB * S * S - DB * std::pow(S, 3) + EB * std::pow(S, 4) - FB * std::pow(S, 5) + GB * std::pow(S, 6) -
         HB * std::pow(S, 7) + IB * std::pow(S, 8);
}
double poly_c(double S) {
  return -AC - BC * S - CC * S * S - DC * std::pow(S, 3) - EC * std::pow(S, 4) - FC * std::pow(S, 5) -
         GC * std::pow(S, 6) - HC * std::pow(S, 7);
}
double arc_d(double S) { return AD - std::sqrt(BD * BD - (S + CD) * (S + CD)); }
}  // namespace

double s1002_formula_mm(double S) {
  if (S >= S_AB) return AA - BA * S;
  if (S >= S_BC) return poly_b(S);
  if (S >= S_CD) return poly_c(S);
  if (S >= S_DE) return arc_d(S);
  if (S >= S_EF) return -AE - BE * S;
  if (S >= S_FG) return AF + std::sqrt(std::max(0.0, BF * BF - (S + CF) * (S + CF)));
  if (S >= S_GH) return AG + std::sqrt(std::max(0.0, BG * BG - (S + CG) * (S + CG)));
  return AH + std::sqrt(std::max(0.0, BH * BH - (S + CH) * (S + CH)));
}

Profile s1002_wheel() {
  // z(t) = -F(1000 t)/1000: a polynomial sum_k c_k S^k (mm) becomes sum_k (-c_k 1000^(k-1)) t^k (m).
  auto to_m = [](std::vector<double> c_mm) {
    std::vector<double> c(c_mm.size());
    for (std::size_t k = 0; k < c.size(); ++k) c[k] = -c_mm[k] * std::pow(1000.0, static_cast<double>(k) - 1);
    return c;
  };
  std::vector<double> cb = to_m({0, -BB, CB, -DB, EB, -FB, GB, -HB, IB});
  std::vector<double> cc_mm{-AC, -BC, -CC, -DC, -EC, -FC, -GC, -HC};
  // Continuity correction of section C: F_C + alpha + beta S matches B at S = -26 and D at S = -35.
  const double step_bc = poly_b(S_BC) - poly_c(S_BC), step_cd = arc_d(S_CD) - poly_c(S_CD);
  const double beta = (step_bc - step_cd) / (S_BC - S_CD), alpha = step_bc - beta * S_BC;
  cc_mm[0] += alpha;
  cc_mm[1] += beta;
  std::vector<double> cc = to_m(cc_mm);
  const double m = 1e-3;
  std::vector<Piece> p;
  p.push_back(Piece::arc(-0.070, S_GH * m, -CH * m, -AH * m, BH * m, -1));
  p.push_back(Piece::arc(S_GH * m, S_FG * m, -CG * m, -AG * m, BG * m, -1));
  p.push_back(Piece::arc(S_FG * m, S_EF * m, -CF * m, -AF * m, BF * m, -1));
  p.push_back(Piece::line(S_EF * m, S_DE * m, (AE + BE * S_EF) * m, BE));
  p.push_back(Piece::arc(S_DE * m, S_CD * m, -CD * m, -AD * m, BD * m, +1));
  p.push_back(Piece::polynomial(S_CD * m, S_BC * m, 0, cc));
  p.push_back(Piece::polynomial(S_BC * m, S_AB * m, 0, cb));
  p.push_back(Piece::line(S_AB * m, 0.060, -(AA - BA * S_AB) * m, BA));
  Profile w(ProfileKind::wheel, Curve(std::move(p)), "S1002",
            "parametric: S1002 (EN 13715 / UIC 510-2) from its published piecewise definition (H. Netter, DLR), "
            "sections A-H; section C corrected by <= 1.2e-4 mm for continuity");
  w.set_flange_back(-0.070);
  return w;
}

}  // namespace wheelset::profile
