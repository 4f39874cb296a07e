#pragma once
// The quasi-static check of an SPB protocol (issue 5): a loading speed is quasi-static when
// halving it changes the mean critical force of a batch by less than 3 %. Both batches are the
// same plan (common random numbers: the same rocks, sizes, poses and bond strengths), so the
// difference is the speed's alone. Mass scaling, if the options use it, is part of what is
// checked: the check runs exactly the options given.
//
// The time-step check is the same comparison with the time step halved instead of the speed
// (SpbOptions::dt_fraction): the step is fine enough when halving it changes the mean critical
// force by less than the same tolerance. The step is a fraction of the bonded body's own
// stability limit (engine/bond_time_step.hpp), so this shows that the fraction is small enough.
#include "calibration/protocols/spb_batch.hpp"

namespace bpmcal::calib {

struct QuasiStaticBatch {
  double speed_m_s = 0.0;
  double dt_fraction = 0.0;            // of the critical step
  double mean_critical_force_N = 0.0;  // labdata's detection; an unbroken test counts its highest force
  double mean_peak_force_N = 0.0;      // the plate's largest force (N)
  double mean_strength_Pa = 0.0;       // Hiramatsu–Oka, over the same tests
  int tests = 0;
  int broken = 0;
  double wall_seconds = 0.0;
};

struct QuasiStaticCheck {
  QuasiStaticBatch full, half;  // at the options' speed (time step) and at half of it
  bool time_step = false;       // true: the time step was halved, not the speed
  double tolerance = 0.03;      // relative change of the mean critical force allowed
  double change() const;        // |half - full| / full, mean critical force
  double peak_change() const;   // the same for the mean peak force
  bool passed() const { return change() < tolerance; }
};

QuasiStaticCheck run_quasi_static_check(const BatchPlan& plan, const SpbMaterial& m, const SpbOptions& o,
                                        int threads, double tolerance = 0.03);
QuasiStaticCheck run_time_step_check(const BatchPlan& plan, const SpbMaterial& m, const SpbOptions& o,
                                     int threads, double tolerance = 0.03);

}  // namespace bpmcal::calib
