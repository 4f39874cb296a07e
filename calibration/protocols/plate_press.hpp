#pragma once
// The plate press: the loading programme shared by every plate-compression protocol (the SPB
// test, the BPM_coarse cylinder test). It drives a World that already holds the specimen, a
// fixed bottom plate and a top plate, and reads the top plate's force exactly as the lab rig's
// load cell and LabVIEW log did (thesis 5.1):
//
//  - the top plate moves down from a gap gap0 at which it just touches the specimen (no empty
//    approach), either at a constant speed or in a lab-like staircase (strokes at twice the
//    mean speed separated by pauses of equal length, the manual hydraulic pump of thesis 5.1);
//  - the height is the plate gap when the top plate force first reaches the contact threshold
//    (50 N); the log always holds a sample at that step, so the lab-data detection finds the
//    same height;
//  - the press stops at the compression limit (10 % of the height beyond contact), or once the
//    rock has broken: the force has fallen below stop_force_fraction of the peak (a main drop),
//    the specimen has split (the caller's `split` test, e.g. largest fragment below a mass
//    fraction: a chipped corner drops the force too, but the lab reloads the rock after a chip,
//    thesis 5.1, and so does the press), and it stayed so for a further extra_stroke (a fraction
//    of the height), so that the record shows the drop and some travel after it;
//  - samples are taken every k steps, k chosen to give about `samples` samples over the
//    compression limit, plus the contact step and the last step.
//
// The record is labdata's SpbRecord (spb_record.hpp): time_s, displacement of the top plate
// since the start (positive in compression), force on the top plate; gap0_m and height_m are
// set, so the same detection code serves virtual and measured rocks.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "calibration/labdata/spb_record.hpp"
#include "engine/world.hpp"

namespace bpmcal::calib {

struct PressOptions {
  double speed = 0.25;                 // mean top-plate speed (m/s); see docs/validation.md (quasi-static)
  bool staircase = false;              // strokes and pauses instead of a constant speed
  double stroke_fraction = 0.005;      // staircase: travel per stroke / gap0 (-)
  double contact_threshold_N = 50.0;   // height = gap at this top-plate force (N), thesis 5.1
  double compression_limit = 0.10;     // stop at this compression of the height (-), thesis 5.1
  double stop_force_fraction = 0.3;    // broken when force < this x peak (-)
  double extra_stroke = 0.01;          // travel after the drop before stopping, / height (-)
  double min_peak_threshold_multiple = 2.0;  // a peak must reach this many thresholds to count
  std::size_t samples = 1500;          // target samples over the compression limit (-)
  // Safety: give up when no contact was reached within this travel / gap0 (-).
  double max_travel_without_contact = 0.5;
};

// Empty when valid, else "field = value: rule".
std::string validate(const PressOptions& o);

// Per sample: the broken-bond count, parallel to the record's samples.
struct PressResult {
  SpbRecord record;              // id, mass left to the caller
  bool contact = false;          // threshold reached
  double height_m = kNaN;        // gap at the threshold step (m)
  bool broken = false;           // stopped after a main drop
  double peak_force_N = 0.0;     // highest top-plate force over every step (N)
  double peak_time_s = 0.0;      // its time (s)
  std::string stop_reason;       // "broken", "compression limit", "no contact", "unstable: ..."
  bool ok = true;                // false when the World went unstable (stop_reason says why)
  std::vector<std::uint32_t> broken_bonds;  // broken bonds at each sample
  std::uint64_t steps = 0;
  double dt = 0.0;               // (s)
};

// Presses until one of the stop conditions. `top` and `bottom` index w.walls; w is initialised.
// broken_count() is called once per sample for the broken-bond timeline (may be empty).
// split() (may be empty: always true) is asked only while the force is below the drop level.
PressResult run_plate_press(engine::World& w, std::size_t top, std::size_t bottom, double gap0,
                            const PressOptions& o,
                            const std::function<std::uint32_t()>& broken_count = {},
                            const std::function<bool()>& split = {});

// The top plate's prescribed motion for the options (displacement along -z from its start).
engine::WallMotion press_motion(const PressOptions& o, double gap0);

}  // namespace bpmcal::calib
