#pragma once
// The virtual single particle breakage (SPB) test: the lab's crushing rig (thesis 2.3.1, 5.1)
// as a protocol over the engine, kept apart from the physics.
//
// One test:
//  1. the cluster template (sphere centres and radii in its own frame) is rotated by the
//     placement's orientation and scaled so that its envelope (max z + r - min z - r) equals the
//     requested height (or kept at its own scale);
//  2. a World is built: rock spheres (thesis Table 6 material unless given), a fixed steel
//     bottom plate touching the lowest sphere and a steel top plate touching the highest, both
//     infinite half-spaces (no long empty approach); gravity is OFF by default (the rock is
//     held between the plates from the first contact on; with gravity on it would have to be
//     settled first, which changes nothing but the first newtons);
//  3. bonds are formed at t_bond = 0 between every pair whose contact radii overlap
//     (engine/bond_model.hpp), with strengths drawn from the placement's strength seed;
//  4. the plate press (plate_press.hpp) closes the plates until the rock breaks or reaches the
//     compression limit; the force-displacement log is labdata's SpbRecord;
//  5. fragments: connected components over the intact bonds (engine/fragments.hpp), t10 with
//     the measured height as the original size.
//
// Time step: dt = dt_fraction x min(Rayleigh step, bond step). The bond step
// (engine/bond_time_step.hpp) is already the Gershgorin bound sqrt(2) min sqrt(m/k) of velocity
// Verlet, so a fraction of 0.7 is stable where the usual Rayleigh fraction is 0.2 (0.3 and 0.8
// gave the same peak force within 0.1 % on the 26 mm rock; bench spb --dt-fraction).
// Mass scaling (mass_scale > 1) multiplies the sphere density: dt grows by sqrt(mass_scale),
// and inertia effects grow like a plate speed sqrt(mass_scale) times higher; it is reported in
// every output and must pass the same quasi-static check (bench spb --quasi-static).
#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "calibration/labdata/spb_record.hpp"
#include "calibration/protocols/plate_press.hpp"
#include "engine/bond_formation.hpp"
#include "engine/fragments.hpp"
#include "engine/geometry/cluster_template.hpp"
#include "engine/material.hpp"
#include "engine/parallel_bond.hpp"

namespace bpmcal::calib {

// The rock a test presses: the engine's cluster template, what a cluster file holds (thesis
// 3.2.1 ix): name, sphere centres and radii in the template frame (m), an optional bond network
// the protocol does not read (it forms its own bonds).
// Its volume_centre() is the pivot of its rotations.
using engine::ClusterTemplate;

// The material a calibration varies: contact law (thesis Table 6) and bonds.
struct SpbMaterial {
  engine::Material rock = engine::Material::rock();
  engine::Material steel = engine::Material::steel();
  engine::Interaction rock_rock = engine::Interaction::rock_rock();
  engine::Interaction rock_steel = engine::Interaction::rock_steel();
  engine::BondParams bond;                // kn, ks (N/m^3), damping ratio
  engine::BondFormationParams formation;  // contact factor, bond radius, strengths; its seed is
                                          // replaced by the placement's strength seed
};

struct SpbOptions {
  PressOptions press;
  bool gravity = false;          // -9.81 m/s^2 along z when true
  double dt_fraction = 0.7;      // of the critical step (see the note above) (-)
  double mass_scale = 1.0;       // density multiplier (-), reported in every output
  double local_damping = 0.0;    // Cundall local damping alpha in [0, 1) (-), 0 = none
  double overlap_tolerance = 0.05;  // largest allowed overlap / smaller radius in a template (-)
  // Verlet skin / smallest radius (-). The moving plate uses up the skin, so a wide one saves
  // neighbour rebuilds; the spheres of a bonded rock hardly move relative to each other.
  double skin_fraction = 0.5;
  // Broken = split: the largest fragment holds less than this mass fraction (-). A chip off a
  // corner drops the plate force but leaves the rock whole; the press then reloads it.
  double split_fraction = 0.8;
  // A sphere faster than this stops the test as unstable (m/s); 0: the engine's automatic limit
  // (engine/world.hpp). A bond disc wider than a small sphere (radius_above_spheres) can launch
  // that sphere past 100 m/s when it breaks, by its stored energy sigma_c^2 A / (2 kn), at any
  // time step: the same sphere at the same time at 0.7 and 0.35 of the critical step (thesis
  // Table 6's radius on the 40 mm BPM_coarse cylinder). The thesis met such flying spheres as
  // "particles exploding" (section 6) and capped the speed; raising this limit lets them fly.
  double blowup_speed = 0.0;
  // Hertz-Mindlin between bonded spheres too (true), in parallel with their bond, as in the BPM
  // of Potyondy & Cundall (2004, 2.2: the parallel bond acts in parallel with the contact
  // springs of touching grains), instead of the bond alone (false, thesis 2.2.5: "Before
  // bond-formation and after bond breakage the particles interact according to the Hertz-Mindlin
  // no slip contact model", engine/bond_model.hpp). A variant for comparisons
  // (docs/notes/2026-12-24-thesis-replication-2.md); a bond's break still restarts the contact's
  // tangential history (World::include_pair).
  bool contacts_while_bonded = false;
};

// One SPB test's setup: the material and the protocol's options. The mass scale lives here once,
// in options.mass_scale; results report the value they ran with.
struct SpbSetup {
  SpbMaterial material;
  SpbOptions options;
};

// Empty when valid, else one line "field = value: rule".
std::string validate(const SpbOptions& o);
// Checks a template against the material: at least 2 spheres, positive radii, no overlap above
// the tolerance, a bond radius not larger than the spheres (multiplier <= 1, or an absolute
// radius not above the largest sphere) unless formation.radius_above_spheres. Empty when valid.
std::string validate_template(const ClusterTemplate& t, const SpbMaterial& m, const SpbOptions& o);

// Where and how one test's rock lies.
struct SpbPlacement {
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
  double height_m = 0.0;             // requested envelope height along the press axis; 0: as is
  std::uint64_t strength_seed = 1;   // per-bond strength draws
};

struct SpbResult {
  SpbRecord record;            // the lab record (id and mass set by the caller / batch)
  PressResult press;           // stop reason, peak, broken-bond timeline (record moved out)
  engine::FragmentAnalysis fragments;
  double scale = 1.0;          // template scale applied (-)
  double mass_kg = 0.0;        // rock mass at the unscaled density: of the template's envelope, else of its spheres (kg)
  double envelope_height_m = 0.0;  // initial plate gap (m)
  std::size_t spheres = 0, bonds = 0, broken_bonds = 0;
  std::size_t broken_tension = 0, broken_shear = 0;
  std::vector<engine::BondBreak> breaks;  // every breakage event in order
  double dt = 0.0;             // (s)
  double mass_scale = 1.0;
  double t10 = 0.0;            // % passing height / 10
  std::vector<std::pair<std::string, double>> stage_seconds;  // where the time went (s)
  // Final state for output (ParaView): positions, radii, fragment label, bond state.
  std::vector<engine::Vec3> final_x;
  std::vector<double> final_r;
  engine::Bonds final_bonds;
};

// A uniformly random rotation (Shoemake 1992, "Uniform random rotations") from three uniform
// doubles in [0, 1).
Eigen::Quaterniond uniform_rotation(double u1, double u2, double u3);

// Runs one test. Input must be validated (validate, validate_template, validate of the material's
// bond and formation parameters). keep_state: fill final_x / final_r / final_bonds.
SpbResult run_spb_test(const ClusterTemplate& t, const SpbMaterial& m, const SpbOptions& o,
                       const SpbPlacement& p, bool keep_state = false);

}  // namespace bpmcal::calib
