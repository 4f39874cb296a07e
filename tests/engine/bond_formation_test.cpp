// Bond formation at t_bond: which pairs bond, bond radius modes, reference state.
#include "engine/bond_formation.hpp"

#include <catch2/catch.hpp>
#include <cmath>

using namespace bpmcal::engine;

TEST_CASE("bond formation: a cubic lattice bonds its nearest neighbours only", "[bond_formation]") {
  // 4 x 4 x 4 spheres of radius R at spacing 2R: 3 x 4 x 4 x 3 = 144 nearest-neighbour pairs;
  // diagonal neighbours are 2.83 R apart, beyond any contact factor below 1.41.
  Spheres s;
  const double r = 1e-3;
  for (int z = 0; z < 4; ++z)
    for (int y = 0; y < 4; ++y)
      for (int x = 0; x < 4; ++x) s.add(Vec3(x, y, z) * 2 * r, r, 2630.0, 0, s.size());
  BondFormationParams p;
  p.contact_factor = 1.05;
  const Bonds b = form_bonds(s, p);
  CHECK(b.size() == 144);
  CHECK(b.intact_count == 144);
  for (std::size_t k = 0; k < b.size(); ++k) {
    CHECK(b.i[k] < b.j[k]);
    CHECK(b.rest_length[k] == Approx(2 * r));
    CHECK(b.radius[k] == Approx(r));  // multiplier 1 x min(R_i, R_j)
    if (k > 0) CHECK((b.i[k - 1] < b.i[k] || (b.i[k - 1] == b.i[k] && b.j[k - 1] < b.j[k])));
  }
  // adjacency: a corner sphere has 3 bonds, an inner one 6
  CHECK(b.adj_offset[1] - b.adj_offset[0] == 3);
  const std::size_t inner = 1 + 4 + 16;
  CHECK(b.adj_offset[inner + 1] - b.adj_offset[inner] == 6);
  CHECK(b.bonded(0, 1));
  CHECK(b.bonded(1, 0));
  CHECK_FALSE(b.bonded(0, 5));
}

TEST_CASE("bond formation: the contact factor decides gaps, and the filter selects", "[bond_formation]") {
  Spheres s;
  const double r = 1e-3;
  s.add(Vec3(0, 0, 0), r, 2630.0, 0, 0);
  s.add(Vec3(2.06 * r, 0, 0), r, 2630.0, 0, 1);     // gap 0.06 R: bonds at factor 1.05 (2.1 R)
  s.add(Vec3(2.06 * r + 2.3 * r, 0, 0), r, 2630.0, 0, 2);  // 2.3 R from sphere 1: no bond
  BondFormationParams p;
  p.contact_factor = 1.0;
  CHECK(form_bonds(s, p).size() == 0);
  p.contact_factor = 1.05;
  CHECK(form_bonds(s, p).size() == 1);
  p.contact_factor = 1.2;
  CHECK(form_bonds(s, p).size() == 2);
  CHECK(form_bonds(s, p, [](std::uint32_t a, std::uint32_t) { return a != 0; }).size() == 1);
}

TEST_CASE("bond formation: absolute and multiplier bond radius", "[bond_formation]") {
  Spheres s;
  s.add(Vec3(0, 0, 0), 2e-3, 2630.0, 0, 0);
  s.add(Vec3(2.8e-3, 0, 0), 0.8e-3, 2630.0, 0, 1);
  BondFormationParams p;
  p.radius_mode = BondFormationParams::RadiusMode::absolute;
  CHECK(form_bonds(s, p).radius[0] == 6.4e-3);  // thesis Table 6
  p.radius_mode = BondFormationParams::RadiusMode::multiplier;
  p.radius_multiplier = 0.5;
  CHECK(form_bonds(s, p).radius[0] == Approx(0.4e-3));
  const BondSection sec = bond_section(0.4e-3);
  const double pi = 3.14159265358979323846;
  CHECK(sec.area == Approx(pi * 0.16e-6));
  CHECK(sec.inertia == Approx(pi * std::pow(0.4e-3, 4) / 4));
  CHECK(sec.polar == Approx(pi * std::pow(0.4e-3, 4) / 2));
}

TEST_CASE("bond formation: validation names the field", "[bond_formation]") {
  BondFormationParams p;
  CHECK(validate(p).empty());
  p.contact_factor = 0.9;
  CHECK(validate(p).find("contact_factor") == 0);
  p = BondFormationParams{};
  p.radius_multiplier = 0.0;
  CHECK(validate(p).find("radius_multiplier") == 0);
  p = BondFormationParams{};
  p.tau_c = StrengthDistribution::uniform_range(3.0, 1.0);
  CHECK(validate(p).find("tau_c.high") == 0);
}
