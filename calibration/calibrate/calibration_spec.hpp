#pragma once
// The calibration spec (TOML; documented in data/calibration/README.md, default
// data/calibration/default.toml). Paths are relative to the spec file.
//
//   name = "kallered-granite"          # material name given to the result
//   dataset = "../spb/kallered-synthetic"
//   base = "../spb-examples/table6.toml"   # fixed parameters: a `bpmcal spb` parameter file
//   seed = 2012
//   [plan]        clusters = [...], tests = 32, heights = "dataset" | [mm, ...],
//                 orientation = "resting" | "uniform" | "template", threads = 0,
//                 min_coordination = 3
//   [mass_scaling] enabled = true, reference_kn = 1670e9, reference_shear_modulus = 5.571e8
//   [parameters]  NAME = { low = , high = , scale = "log" | "linear" }  or  NAME = { value = }
//   [targets]     NAME = weight, ...
//   [screening]   enabled, center_points, alpha
//   [fitting]     lhs_runs, max_iterations, trust_shrink, tolerance, min_r2
//   [refinement]  enabled, step, max_iterations
//   [validation]  candidates, tests, seed, surface, surface_tie_break, prediction_tests
//   [posterior]   enabled, rounds, points_per_round, anchor_tests
//   [budget]      evaluations
//   [bed]         spec = "bed.toml", dataset = "lab-bed-folder", record = "id", strains = [...],
//                 energy_J_kg = ...   (only with a bed_* target; see BedCalibration)
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "calibration/protocols/bed_spec.hpp"
#include "calibration/calibrate/bed_target.hpp"
#include "calibration/calibrate/calibration_parameters.hpp"
#include "calibration/calibrate/calibration_targets.hpp"
#include "calibration/protocols/spb_config.hpp"

namespace bpmcal::calib {

struct ScreeningOptions {
  bool enabled = true;
  int center_points = 2;
  double alpha = 0.05;    // Lenth's margin of error at this level (Lenth 1989)
  // A parameter is active when its main effect on the weighted residuals sqrt(w) r, beyond what
  // the parameters already chosen explain, reaches this (screening.hpp). 0.1 with the default
  // weights (mean strength 1 for a 5 % tolerance): fixing such a parameter at its centre could
  // cost it a miss of one tolerance (half its range-wide effect).
  double min_effect = 0.1;
  int max_active = 0;     // at most this many active; 0: as many as there are targets
  int bootstrap = 200;    // resamples of the rocks for the decision's stability (0: off)
  // Model selection on other rocks: besides the active set chosen on all the rocks, the most
  // frequent other sets of the bootstrap (each chosen in at least model_fraction of the
  // resamples) are fitted too, up to `models` sets in all; each gets the budget the first one
  // has after the screening, and stage 4 chooses among all their candidates (validation.hpp).
  // 1: the screening's set only.
  int models = 1;
  double model_fraction = 0.1;
};

struct FittingOptions {
  int lhs_runs = 8;         // new space-filling runs added to the screening runs (maximin LHS)
  int max_iterations = 6;   // surrogate -> optimum -> verification rounds
  double trust_shrink = 0.5;  // trust region half-width factor after a round without progress
  double tolerance = 0.01;  // relative objective improvement that counts as progress
  double min_r2 = 0.5;      // surrogate adequacy (predicted R^2 of every target); below: direct search
};

struct RefinementOptions {
  bool enabled = true;
  double step = 0.08;       // central-difference step (coded units)
  int max_iterations = 2;   // Ceres Levenberg-Marquardt iterations
  // The covariance's Jacobian: a plane through the evaluations within this coded radius of the
  // result (regression_jacobian.hpp: the virtual rocks' breakage jumps with the parameters, so
  // central differences alone overstate the slopes of weak parameters); 0: central differences.
  double jacobian_radius = 0.3;
};

// Stage 4, the choice of the result (validation.hpp): the `candidates` best evaluations are
// re-run on `tests` other rocks (the validation plan, seed `seed`; default: the plan's test
// count and the spec's seed + 1), and the result is the candidate with the lowest objective of
// the pooled sample. 0 candidates: the lowest objective of the plan's rocks, as before.
// With `surface` (the default), the result is then the minimum of the planes through the chosen
// model's evaluations (surface_minimum.hpp), run on both plans; the candidate anchors it.
struct ValidationOptions {
  int candidates = 4;
  int tests = 0;              // 0: the plan's `tests`
  std::uint64_t seed = 0;     // 0: the spec's seed + 1
  bool seed_given = false;
  bool surface = true;
  double surface_tie_break = 1e-4;  // objective per coded unit^2 from the candidate (along ridges)
  // The prediction check on unseen rocks (prediction_check.hpp, validation.hpp): -1 (not given):
  // five times the plan's tests (160 for the main job's 32, more rocks than the lab's 116, so the
  // lab's error dominates the comparison); 0: no check.
  int prediction_tests = -1;
};

// The posterior stage (posterior_stage.hpp): `rounds` of sequential design adding
// `points_per_round` evaluations each, then the anchor: the result re-run on `anchor_tests`
// fresh rocks (seed anchor_seed), which measures the level of the common-random-numbers batch
// (its shared offset) so that the posterior carries that offset's error once, shrunk by the
// fresh rocks, instead of the whole batch's sampling error. -1 (not given): ten times the
// plan's tests; 0: no anchor (the batch's full error stays in the likelihood).
// 48 design points by default: with 12 the emulators' own variance along the ridge was most of
// the strength combination's width on the main job (+-27 %; +-23.5 % with 48; +-16 % without
// any emulator variance: docs/notes/2026-12-25-posterior-width.md).
struct PosteriorOptions {
  bool enabled = true;
  int rounds = 8;
  int points_per_round = 6;
  int anchor_tests = -1;
};

// Bed-test targets (issue 8): one virtual bed test per evaluation, run from a `bpmcal bed` spec
// with the evaluation's material in place of the spec's own (feed, seed, die, piston and
// settling unchanged: the same particles for every parameter set, common random numbers), and
// compared with one record of a lab bed data set (calibration/labdata/bed_dataset.hpp).
struct BedCalibration {
  bool enabled = false;
  std::filesystem::path spec_file;   // resolved
  std::filesystem::path dataset;     // resolved
  std::string record;                // the lab record compared with (default: the first)
  BedSpec spec;                      // as read; its material is replaced per evaluation
  BedMeasured measured;              // the record's targets
  std::string dataset_sha256;        // io::sha256_tree of the lab folder (provenance, store key)
  BedTargetSetup setup() const;      // the spec's test, sieved and t10-referenced as the lab record
};

struct CalibrationSpec {
  std::string file;                  // the spec file (messages)
  std::string text;                  // its content (provenance)
  std::string name = "calibrated-material";
  std::string description;
  std::filesystem::path dataset;     // resolved
  std::filesystem::path base;        // resolved, may be empty
  std::uint64_t seed = 2012;
  SpbConfig base_config;             // fixed parameters and protocol options
  std::vector<std::filesystem::path> clusters;  // resolved
  std::vector<ClusterTemplate> templates;       // read from `clusters`
  int tests = 32;
  int min_coordination = 3;          // prune template spheres with fewer would-be bonds
  std::vector<int> pruned;           // spheres pruned per template
  bool heights_from_dataset = true;
  std::vector<double> heights_m;     // when not from the data set
  bool random_orientation = true;
  bool resting_orientation = false;  // orientation = "resting" or "uniform" (default)
  int threads = 0;                   // 0: all hardware threads
  MassScaling mass_scaling;
  std::vector<CalibParameter> parameters;  // in spec order
  std::vector<TargetWeight> targets;
  ScreeningOptions screening;
  FittingOptions fitting;
  RefinementOptions refinement;
  ValidationOptions validation;
  PosteriorOptions posterior;
  int budget = 80;                   // evaluations (parameter sets), each `tests` virtual tests
  BedCalibration bed;                // [bed]: enabled with a bed_* target

  std::vector<const CalibParameter*> free_parameters() const;
  std::uint64_t validation_seed() const { return validation.seed_given ? validation.seed : seed + 1; }
};

// Reads and validates the spec: parse errors, unknown keys and parameters, ranges outside the
// admissible values or with low >= high, missing files, an empty target list. InputError.
CalibrationSpec read_calibration_spec(const std::filesystem::path& file);

// Evaluations the chosen design needs before any fitting (screening runs + centre points +
// the fitting LHS), for the budget check.
int planned_design_evaluations(const CalibrationSpec& s);

}  // namespace bpmcal::calib
