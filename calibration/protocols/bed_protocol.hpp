#pragma once
// The particle bed (piston-and-die) test: interparticle breakage (thesis 2.3.2; the choke level
// of 2.1.1 is where a cone crusher's breakage turns from interparticle to single particle) as a
// protocol over the engine, kept apart from the physics like the SPB test (spb_protocol.hpp).
//
// One test:
//  1. feed: `particles` sizes drawn from the feed's sieve classes with exact class counts
//     (sieve_analysis.hpp); particle k is template k mod T, turned by a uniform random rotation
//     (Shoemake 1992) and scaled so that its equivalent diameter (6 V / pi)^(1/3) of solid
//     sphere volume equals its size, the same measure the product analysis sieves fragments by
//     (an unbroken particle stays in its feed class);
//  2. pour: the particles are dropped one by one into the die (bed_deposition.hpp; each keeps
//     the lowest rest over `candidates` positions x `orientations` turns), then bonds
//     form inside each particle only (never between particles) at t_bond = 0;
//  3. settle under gravity: `gravity_factor` x g and Cundall local damping shorten the settle
//     (the bed's weight is a few newtons against kilonewtons of piston load, so the settled
//     structure, not the way it got there, is what matters); it ends when the kinetic energy per
//     unit mass falls below `kinetic_per_mass` (after `min_time`) or at `max_time`; then gravity
//     returns to g and the settling damping is removed;
//  4. compress: the piston (an infinite steel plane) is put just above the highest sphere and
//     moves down at `speed` after a short ramp; the bed height is the piston-floor gap when the
//     piston force first reaches `contact_threshold_N` (as the SPB height at 50 N); bed strain =
//     piston travel since then / bed height; pressure = force / die area (for an unconfined bed
//     the nominal area of the die it was poured in); it stops at the target force, pressure or
//     strain, or at `max_strain`;
//  5. measure: piston force, pressure, strain, the piston's work (World wall work, trapezoidal in
//     force, so it is the integral of F dx) and broken bonds at every sample; fragments at
//     `analysis_points` points spread over the way to the target (t10 against specific energy);
//     the final product as a sieve table.
//
// Unconfined (confined = false): the particles are poured into the same die footprint (the
// deposit needs a boundary) but there is no die wall in the DEM: the heap slumps while settling
// and is then pressed between the floor and the piston.
//
// Specific energy = piston work / bed mass (J/kg), with the unscaled mass under mass scaling.
// The bed's mass is its rocks' as a lab weighs them: each particle's spheres times its
// template's envelope volume over their own (BedParticle::mass_factor; the SPB test's rule,
// spb_protocol.cpp), and every fragment's mass carries its particle's factor, so feed, product
// and bed agree. Sizes stay the spheres' equivalent diameters, feed and product alike.
// t10 = percent of the bed mass in fragments finer than reference / 10, reference = the feed's
// mass-weighted mean of its classes' geometric mean sizes unless given (t10_reference_m).
// Time step: dt_fraction x min(Rayleigh, bond step), as the SPB test.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "calibration/labdata/sieve_analysis.hpp"
#include "calibration/protocols/spb_protocol.hpp"
#include "engine/world.hpp"

namespace bpmcal::calib {

struct BedGeometry {
  double die_diameter = 0.15;  // inner diameter of the die (m)
  bool confined = true;        // false: no die wall (unconfined bed between plates)
};

struct BedFeed {
  SieveAnalysis sieves;        // the feed as sieve classes (top sieve and pan empty), any mass unit
  std::size_t particles = 60;  // meta-particles (-)
  std::uint64_t seed = 1;      // sizes, orientations, drop positions, bond strengths
};

struct SettleOptions {
  double gravity_factor = 50.0;     // settling gravity / 9.81 m/s^2 (-)
  double local_damping = 0.2;       // Cundall local damping while settling (-), in [0, 1); it
                                    // also slows the fall (by 1 - alpha), so keep it small
  double kinetic_per_mass = 1e-3;   // settled below this kinetic energy per mass (J/kg)
  double min_time = 2e-3;           // (s)
  double max_time = 0.01;           // (s)
  int candidates = 32;              // drop positions tried per orientation (-)
  int orientations = 8;             // orientations tried per particle, lowest centre kept (-)
};

enum class BedTarget { force, pressure, strain };

struct PistonOptions {
  double speed = 0.5;                 // piston speed (m/s)
  BedTarget target = BedTarget::strain;
  double target_value = 0.1;          // N, Pa or strain (-)
  double contact_threshold_N = 50.0;  // bed height = gap at this piston force (N)
  double max_strain = 0.6;            // safety stop (-)
  double sample_spacing = 0.0;        // piston travel between samples (m); 0: initial bed top / 2000
  std::size_t analysis_points = 20;   // fragment analyses over the way to the target (-)
  double start_clearance = 0.0;       // piston start above the highest sphere (m); 0: 0.1 r_min
  double local_damping = 0.0;         // Cundall local damping while compressing (-), 0 = none
};

struct BedOptions {
  SettleOptions settle;
  PistonOptions piston;
  double dt_fraction = 0.7;        // of the critical step (-), as spb_protocol.hpp
  double mass_scale = 1.0;         // density multiplier (-), reported
  double skin_fraction = 0.5;      // Verlet skin / smallest radius (-)
  int threads = 1;                 // OpenMP threads inside the World (results do not depend on it)
  std::vector<double> product_sieves_m;  // descending; empty: the feed's sieves, then /sqrt(2) down to the smallest sphere
  double t10_reference_m = 0.0;    // (m); 0: from the feed (see above)
  std::size_t snapshots = 0;       // ParaView states kept: 0 none, 1 final, 2 settled + final, n > 2 adds n - 2 between
  // Progress for the command's line (may be empty): stage "settle" or "compress" and the
  // fraction of the whole test done. Settling counts as the first half (its fraction
  // simulated time / settle.max_time, a bound: an early settle jumps ahead, never back), the
  // compression as the second (the way to the target, as the analysis points measure it).
  std::function<void(const char*, double)> progress;
};

// Empty when valid, else "field = value: rule".
std::string validate(const BedGeometry& g);
std::string validate(const BedFeed& f);
std::string validate(const BedOptions& o);

struct BedSample {
  double time_s = 0.0;
  double travel_m = 0.0;     // piston travel since the bed height was taken (m), > 0 into the bed
  double force_N = 0.0;      // on the piston (N)
  double pressure_Pa = 0.0;  // force / die area (Pa)
  double strain = 0.0;       // travel / bed height (-)
  double work_J = 0.0;       // piston work on the bed since the start of the compression (J)
  std::uint32_t broken_bonds = 0;  // since formation (settling included)
};

struct BedEnergyPoint {
  double strain = 0.0;
  double force_N = 0.0;
  double specific_energy_J_kg = 0.0;
  double t10_percent = 0.0;
  double largest_mass_fraction = 0.0;
  std::size_t fragments = 0;
  std::uint32_t broken_bonds = 0;
  // t10 as a lab reads it: the fragments sieved on the product sieves, percent passing at
  // reference / 10 by SieveAnalysis::passing_at (log-linear between sieves). The calibration
  // compares this one with a lab record, so both sides are measured the same way.
  double t10_sieved_percent = 0.0;
};

struct BedParticle {
  std::size_t template_index = 0;
  double size_m = 0.0;    // equivalent diameter of its spheres (m)
  double mass_kg = 0.0;   // unscaled (kg): density x its envelope's volume, as the lab weighs a rock
  std::size_t spheres = 0;
  // Envelope volume / its spheres' volume (>= 1; 1 when the template states no envelope,
  // cluster_template.hpp): the rock the spheres stand for weighs this much more than they do.
  // Its fragments' masses carry the same factor, so the bed's mass, the feed's and the
  // product's agree and the specific energy is work per rock mass (the SPB test's rule).
  double mass_factor = 1.0;
};

struct BedSnapshot {
  std::string label;  // "settled", "step-N", "final"
  double time_s = 0.0;
  std::vector<engine::Vec3> x;
  engine::FragmentAnalysis fragments;
  engine::Bonds bonds;  // i, j, intact, sigma only
};

struct BedResult {
  bool ok = true;
  std::string stop_reason;  // "target force", "target pressure", "target strain", "max strain",
                            // "no contact", "unstable: ...", "deposition: ..."
  std::vector<BedParticle> particles;
  std::vector<BedSample> samples;        // from the contact sample on
  std::vector<BedEnergyPoint> t10_curve;
  SieveAnalysis feed;                    // the poured particles, sieved like the product (kg)
  SieveAnalysis product;                 // the final fragments (kg)
  engine::FragmentAnalysis fragments;    // final, unscaled rock masses (BedParticle::mass_factor)
  double t10_reference_m = 0.0;
  double t10_percent = 0.0;              // final
  double specific_energy_J_kg = 0.0;     // final
  double bed_mass_kg = 0.0;              // unscaled, the particles' rock masses
  double bed_height_m = 0.0;             // piston-floor gap at the contact threshold
  double solid_volume_m3 = 0.0;          // of all spheres
  double bed_solid_fraction = 0.0;       // solid volume / (die area x bed height) (-), the
                                         // packing a lab bed's bulk density / solid density gives
  double die_area_m2 = 0.0;
  double deposit_top_m = 0.0;            // highest sphere surface after pouring
  double settled_top_m = 0.0;            // after settling
  double settle_time_s = 0.0;
  std::uint32_t settle_broken_bonds = 0;
  std::size_t spheres = 0, bonds = 0, broken_bonds = 0;
  std::vector<engine::BondBreak> breaks;
  double dt = 0.0;
  std::uint64_t settle_steps = 0, compress_steps = 0;
  double mass_scale = 1.0;
  std::vector<std::pair<std::string, double>> stage_seconds;
  std::vector<double> radii;             // per sphere, for snapshots (m)
  std::vector<BedSnapshot> snapshots;
};

// Runs one bed test. Input must be validated (validate above, validate_template for every
// template with an SpbOptions of the same overlap tolerance, the material's bond parameters).
BedResult run_bed_test(const std::vector<ClusterTemplate>& templates, const SpbMaterial& m,
                       const BedGeometry& g, const BedFeed& feed, const BedOptions& o);

// The compression stage alone, on a World that holds a bed, a floor and a piston (indices into
// w.walls; the piston an infinite plane facing -z, already placed and fixed). It programmes the
// piston, samples, stops as the options say. analyse(sample) is called at the analysis points
// (may be empty), snapshot(k) when snapshot k of `snapshot_count` intermediate ones is due,
// progress(fraction of the way to the target) every 64 steps.
struct CompressionResult {
  bool ok = true;
  std::string stop_reason;
  bool contact = false;
  double height_m = 0.0;
  std::vector<BedSample> samples;
  std::uint64_t steps = 0;
};
CompressionResult compress_bed(engine::World& w, std::size_t piston, std::size_t floor, double area_m2,
                               const PistonOptions& o, double initial_top_m,
                               const std::function<std::uint32_t()>& broken_count = {},
                               const std::function<void(const BedSample&)>& analyse = {},
                               std::size_t snapshot_count = 0,
                               const std::function<void(std::size_t)>& snapshot = {},
                               const std::function<void(double)>& progress = {});

// The default product sieves: the feed's sieves, then apertures divided by sqrt(2) until one is
// below `smallest_m` (the smallest possible fragment, one sphere).
std::vector<double> default_product_sieves(const SieveAnalysis& feed, double smallest_m);

}  // namespace bpmcal::calib
