#pragma once
// `bpmcal calibrate`: the whole campaign — screening, fitting, refinement — over a campaign
// store, and its outputs. Every rank of an MPI run calls run_calibration; rank 0 owns the store,
// the terminal and the files.
//
// Output folder (the store is written as the campaign goes; everything else atomically at the
// end, so a killed campaign leaves only its resumable store):
//   campaign.sqlite    the ledger of every virtual test and evaluation (resume from it)
//   calibration.json   the calibrated material: parameters with standard errors and
//                      correlations, achieved versus measured targets, screening effects and
//                      decisions, surrogate models, optimiser history, provenance (data set
//                      SHA-256, spec, engine version, seeds)
//   history.csv        one row per evaluation: stage, objective, parameters (SI), targets
//   material.toml      the calibrated parameters as a `bpmcal spb --params` file
//   NAME.toml          the material library record (calibration/library/material_record.hpp)
//   best/              the best parameter set's virtual tests as a lab-format data set
#include <filesystem>
#include <ostream>

#include "calibration/calibrate/calibration_spec.hpp"
#include "calibration/calibrate/mpi_context.hpp"

namespace bpmcal::calib {

struct CalibrationRunOptions {
  std::filesystem::path out;
  bool resume = false;
  bool force = false;      // start over in an existing campaign folder
  bool quiet = false;      // no progress bar
  int threads = 0;         // per rank; 0: the spec's, else all hardware threads
  bool write_best = true;  // re-run the best parameter set with full records into best/
  std::string library;     // non-empty: also add the material to this library folder (replacing it)
};

// Returns the exit status (0). InputError for bad input, before any simulation starts.
int run_calibration(CalibrationSpec spec, const CalibrationRunOptions& o, const MpiContext& mpi, std::ostream& out);

}  // namespace bpmcal::calib
