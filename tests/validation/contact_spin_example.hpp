#pragma once
// CONTACT's FASTSIM example with large spin (data/contact/fastsim_contact_reference.txt): a = 8 mm, b = 4 mm,
// FN = 82 kN, G = 82 GPa, nu = 0.28, mu = 0.3, creepages xi = 0, eta = -6.25e-4, phi = 0.625 1/m.
#include "wheelset/contact/creep_law.hpp"

namespace wheelset::contact::test_fixture {

inline ContactInput contact_spin_example() {
  ContactInput c;
  c.N = 82000;
  c.a = 8e-3;
  c.b = 4e-3;
  c.elastic = Elastic::from_G_nu(8.2e10, 0.28);
  c.mu = 0.3;
  return c;
}
inline constexpr Creepage contact_spin_creepage{0.0, -6.25e-4, 0.625};  // CPHI = 6.25e-4 1/mm

}  // namespace wheelset::contact::test_fixture
