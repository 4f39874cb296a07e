#pragma once
// Fragment (progeny) analysis after breakage: the connected components of the graph whose nodes
// are spheres and whose edges are the intact bonds (union-find with path halving and union by
// index, so labels are deterministic: fragment k is the k-th component in the order of its
// lowest sphere index). An unbonded sphere is a fragment of one.
//
// Size of a fragment: its equivalent sphere diameter d = (6 V / pi)^(1/3), V the solid volume of
// its spheres. t10 (Narayanan & Whiten 1988): the mass percent of progeny finer than one tenth of
// the original size, here "finer" meaning equivalent diameter < original_size / 10 (a DEM stand-in
// for sieving; state which original size is used, e.g. the rock's equivalent diameter or height).
#include "engine/parallel_bond.hpp"

#include <cstdint>
#include <vector>

namespace bpmcal::engine {

struct Fragment {
  std::uint32_t first_sphere = 0;  // lowest sphere index in the fragment
  std::size_t sphere_count = 0;
  double mass = 0.0;      // (kg)
  double volume = 0.0;    // solid volume of its spheres (m^3)
  double diameter = 0.0;  // equivalent sphere diameter (6 V / pi)^(1/3) (m)
};

struct FragmentAnalysis {
  std::vector<std::uint32_t> label;  // fragment index of every analysed sphere (others: npos32)
  std::vector<Fragment> fragments;   // in label order
  double total_mass = 0.0;           // (kg)
  double largest_mass_fraction = 0.0;  // heaviest fragment / total mass (-)

  static constexpr std::uint32_t npos32 = 0xFFFFFFFFu;

  // Mass fraction (0..1) of fragments with diameter < size.
  double passing_fraction(double size) const;
  // t10 in percent: 100 x passing_fraction(original_size / 10).
  double t10(double original_size) const;
  // Cumulative mass-fraction passing at each of `sizes` (m), in the given order.
  std::vector<double> size_distribution(const std::vector<double>& sizes) const;
};

// Fragments over all spheres, or over those with include[k] != 0 when `include` is non-empty
// (e.g. a rock's spheres in a scene with other particles); bonds touching excluded spheres are
// ignored.
FragmentAnalysis analyse_fragments(const Spheres& s, const Bonds& bonds,
                                   const std::vector<std::uint8_t>& include = {});

// The same on a bare graph: node masses and volumes and edges (a, b), for tests and tools.
FragmentAnalysis analyse_components(const std::vector<double>& mass, const std::vector<double>& volume,
                                    const std::vector<std::pair<std::uint32_t, std::uint32_t>>& edges);

}  // namespace bpmcal::engine
