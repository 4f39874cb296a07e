#pragma once
// Parallel bonds of Potyondy & Cundall (2004), as used in thesis section 2.2.5 (Eq. 12-18).
//
// Design note
// -----------
// A bond is a persistent record keyed by its canonical pair (i < j), stored in structure-of-arrays
// form (`Bonds`). It is created once, at t_bond, with its reference state (rest length, frame
// normal, zero loads) and from then on carries four loads, all as acting ON SPHERE j:
//   fn  normal force, a scalar along n = (x_j - x_i)/|x_j - x_i|, TENSION POSITIVE (N);
//   fs  shear force, a vector in the plane normal to n (N);
//   mt  twisting moment, a scalar about n (N m);
//   mb  bending moment, a vector in the plane normal to n (N m).
// Sphere i receives the opposite loads; the shear force also acts at the bond centre
// x_c = x_i + (R_i + (d - R_i - R_j)/2) n, so both spheres feel its moment about their centre.
//
// Per step (`bond_stage`):
//  1. frame update: fs and mb are carried from the previous frame n_prev into the current one by
//     the rotation taking n_prev onto n (for v perpendicular to n_prev: v - (n . v)(n_prev + n) /
//     (1 + n_prev . n), the same rotation as Rodrigues' formula) followed by the rigid spin of the
//     pair about n, (w_i + w_j)/2 . n dt -- "the shear force vector is rotated to the new shear
//     plane" (Potyondy & Cundall 2004, parallel-bond update; as in PFC);
//  2. increments (thesis Eq. 13-16; P&C 2004 parallel-bond force-displacement law):
//       dFs = -ks A vs dt,  dMt = -ks J wt dt,  dMb = -kn I wb dt,
//     with vs the shear part of the velocity of j relative to i at x_c and wt, wb the twist and
//     bending parts of w_j - w_i; velocities are those the integrator holds when forces are
//     evaluated (mid-step in velocity Verlet, so vs dt is the step's displacement increment),
//     split into normal and shear parts in the mid-step frame (n_prev + n)/|n_prev + n|, which
//     makes a rigid rotation of the pair load-free to second order in the step;
//  3. the normal force is kept in its total form fn = kn A (d - d0): d(d)/dt = v_rel . n exactly,
//     so this is the time integral of thesis Eq. 12 without the drift of summing increments;
//  4. maximum stresses (thesis Eq. 17-18, P&C 2004; tension positive):
//     sigma = fn/A + |mb| R_b / I,  tau = |fs|/A + |mt| R_b / J (2M/J = M/I in the thesis); the bond breaks when sigma >= sigma_c or tau >= tau_c,
//     i.e. when max(sigma/sigma_c, tau/tau_c) >= 1 (mode: the larger ratio);
//  5. optional viscous bond damping (see BondParams::damping_ratio) adds dashpot loads on the
//     relative velocities to the output only, never to the stored spring loads or the stresses.
//
// Layout and cost: the bond state is stored as structure of arrays (one array per component),
// so that the kernel streams it for a contiguous run of bonds; bonds are taken in blocks of
// at most kBondBlock (parallel_bond.cpp; blocks never straddle a segment, see
// Bonds::segment_begin). For each block a scalar pass stages the spheres' kinematics (gathered
// by index), two straight-line loops (the step's kinematics, then steps 1-5; flags are 0/1
// products, not branches) run over the whole block reading the state and storing the new one
// unconditionally -- the old one set aside in the block and put back where the new one does not
// hold (a conditional store would compile to a masked store, slow on AMD cores) -- (compiled for
// AVX-512, AVX2 and the baseline and picked at run time, floating-point contraction off so every
// variant gives the same bits), and a scalar pass counts breaking bonds and adds the loads to
// the spheres. The frame spin uses its Taylor series (exact to rounding for
// |phi| < 1e-2) and 1/(1 + n_prev . n) two Newton steps (exact to rounding for a turn below
// 0.8 deg per step); a bond of a block outside either range is evaluated again alone with cos,
// sin and the division.
//
// Determinism: steps 1-5 touch only the bond's own record, and the blocks depend on the bonds
// alone (see Bonds::segment_begin). One thread: the loads are added to the spheres block by
// block in bond order (f and t of the current sphere i held in registers along its run of bonds:
// the same additions in the same order). Several threads, when the bonds fall into several
// segments (a bed of rocks): the segments share no sphere, so each thread takes whole segments
// and adds their loads straight to the spheres, in bond order within each -- every sphere sees
// the additions of the one-thread path, in its order. Several threads on a single segment (one
// rock): blocks are evaluated in parallel into per-bond output slots (out_*), and every sphere
// then sums the slots of its bonds in ascending bond order -- again the one-thread order. In all
// paths breakage is recorded serially in bond order after the loads, and the energy totals are
// summed within each block in bond order, over the blocks of a segment in order and over the
// segments in order, so the result is bit-identical for any thread count. A bond that breaks
// applies no load in that step; afterwards the pair interacts by Hertz-Mindlin only (thesis
// 2.2.5).
#include "engine/spheres.hpp"

#include <Eigen/Geometry>

#include <cstdint>
#include <string>
#include <vector>

namespace bpmcal::engine {

// Stiffness and damping of the bond material; strengths live per bond (see bond_formation.hpp).
struct BondParams {
  double kn = 1670e9;  // normal stiffness per unit area (N/m^3); thesis Table 6
  double ks = 667e9;   // shear stiffness per unit area (N/m^3); thesis Table 6
  // Critical-damping ratio of a viscous dashpot in parallel with each of the bond's four springs,
  // c = 2 zeta sqrt(k m*) with m* (or I*) the reduced mass (inertia) of the pair; 0 = none
  // (the thesis). For quasi-static verification only: it dissipates rigid relative motion.
  double damping_ratio = 0.0;
};

// Empty when valid, else "field = value: rule".
std::string validate(const BondParams& p);

enum class BreakMode : std::uint8_t { tension, shear };

struct BondBreak {
  std::size_t bond = 0;         // index into Bonds
  double time = 0.0;            // simulation time of breakage (s)
  BreakMode mode = BreakMode::tension;
  Vec3 position = Vec3::Zero(); // bond centre at breakage (m)
  double sigma = 0.0;           // normal stress at breakage, tension positive (Pa)
  double tau = 0.0;             // shear stress at breakage (Pa)
};

struct Bonds {
  // identity and geometry (set at formation)
  std::vector<std::uint32_t> i, j;    // sphere indices, i < j
  std::vector<double> radius;         // bond disc radius R_b (m)
  std::vector<double> inv_radius;     // 1 / R_b (1/m), kept by add() for the kernel
  std::vector<double> rest_length;    // centre distance at formation d0 (m)
  std::vector<double> sigma_c;        // tensile strength (Pa)
  std::vector<double> tau_c;          // shear strength (Pa)
  // state, one array per component (see the layout note above)
  std::vector<std::uint8_t> intact;   // 1 while the bond holds
  std::vector<double> nx, ny, nz;     // unit normal of the frame the vectors below are in
  std::vector<double> fn;             // normal force on j, tension positive (N)
  std::vector<double> fsx, fsy, fsz;  // shear force on j (N)
  std::vector<double> mt;             // twisting moment on j about n (N m)
  std::vector<double> mbx, mby, mbz;  // bending moment on j (N m)
  std::vector<double> sigma, tau;     // stresses of the last evaluation (Pa)
  // per-step output slots of the multi-threaded path (loads including damping)
  std::vector<Vec3> out_force_j;      // force on j; on i it is the opposite (N)
  std::vector<Vec3> out_torque_i;     // torque on i about its centre (N m)
  std::vector<Vec3> out_torque_j;     // torque on j about its centre (N m)
  // The evaluation layout (rebuild_blocks): bonds cut into segments that share no sphere (a
  // split before bond b is valid when every bond before it touches only spheres below every
  // sphere touched from b on: separate rocks, for instance), and each segment into blocks of at
  // most kBondBlock bonds. Segment s is bonds [segment_begin[s], segment_begin[s + 1]); block k
  // is [block_begin[k], block_begin[k + 1]); segment s holds blocks [segment_block[s],
  // segment_block[s + 1]). It depends on the bonds alone, never on the thread count.
  std::vector<std::uint32_t> segment_begin, segment_block, block_begin;
  // per block: energy stored (J), dissipated (J), bonds breaking
  std::vector<double> block_energy, block_dissipated;
  std::vector<std::uint32_t> block_breaking;
  // adjacency: the bonds of sphere s are adj[adj_offset[s] .. adj_offset[s+1]), ascending
  // (for queries: bonded(), bond time step, output)
  std::vector<std::uint32_t> adj_offset;
  std::vector<std::uint32_t> adj;
  // events, in the order they happened
  std::vector<BondBreak> breaks;
  std::size_t intact_count = 0;

  std::size_t size() const { return i.size(); }
  std::size_t broken_count() const { return size() - intact_count; }
  Vec3 normal(std::size_t b) const { return {nx[b], ny[b], nz[b]}; }
  Vec3 shear_force(std::size_t b) const { return {fsx[b], fsy[b], fsz[b]}; }
  Vec3 bending_moment(std::size_t b) const { return {mbx[b], mby[b], mbz[b]}; }

  // Appends a stress-free bond between a < b (any order accepted; stored as i < j) at the
  // spheres' current positions. Call rebuild_adjacency() after the last add.
  std::size_t add(const Spheres& s, std::uint32_t a, std::uint32_t b, double bond_radius,
                  double strength_sigma, double strength_tau);
  // Sizes the per-sphere adjacency for `sphere_count` spheres (and rebuilds the blocks).
  void rebuild_adjacency(std::size_t sphere_count);
  // Cuts the bonds into segments and blocks (see segment_begin); bond_stage calls it when the
  // layout does not cover the bonds.
  void rebuild_blocks();
  // True when an intact bond joins a and b (either order). O(bonds of a).
  bool bonded(std::uint32_t a, std::uint32_t b) const;
};

struct BondStepStats {
  std::size_t broken_now = 0;  // bonds broken in this call
  double dissipated = 0.0;     // energy dissipated by bond damping in this call (J)
  double energy = 0.0;         // stored in the bonds intact after this call (J), = bond_energy()
};

// One bond stage: updates every intact bond, breaks those over strength (recorded in
// bonds.breaks with `time`, the time the state belongs to), and ADDS the loads of the remaining
// intact bonds to s.f and s.t. `threads` OpenMP threads (the result does not depend on it).
BondStepStats bond_stage(Spheres& s, Bonds& bonds, const BondParams& p, double dt, double time,
                         int threads = 1);

// Number of bonds broken at or before each of `times` (s), from bonds.breaks (the count of
// broken bonds over time that a virtual test reports).
std::vector<std::size_t> broken_count_at(const Bonds& bonds, const std::vector<double>& times);

// Elastic energy stored in the intact bonds (J):
// sum fn^2/(2 kn A) + |fs|^2/(2 ks A) + mt^2/(2 ks J) + |mb|^2/(2 kn I).
double bond_energy(const Bonds& bonds, const BondParams& p);

// Bond disc section properties (thesis Eq. 16; P&C 2004).
struct BondSection {
  double area;     // A = pi R_b^2 (m^2)
  double inertia;  // I = pi R_b^4 / 4 (m^4)
  double polar;    // J = pi R_b^4 / 2 (m^4)
};
BondSection bond_section(double bond_radius);

}  // namespace bpmcal::engine
