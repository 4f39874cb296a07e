// Fragment analysis: connected components over intact bonds on known graphs, and t10.
#include "engine/fragments.hpp"

#include <catch2/catch.hpp>
#include <cmath>

using namespace bpmcal::engine;

namespace {
constexpr double kPi = 3.14159265358979323846;
double ball_volume(double d) { return kPi * d * d * d / 6.0; }
}  // namespace

TEST_CASE("fragments: known graph gives known components with deterministic labels", "[fragments]") {
  // nodes 0..7; edges {0-3, 3-5}, {1-2}, {6-7}, node 4 alone; labels by lowest member
  const std::vector<double> mass{1, 2, 3, 4, 5, 6, 7, 8};
  const std::vector<double> vol(8, 1e-9);
  const auto fa = analyse_components(mass, vol, {{5, 3}, {0, 3}, {2, 1}, {7, 6}});
  REQUIRE(fa.fragments.size() == 4);
  CHECK(fa.label == std::vector<std::uint32_t>{0, 1, 1, 0, 2, 0, 3, 3});
  CHECK(fa.fragments[0].sphere_count == 3);
  CHECK(fa.fragments[0].mass == 1 + 4 + 6);
  CHECK(fa.fragments[1].mass == 2 + 3);
  CHECK(fa.fragments[2].mass == 5);
  CHECK(fa.fragments[3].first_sphere == 6);
  CHECK(fa.total_mass == 36);
  CHECK(fa.largest_mass_fraction == Approx(15.0 / 36.0));
  CHECK(fa.fragments[0].diameter == Approx(std::cbrt(6.0 * 3e-9 / kPi)));
}

TEST_CASE("fragments: broken bonds split a bonded chain", "[fragments]") {
  Spheres s;
  for (int k = 0; k < 6; ++k) s.add(Vec3(2e-3 * k, 0, 0), 1e-3, 2630.0, 0, k);
  Bonds b;
  for (std::uint32_t k = 0; k + 1 < 6; ++k) b.add(s, k, k + 1, 1e-3, 36e6, 24e6);
  b.rebuild_adjacency(s.size());
  CHECK(analyse_fragments(s, b).fragments.size() == 1);
  b.intact[2] = 0;  // 2-3 broken
  b.intact_count -= 1;
  const auto fa = analyse_fragments(s, b);
  REQUIRE(fa.fragments.size() == 2);
  CHECK(fa.fragments[0].sphere_count == 3);
  CHECK(fa.largest_mass_fraction == Approx(0.5));
  // equal spheres: each half has three sphere volumes
  CHECK(fa.fragments[1].volume == Approx(3 * ball_volume(2e-3)));
  // excluding spheres 0-1 leaves {2} and {3,4,5}
  std::vector<std::uint8_t> include{0, 0, 1, 1, 1, 1};
  const auto part = analyse_fragments(s, b, include);
  REQUIRE(part.fragments.size() == 2);
  CHECK(part.label[0] == FragmentAnalysis::npos32);
  CHECK(part.fragments[0].sphere_count == 1);
  CHECK(part.fragments[1].sphere_count == 3);
}

TEST_CASE("fragments: t10 and size distribution of a known progeny", "[fragments]") {
  // Progeny of equivalent diameters 10, 10, 5, 2, 1 mm with volumes (and unit density masses)
  // of the balls: original size 30 mm, so t10 passes below 3 mm: the 2 and 1 mm pieces.
  std::vector<double> d{10e-3, 10e-3, 5e-3, 2e-3, 1e-3};
  std::vector<double> vol, mass;
  for (double x : d) {
    vol.push_back(ball_volume(x));
    mass.push_back(ball_volume(x) * 2630.0);
  }
  const auto fa = analyse_components(mass, vol, {});
  double total = 0.0;
  for (double m : mass) total += m;
  CHECK(fa.t10(30e-3) == Approx(100.0 * (mass[3] + mass[4]) / total));
  const auto psd = fa.size_distribution({1.5e-3, 6e-3, 20e-3});
  CHECK(psd[0] == Approx(mass[4] / total));
  CHECK(psd[1] == Approx((mass[2] + mass[3] + mass[4]) / total));
  CHECK(psd[2] == Approx(1.0));
  CHECK(fa.largest_mass_fraction == Approx(mass[0] / total));
  for (std::size_t k = 0; k < d.size(); ++k) CHECK(fa.fragments[k].diameter == Approx(d[k]));
}
