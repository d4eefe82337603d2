#include "wheelset/contact/kalker.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "wheelset/core/error.hpp"

namespace wheelset::contact {
namespace {

constexpr double pi = std::numbers::pi;

// Kalker 1990, Table E.3 (data/contact/kalker_creep_coefficients_1967.txt; a test checks the two agree).
constexpr std::array<KalkerTableRow, 20> table{{
    {true, 0.1, {2.51, 3.31, 4.85}, {2.51, 2.52, 2.53}, {0.334, 0.473, 0.731}, {6.42, 8.28, 11.7}},
    {true, 0.2, {2.59, 3.37, 4.81}, {2.59, 2.63, 2.66}, {0.483, 0.603, 0.809}, {3.46, 4.27, 5.66}},
    {true, 0.3, {2.68, 3.44, 4.8}, {2.68, 2.75, 2.81}, {0.607, 0.715, 0.889}, {2.49, 2.96, 3.72}},
    {true, 0.4, {2.78, 3.53, 4.82}, {2.78, 2.88, 2.98}, {0.72, 0.823, 0.977}, {2.02, 2.32, 2.77}},
    {true, 0.5, {2.88, 3.62, 4.83}, {2.88, 3.01, 3.14}, {0.827, 0.929, 1.07}, {1.74, 1.93, 2.22}},
    {true, 0.6, {2.98, 3.72, 4.91}, {2.98, 3.14, 3.31}, {0.93, 1.03, 1.18}, {1.56, 1.68, 1.86}},
    {true, 0.7, {3.09, 3.81, 4.97}, {3.09, 3.28, 3.48}, {1.03, 1.14, 1.29}, {1.43, 1.5, 1.6}},
    {true, 0.8, {3.19, 3.91, 5.05}, {3.19, 3.41, 3.65}, {1.13, 1.25, 1.4}, {1.34, 1.37, 1.42}},
    {true, 0.9, {3.29, 4.01, 5.12}, {3.29, 3.54, 3.82}, {1.23, 1.36, 1.51}, {1.27, 1.27, 1.27}},
    {true, 1.0, {3.4, 4.12, 5.2}, {3.4, 3.67, 3.98}, {1.33, 1.47, 1.63}, {1.21, 1.19, 1.16}},
    {false, 1.0, {3.4, 4.12, 5.2}, {3.4, 3.67, 3.98}, {1.33, 1.47, 1.63}, {1.21, 1.19, 1.16}},
    {false, 0.9, {3.51, 4.22, 5.3}, {3.51, 3.81, 4.16}, {1.44, 1.59, 1.77}, {1.16, 1.11, 1.06}},
    {false, 0.8, {3.65, 4.36, 5.42}, {3.65, 3.99, 4.39}, {1.58, 1.75, 1.94}, {1.1, 1.04, 0.954}},
    {false, 0.7, {3.82, 4.54, 5.58}, {3.82, 4.21, 4.67}, {1.76, 1.95, 2.18}, {1.05, 0.965, 0.852}},
    {false, 0.6, {4.06, 4.78, 5.8}, {4.06, 4.5, 5.04}, {2.01, 2.23, 2.5}, {1.01, 0.892, 0.751}},
    {false, 0.5, {4.37, 5.1, 6.11}, {4.37, 4.9, 5.56}, {2.35, 2.62, 2.96}, {0.958, 0.819, 0.65}},
    {false, 0.4, {4.84, 5.57, 6.57}, {4.84, 5.48, 6.31}, {2.88, 3.24, 3.7}, {0.912, 0.747, 0.549}},
    {false, 0.3, {5.57, 6.34, 7.34}, {5.57, 6.4, 7.51}, {3.79, 4.32, 5.01}, {0.868, 0.674, 0.446}},
    {false, 0.2, {6.96, 7.78, 8.82}, {6.96, 8.14, 9.79}, {5.72, 6.63, 7.89}, {0.828, 0.601, 0.341}},
    {false, 0.1, {10.7, 11.7, 12.9}, {10.7, 12.8, 16}, {12.2, 14.6, 18}, {0.795, 0.526, 0.228}},
}};

// The coefficients of a table row at nu.
KalkerCoefficients row_at_nu(const KalkerTableRow& r, double nu) {
  return {kalker_interpolate_nu(r.C11, nu), kalker_interpolate_nu(r.C22, nu), kalker_interpolate_nu(r.C23, nu),
          kalker_interpolate_nu(r.C33, nu)};
}

// Table value at g within [0.1, 1] on one side, interpolated linearly in g between the coefficients at nu of the
// rows, at_row(i) for row i of the table.
template <class AtRow>
KalkerCoefficients from_table(bool a_over_b_side, double g, const AtRow& at_row) {
  // Rows of a side sorted by increasing g: a/b side is rows 0..9, b/a side rows 19..10.
  auto row = [&](int k) { return a_over_b_side ? k : 19 - k; };
  int k = static_cast<int>(std::floor((g - 0.1) / 0.1 + 1e-12));
  k = std::clamp(k, 0, 8);
  const double g0 = table[static_cast<std::size_t>(row(k))].g, g1 = table[static_cast<std::size_t>(row(k + 1))].g;
  const double t = (g - g0) / (g1 - g0);
  const KalkerCoefficients c0 = at_row(row(k)), c1 = at_row(row(k + 1));
  auto lerp = [&](double v0, double v1) { return (1 - t) * v0 + t * v1; };
  return {lerp(c0.C11, c1.C11), lerp(c0.C22, c1.C22), lerp(c0.C23, c1.C23), lerp(c0.C33, c1.C33)};
}

// Slender-ellipse asymptotes (CONTACT m_hertz.f90; data file header). Side a/b: g = a/b -> 0.
KalkerCoefficients asymptote(bool a_over_b_side, double g, double nu) {
  KalkerCoefficients c;
  if (a_over_b_side) {
    c.C11 = pi * pi / (4 * (1 - nu));
    c.C22 = pi * pi / 4;
    c.C23 = pi * std::sqrt(g) / (3 * (1 - nu)) * (1 + nu * (std::log(16 / g) - 5));
    c.C33 = pi * pi / (16 * (1 - nu) * g);
  } else {
    const double L = std::log(16 / (g * g));
    c.C11 = 2 * pi / ((L - 2 * nu) * g) * (1 + (3 - std::log(4.0)) / (L - 2 * nu));
    c.C22 = 2 * pi / g * (1 + (1 - nu) * (3 - std::log(4.0)) / ((1 - nu) * L + 2 * nu)) / ((1 - nu) * L + 2 * nu);
    c.C23 = 2 * pi / (3 * g * std::sqrt(g) * ((1 - nu) * L - 2 + 4 * nu));
    c.C33 = 0;  // no asymptote known; the caller holds the table value
  }
  return c;
}

}  // namespace

const std::array<KalkerTableRow, 20>& kalker_table() { return table; }

// Quadratic interpolation of 1/C through nu = 0, 0.25, 0.5 (CONTACT, m_hertz.f90).
double kalker_interpolate_nu(const std::array<double, 3>& c, double nu) {
  const double inv = 8 * (nu - 0.25) * (nu - 0.5) / c[0] - 16 * (nu - 0.5) * nu / c[1] + 8 * nu * (nu - 0.25) / c[2];
  return 1.0 / inv;
}

namespace {

void require_valid_nu(double nu) {
  require_finite(nu, "Poisson's ratio nu", "");
  if (nu < 0.0 || nu > 0.5) throw InputError("Poisson's ratio nu must be in [0, 0.5] for Kalker's table, got " + format_value(nu));
}

// The table and the asymptote of a side at its end g = 0.1.
struct TableEdge {
  KalkerCoefficients table, asymptote;
};
template <class AtRow>
TableEdge edge_of(bool a_over_b_side, double nu, const AtRow& at_row) {
  return {from_table(a_over_b_side, 0.1, at_row), asymptote(a_over_b_side, 0.1, nu)};
}

// The coefficients at a/b and nu, the table's rows at nu given by at_row(i) and its ends by edge(side).
template <class AtRow, class Edge>
KalkerCoefficients lookup(double a_over_b, double nu, const AtRow& at_row, const Edge& edge) {
  require_positive(a_over_b, "semi-axis ratio a/b", "");
  const bool side = a_over_b <= 1.0;
  const double g = side ? a_over_b : 1.0 / a_over_b;
  if (g >= 0.1) return from_table(side, g, at_row);
  // Outside the table: asymptote scaled to meet the table at g = 0.1.
  const TableEdge e = edge(side);
  const KalkerCoefficients &t = e.table, &a1 = e.asymptote;
  const KalkerCoefficients a = asymptote(side, g, nu);
  KalkerCoefficients c;
  c.C11 = a.C11 * t.C11 / a1.C11;
  c.C22 = a.C22 * t.C22 / a1.C22;
  c.C23 = a.C23 * t.C23 / a1.C23;
  c.C33 = side ? a.C33 * t.C33 / a1.C33 : t.C33;
  return c;
}

}  // namespace

KalkerCoefficients kalker_coefficients(double a_over_b, double nu) {
  require_valid_nu(nu);
  auto at_row = [&](int i) { return row_at_nu(table[static_cast<std::size_t>(i)], nu); };
  return lookup(a_over_b, nu, at_row, [&](bool side) { return edge_of(side, nu, at_row); });
}

KalkerCoefficientTable::KalkerCoefficientTable(double nu) : nu_(nu) {
  require_valid_nu(nu);
  for (std::size_t i = 0; i < table.size(); ++i) rows_[i] = row_at_nu(table[i], nu);
  auto at_row = [&](int i) { return rows_[static_cast<std::size_t>(i)]; };
  for (const bool side : {false, true}) {
    const TableEdge e = edge_of(side, nu, at_row);
    edge_table_[side] = e.table;
    edge_asymptote_[side] = e.asymptote;
  }
}

KalkerCoefficients KalkerCoefficientTable::at(double a_over_b) const {
  return lookup(
      a_over_b, nu_, [&](int i) { return rows_[static_cast<std::size_t>(i)]; },
      [&](bool side) { return TableEdge{edge_table_[side], edge_asymptote_[side]}; });
}

}  // namespace wheelset::contact
