#include "calibration/protocols/plate_press.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <sstream>

namespace bpmcal::calib {

using engine::Vec3;

std::string validate(const PressOptions& o) {
  std::ostringstream os;
  if (!(o.speed > 0.0) || !std::isfinite(o.speed))
    os << "speed = " << o.speed << ": must be a positive speed (m/s)";
  else if (!(o.compression_limit > 0.0 && o.compression_limit < 1.0))
    os << "compression_limit = " << o.compression_limit << ": must be in (0, 1) (0-100 %)";
  else if (!(o.contact_threshold_N > 0.0))
    os << "contact_threshold_N = " << o.contact_threshold_N << ": must be positive";
  else if (!(o.stop_force_fraction > 0.0 && o.stop_force_fraction < 1.0))
    os << "stop_force_fraction = " << o.stop_force_fraction << ": must be in (0, 1)";
  else if (!(o.extra_stroke >= 0.0 && o.extra_stroke < 1.0))
    os << "extra_stroke = " << o.extra_stroke << ": must be in [0, 1)";
  else if (o.staircase && !(o.stroke_fraction > 0.0 && o.stroke_fraction < 0.1))
    os << "stroke_fraction = " << o.stroke_fraction << ": must be in (0, 0.1)";
  else if (o.samples < 10)
    os << "samples = " << o.samples << ": must be at least 10";
  return os.str();
}

engine::WallMotion press_motion(const PressOptions& o, double gap0) {
  engine::WallMotion m;
  if (!o.staircase) {
    m.kind = engine::WallMotion::Kind::constant_velocity;
    m.velocity = Vec3(0.0, 0.0, -o.speed);
    return m;
  }
  // Manual pump (thesis 5.1, Fig. 39): strokes at 2 v separated by pauses of the same length, so
  // that the mean speed is v. Short linear ramps (5 % of a stroke) keep the plate's acceleration
  // finite.
  m.kind = engine::WallMotion::Kind::velocity_program;
  const double stroke = o.stroke_fraction * gap0;
  const double t_s = stroke / (2.0 * o.speed);  // duration of one stroke (and of one pause)
  const double ramp = 0.05 * t_s;
  const double travel = (o.compression_limit + o.extra_stroke + o.max_travel_without_contact) * gap0;
  const int strokes = static_cast<int>(std::ceil(travel / stroke)) + 1;
  const Vec3 moving(0.0, 0.0, -2.0 * o.speed * t_s / (t_s - ramp));  // same travel with ramps
  double t = 0.0;
  for (int k = 0; k < strokes; ++k) {
    m.times.push_back(t);
    m.values.push_back(Vec3::Zero());
    m.times.push_back(t + ramp);
    m.values.push_back(moving);
    m.times.push_back(t + t_s - ramp);
    m.values.push_back(moving);
    m.times.push_back(t + t_s);
    m.values.push_back(Vec3::Zero());
    t += 2.0 * t_s;
  }
  // After the programme the plate keeps moving at the mean speed.
  m.times.push_back(t);
  m.values.push_back(Vec3::Zero());
  m.times.push_back(t + ramp);
  m.values.push_back(Vec3(0.0, 0.0, -o.speed));
  return m;
}

PressResult run_plate_press(engine::World& w, std::size_t top, std::size_t bottom, double gap0,
                            const PressOptions& o, const std::function<std::uint32_t()>& broken_count,
                            const std::function<bool()>& split) {
  PressResult res;
  res.dt = w.dt;
  SpbRecord& rec = res.record;
  rec.gap0_m = gap0;

  auto travel = [&]() { return -w.walls[top].displacement.z(); };
  auto gap = [&]() {
    return (w.walls[top].origin.z() + w.walls[top].displacement.z()) -
           (w.walls[bottom].origin.z() + w.walls[bottom].displacement.z());
  };
  auto force = [&]() { return w.walls[top].force.z(); };  // spheres push the top plate up (+z)
  auto sample = [&]() {
    rec.time_s.push_back(w.time);
    rec.displacement_m.push_back(travel());
    rec.force_N.push_back(force());
    res.broken_bonds.push_back(broken_count ? broken_count() : 0u);
  };

  // Samples every k steps: about o.samples over the compression limit at the mean speed.
  const double steps_over_limit = o.compression_limit * gap0 / (o.speed * w.dt);
  const std::uint64_t every =
      std::max<std::uint64_t>(1, static_cast<std::uint64_t>(steps_over_limit / static_cast<double>(o.samples)));

  sample();
  double contact_travel = 0.0;
  double peak = 0.0;
  bool dropped = false;
  double drop_travel = 0.0;
  std::uint64_t since_sample = 0;
  const double peak_floor = o.min_peak_threshold_multiple * o.contact_threshold_N;
  for (;;) {
    const engine::StepStatus st = w.step();
    ++res.steps;
    ++since_sample;
    if (!st.ok) {
      res.ok = false;
      res.stop_reason = "unstable: " + st.message;
      break;
    }
    const double f = force();
    const double d = travel();
    if (!res.contact) {
      if (f >= o.contact_threshold_N) {
        res.contact = true;
        res.height_m = gap();
        contact_travel = d;
        sample();
        since_sample = 0;
        continue;
      }
      if (d > o.max_travel_without_contact * gap0) {
        sample();
        res.stop_reason = "no contact";
        break;
      }
    } else {
      if (f > peak) {
        peak = f;
        res.peak_force_N = f;
        res.peak_time_s = w.time;
      }
      const double compression = (d - contact_travel) / res.height_m;
      if (peak >= peak_floor && f < o.stop_force_fraction * peak) {
        if (!dropped) {
          dropped = true;
          drop_travel = d;
        } else if ((d - drop_travel) / res.height_m >= o.extra_stroke && (!split || split())) {
          sample();
          res.broken = true;
          res.stop_reason = "broken";
          break;
        }
      } else {
        dropped = false;  // reloaded above the drop level: not broken yet
      }
      if (compression >= o.compression_limit) {
        sample();
        res.stop_reason = "compression limit";
        break;
      }
    }
    if (since_sample >= every) {
      sample();
      since_sample = 0;
    }
  }
  rec.height_m = res.height_m;
  rec.broken = res.broken;
  return res;
}

}  // namespace bpmcal::calib
