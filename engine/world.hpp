#pragma once
// The World: plain data (spheres, materials, walls, contact records) and one step as a fixed,
// named sequence of stages, each a free function over that data and each timed.
//
// Design note (the one place that explains the step):
//
//   predict     half kick v += dt/2 a, w += dt/2 alpha; drift x += dt v; walls move to t+dt;
//               the largest displacement since the last neighbour build is tracked.
//   neighbours  rebuild the sphere-sphere Verlet list only when some sphere moved further than
//               its allowance since the last build: half the larger of the skin and its
//               clearance to every sphere outside its list (a sphere flying free may move
//               further; any unlisted pair then still has a positive gap, since it started with
//               at least the sum of the two allowances), and the wall lists only when a sphere's
//               move plus the largest wall move since their build reaches the sphere's clearance
//               to the unlisted wall patches (at least the skin). Contact history is carried
//               over by matching ordered pairs (i < j).
//   contacts    Hertz–Mindlin forces in batches (pair_kernel.hpp): the pairs add their loads to
//               the spheres directly, in passes that give every sphere its sum in pair order on
//               any thread count (PairContacts, split); then the wall contacts
//               (wall_kernel.hpp), each entry into its own slot (in parallel), are added wall by
//               wall in list order. f and t are overwritten here.
//   bonds       (present when a bond model is installed, see add_stage) adds to f and t.
//   walls       sums the force and torque on each wall and the work walls do.
//   integrate   second half kick with the new forces and gravity; speed caps; t += dt.
//   record      energies, contact count, blow-up check.
// The sequence is fixed (kStepStages); other models add force stages between contacts and walls
// only, and initialise() aborts on any other order (a programmer error, stage_order_error says
// which stage is out of place).
//
// Why this order: forces need the drifted positions (velocity Verlet); bonds come after contacts
// because contacts overwrite f and t and bonds add to them; wall signals are read after every
// force on the spheres is known. The step is identical for any thread count: parallel loops
// write only per-item slots, and every sum runs in a fixed order (per sphere over its pairs in
// pair order; totals over fixed-size chunks combined in chunk order).
//
// Error channels: step() returns a StepStatus (a run that went unstable is normal use); the
// physics trusts validated input (the scene parser validates).
#include <array>
#include <chrono>
#include <cstdint>
#include <functional>
#include <string>
#include <unordered_set>
#include <vector>

#include "engine/contact_lists.hpp"
#include "engine/energy.hpp"
#include "engine/material.hpp"
#include "engine/pair_search.hpp"
#include "engine/spheres.hpp"
#include "engine/wall.hpp"

namespace bpmcal::engine {

struct WorldParams {
  double dt = 0.0;              // time step (s); 0: dt_fraction x the critical step
  double dt_fraction = 0.2;     // fraction of the Rayleigh critical step when dt is 0 (-)
  Vec3 gravity{0.0, 0.0, -9.81};  // (m/s^2)
  double max_speed = 0.0;       // cap on |v| (m/s), 0 = none; the thesis used 20 m/s
  double max_angular_speed = 0.0;  // cap on |w| (rad/s), 0 = none; the thesis 1200 deg/s
  double skin = 0.0;            // Verlet skin (m); 0: 0.1 x the smallest radius
  double search_radius_factor = 1.0;  // pairs listed within factor (r_i + r_j) + skin (-)
  int threads = 1;              // OpenMP threads inside this World (>= 1)
  double blowup_speed = 0.0;    // a speed above this stops the run (m/s); 0: automatic
};

struct StepStatus {
  bool ok = true;
  std::uint64_t step = 0;
  long particle = -1;   // index, -1 when none
  std::string message;  // what happened and what to change
};

class World;

struct Stage {
  std::string name;
  std::function<void(World&)> run;
  double seconds = 0.0;  // accumulated wall-clock time (s)
  // Also run by initialise() to get the forces at t = 0 (contacts and walls are; an
  // incremental bond model that must not add an increment at t = 0 leaves this false).
  bool in_initial_forces = false;
};

// The step's own stages, in the order they run. A stage another model adds (add_stage) is a
// force stage and runs between contacts and walls: after contacts, which overwrite f and t, and
// before walls, which read the forces on the spheres. initialise() asserts this order.
inline constexpr std::array<const char*, 6> kStepStages = {"predict", "neighbours", "contacts",
                                                           "walls",   "integrate",  "record"};

// Empty if `stages` holds kStepStages once each and in that order, with every other stage between
// contacts and walls; else what is out of place.
std::string stage_order_error(const std::vector<Stage>& stages);

// A stable time-step bound another model contributes (e.g. bond stiffness), in seconds.
using TimeStepLimit = std::function<double(const World&)>;

class World {
public:
  Spheres spheres;
  MaterialTable materials;
  std::vector<Wall> walls;
  WorldParams params;

  // State.
  double time = 0.0;            // (s)
  std::uint64_t step_count = 0;
  double dt = 0.0;              // the step in use (s), set by initialise()
  double skin = 0.0;            // (m)
  PairContacts pairs;
  std::vector<WallContacts> wall_contacts;
  Energies energy;
  std::size_t contact_count = 0;  // touching sphere-sphere + sphere-wall contacts
  std::uint64_t neighbour_builds = 0;
  std::vector<Vec3> x_at_build;   // positions at the last sphere-sphere list build
  std::vector<double> move_allowance2;  // per sphere, squared move allowed before it (m^2)
  std::vector<Vec3> x_at_wall_build;    // positions at the last wall list build
  std::vector<double> wall_clearance;   // per sphere, gap to the unlisted wall patches (m)
  std::vector<Vec3> wall_disp_at_build;
  double max_move = 0.0;          // largest sphere move since the sphere-sphere build (m)
  bool pairs_stale = false;       // set by predict: a sphere moved beyond its allowance
  bool walls_stale = false;       // set by predict: a wall list may miss a contact
  std::uint64_t wall_builds = 0;
  bool rebuild_requested = true;

  std::vector<Stage> stages;               // the step, in order
  std::vector<TimeStepLimit> time_step_limits;

  World();

  // Fixes dt (refusing an unstable one), builds the neighbour list and the initial forces.
  // Call after spheres, materials, walls and params are set, and again after changing them.
  StepStatus initialise();
  StepStatus step();
  StepStatus advance(std::uint64_t steps);  // stops at the first failed step

  // Rayleigh critical step of the smallest sphere and softest material, and the minimum with
  // every time_step_limits bound (s).
  double critical_time_step() const;
  double rayleigh_time_step() const;

  // Inserts `stage` right after the stage called `after` (a force stage: right before walls if
  // there is none).
  void add_stage(const std::string& after, Stage stage);
  Stage* find_stage(const std::string& name);

  // Bonded pairs: while excluded, Hertz–Mindlin does not act between i and j (their contact
  // history is cleared); include_pair lets it act again (after a bond breaks).
  void exclude_pair(std::uint32_t a, std::uint32_t b);
  void include_pair(std::uint32_t a, std::uint32_t b);
  bool is_excluded(std::uint32_t a, std::uint32_t b) const;
  const std::unordered_set<std::uint64_t>& excluded_pairs() const { return excluded_; }

  static std::uint64_t pair_key(std::uint32_t a, std::uint32_t b) {
    if (a > b) std::swap(a, b);
    return (static_cast<std::uint64_t>(a) << 32) | b;
  }

  void reset_stage_timers();

  // Scratch for fixed-order reductions (kept to avoid allocating inside the step).
  std::vector<double> scratch;
  double blowup_speed = 0.0;  // in use (m/s), set by initialise()
  StepStatus status;          // of the last stage that can fail (record)

private:
  std::unordered_set<std::uint64_t> excluded_;
};

// The stages, free functions over the World's data.
void stage_predict(World& w);
void stage_neighbours(World& w);
void stage_contacts(World& w);
void stage_walls(World& w);
void stage_integrate(World& w);
void stage_record(World& w);

// Rebuilds the neighbour lists now (carrying contact history over): the sphere-sphere list and
// the wall lists, or each alone.
void build_neighbours(World& w);
void build_pair_list(World& w);
void build_wall_lists(World& w);
// Forces at the current state without moving anything (contacts + walls + any force stages).
void compute_forces(World& w);
// Potential energy of gravity, -sum m g.x (J).
double gravity_potential(const World& w);

}  // namespace bpmcal::engine
