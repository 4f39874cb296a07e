#include <catch2/catch.hpp>

#include "calibration/labdata/hiramatsu_oka.hpp"

using namespace bpmcal::calib;

TEST_CASE("Hiramatsu-Oka strength by hand (thesis Eq. 19)", "[labdata]") {
  // 8000 N on a 23 mm rock (thesis 5.2.1): pi * 0.023^2 = 1.66190251e-3 m2,
  // 2.8 * 8000 = 22400 N, 22400 / 1.66190251e-3 = 13.4785 MPa (the thesis calls it ~13.29).
  CHECK(hiramatsu_oka_strength(8000.0, 0.023) == Approx(13.4785e6).epsilon(1e-5));
  // 1 N on D = 1 m: 2.8 / pi = 0.891267 Pa.
  CHECK(hiramatsu_oka_strength(1.0, 1.0) == Approx(0.8912676813).epsilon(1e-9));
  // Inverse: the force of 13.29 MPa at 23 mm, 13.29e6 * 1.66190251e-3 / 2.8 = 7888.0 N.
  CHECK(hiramatsu_oka_force(13.29e6, 0.023) == Approx(7888.0).epsilon(1e-4));
  CHECK(hiramatsu_oka_force(hiramatsu_oka_strength(1234.5, 0.031), 0.031) == Approx(1234.5).epsilon(1e-14));
}
