#include "calibration/labdata/spb_synth.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "calibration/labdata/dataset_checks.hpp"
#include "calibration/labdata/hiramatsu_oka.hpp"
#include "calibration/util/number_text.hpp"
#include "calibration/util/random_stream.hpp"

namespace bpmcal::calib {

namespace {

// SplitMix64 (Steele, Lea & Flood 2014): decorrelated seeds for the per-rock streams.
std::uint64_t splitmix(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

std::uint64_t stream_seed(std::uint64_t seed, int rock, int stream) {
  return splitmix(splitmix(seed) ^ splitmix(static_cast<std::uint64_t>(rock) * 4 + static_cast<std::uint64_t>(stream)));
}

double quantise(double v, double step) { return std::round(v / step) * step; }
// Nearest double to k/den, as a reader parsing the printed decimal gets it.
// "+ 0.0" turns -0 into +0, which is what a reader gets back from the printed "0".
double quantise_div(double v, double den) { return std::round(v * den) / den + 0.0; }

struct Event {
  double force_fraction;  // of Fc
  double drop;            // relative
  bool chip;
};

struct RockDraw {
  double D, shape, u_strength, strain_f, pre_travel, residual;
  std::vector<Event> events;  // sorted by force, before the main fracture
  int crumbles = 0;
  bool chip = false;
};

RockDraw draw_rock(const SynthOptions& o, int i) {
  RandomStream rs(stream_seed(o.seed, i, 0));
  RockDraw r;
  do {
    r.D = rs.lognormal(o.height_median_m, o.height_sigma_ln);
  } while (r.D < o.height_min_m || r.D > o.height_max_m);  // truncation by rejection
  r.shape = rs.lognormal(o.shape_factor_median, o.shape_factor_sigma_ln);
  r.u_strength = rs.uniform_open0();
  r.strain_f = std::max(o.failure_strain_min, rs.lognormal(o.failure_strain_median, o.failure_strain_sigma_ln));
  r.pre_travel = rs.uniform(0.3, 1.0);
  r.residual = rs.uniform(o.residual_min, o.residual_max);
  // Fixed number of draws below whatever the outcome, so the streams stay aligned.
  const bool crumble = rs.bernoulli(o.p_crumbling);
  const int n_crumble = 1 + static_cast<int>(rs.uniform() * 3.0);
  double cf[3], cd[3];
  for (int k = 0; k < 3; ++k) {
    cf[k] = rs.uniform(o.crumble_force_min, o.crumble_force_max);
    cd[k] = rs.uniform(o.crumble_drop_min, o.crumble_drop_max);
  }
  const bool chip = rs.bernoulli(o.p_sequential);
  const double chip_f = rs.uniform(o.chip_force_min, o.chip_force_max);
  const double chip_d = rs.uniform(o.chip_drop_min, o.chip_drop_max);
  if (crumble) {
    r.crumbles = n_crumble;
    for (int k = 0; k < n_crumble; ++k) r.events.push_back({cf[k], cd[k], false});
  }
  if (chip) {
    r.chip = true;
    r.events.push_back({chip_f, chip_d, true});
  }
  std::sort(r.events.begin(), r.events.end(), [](const Event& a, const Event& b) { return a.force_fraction < b.force_fraction; });
  return r;
}

}  // namespace

SpbRecord synth_record(const SynthOptions& o, int index, double strength_factor, SynthTruth* truth) {
  const RockDraw rd = draw_rock(o, index);
  RandomStream strokes(stream_seed(o.seed, index, 1));
  RandomStream noise(stream_seed(o.seed, index, 2));
  const double D = quantise_div(rd.D * 1e3, 100.0) * 1e-3;  // as index.csv states it (0.01 mm)
  const double scale = o.strength_scale_Pa * strength_factor * std::pow(D / o.reference_height_m, o.size_effect_exponent);
  const double sigma = scale * std::pow(-std::log(rd.u_strength), 1.0 / o.weibull_modulus);  // Weibull by inversion
  const double Fc = quantise(hiramatsu_oka_force(sigma, D), 0.1);
  const double n = o.hertz_exponent;
  const double thr = o.contact_threshold_N;
  // F = A x^n with F(x50) = threshold and F(x50 + strain_f D) = Fc.
  const double x50 = rd.strain_f * D / (std::pow(Fc / thr, 1.0 / n) - 1.0);
  const double A = thr / std::pow(x50, n);
  const double stroke0 = o.stroke_strain * D;
  const double pre = rd.pre_travel * stroke0;
  const double d_contact = pre + x50;

  SpbRecord r;
  char idbuf[16];
  std::snprintf(idbuf, sizeof idbuf, "spb%03d", index + 1);
  r.id = idbuf;
  r.mass_kg = quantise_div(o.density_kg_m3 * rd.shape * D * D * D * 1e3, 100.0) * 1e-3;  // 0.01 g
  r.height_m = D;
  r.gap0_m = quantise_div((D + x50 + pre) * 1e3, 1000.0) * 1e-3;

  // Pump schedule state.
  double T = 0.0, period = 0.0, Ts = 0.0, delta = 0.0, d_base = 0.0, R_end = 0.0;
  auto new_stroke = [&](double start, double base, double R_prev) {
    T = start;
    period = o.stroke_period_s * (1.0 + o.stroke_period_jitter * (2.0 * strokes.uniform() - 1.0));
    Ts = o.stroke_duty * period;
    delta = stroke0 * (1.0 + o.stroke_strain_jitter * (2.0 * strokes.uniform() - 1.0));
    d_base = base;
    R_end = R_prev;
  };
  new_stroke(0.0, 0.0, 0.0);
  double offset = 0.0;
  std::size_t next_event = 0;
  bool broken = false;
  std::size_t peak = 0;
  double Fpeak = kNaN;
  bool chip_fired = false;
  double pending_drop_to = 0.0;
  int crumbles_fired = 0;
  std::size_t post = 0;
  const std::size_t post_samples = static_cast<std::size_t>(std::lround(o.post_break_s * o.sample_rate_Hz));
  const std::size_t max_samples = 200000;
  for (std::size_t j = 0; j < max_samples; ++j) {
    const double t = static_cast<double>(j) / o.sample_rate_Hz;
    while (t >= T + period) {
      const double R_dwell = o.relaxation * (1.0 - std::exp(-(period - Ts) / o.relaxation_time_s));
      new_stroke(T + period, d_base + delta, R_dwell);
    }
    const double phase = std::min(1.0, (t - T) / Ts);
    const double s = 0.5 * (1.0 - std::cos(std::numbers::pi * phase));
    const double d = d_base + delta * s;
    const double R = phase < 1.0 ? R_end * (1.0 - s) : o.relaxation * (1.0 - std::exp(-(t - T - Ts) / o.relaxation_time_s));
    const double x = d - pre;
    double F;
    if (broken && j > peak) {
      F = rd.residual * Fpeak;
      ++post;
    } else {
      if (pending_drop_to > 0.0) {
        // The sample after a crumble or chip has lost `drop` of the peak: the contact has
        // receded by the travel that force corresponds to.
        offset = x - std::pow(pending_drop_to / (A * (1.0 - R)), 1.0 / n);
        pending_drop_to = 0.0;
      }
      const double xe = x - offset;
      F = xe > 0 ? A * std::pow(xe, n) * (1.0 - R) : 0.0;
      if (next_event < rd.events.size() && F >= rd.events[next_event].force_fraction * Fc && F < Fc) {
        // A crumble or chip: this sample carries the peak, the next one has lost `drop`.
        const Event& e = rd.events[next_event++];
        if (e.chip) chip_fired = true;
        else ++crumbles_fired;
        pending_drop_to = (1.0 - e.drop) * F;
      } else if (F >= Fc) {
        // The first sample whose force reaches the strength is the last one before the fall:
        // its noise-free force is the true critical force.
        broken = true;
        peak = j;
        Fpeak = F;
      }
    }
    const double sd = o.noise_N + o.noise_rel * F;
    const double Fm = quantise_div(F + sd * noise.normal(), 10.0);  // 0.1 N
    const double dm = quantise_div((d + o.displacement_noise_m * noise.normal()) * 1e3, 1000.0) * 1e-3;  // 1 um
    r.time_s.push_back(t);
    r.displacement_m.push_back(dm);
    r.force_N.push_back(Fm);
    if (broken && post >= post_samples) break;
    if (!broken && (d - d_contact) / D >= o.compression_limit) break;  // the operator stops at the limit
  }
  r.broken = broken;
  r.critical_force_N = broken ? quantise_div(Fpeak, 10.0) : kNaN;
  r.mode = !broken ? "unbroken" : (chip_fired ? "sequential" : "single");
  std::ostringstream notes;
  notes << "synthetic; crumbles=" << crumbles_fired << (chip_fired ? "; chip" : "");
  r.notes = notes.str();
  if (truth) {
    truth->broken = broken;
    truth->peak_index = peak;
    truth->critical_force_N = broken ? Fpeak : Fc;
    truth->strength_Pa = hiramatsu_oka_strength(truth->critical_force_N, D);
    truth->mode = r.mode;
    truth->crumbles = crumbles_fired;
    truth->chip = chip_fired;
  }
  return r;
}

std::string synth_command(const SynthOptions& o, const std::string& out) {
  const SynthOptions d;
  std::ostringstream c;
  c << "bpmcal data synth --seed " << o.seed;
  if (o.count != d.count) c << " --count " << o.count;
  if (o.name != d.name) c << " --name " << o.name;
  if (o.density_kg_m3 != d.density_kg_m3) c << " --density " << format_number(o.density_kg_m3);
  if (o.weibull_modulus != d.weibull_modulus) c << " --weibull-modulus " << format_number(o.weibull_modulus);
  if (o.target_mean_strength_Pa != d.target_mean_strength_Pa) c << " --target-mean-MPa " << format_number(o.target_mean_strength_Pa * 1e-6);
  if (o.noise_N != d.noise_N) c << " --noise-N " << format_number(o.noise_N);
  if (o.noise_rel != d.noise_rel) c << " --noise-rel " << format_number(o.noise_rel);
  if (o.p_sequential != d.p_sequential) c << " --p-sequential " << format_number(o.p_sequential);
  if (o.p_crumbling != d.p_crumbling) c << " --p-crumbling " << format_number(o.p_crumbling);
  if (o.sample_rate_Hz != d.sample_rate_Hz) c << " --sample-rate " << format_number(o.sample_rate_Hz);
  if (!o.rescale) c << " --no-rescale";
  c << " --out " << out;
  return c.str();
}

namespace {

DatasetInfo synth_info(const SynthOptions& o, double factor) {
  DatasetInfo info;
  info.name = o.name;
  info.synthetic = true;
  info.description =
      "SYNTHETIC reconstruction of the 116 single particle breakage tests of Quist (2012), section 5.1. "
      "The thesis publishes only their summary, not the curves; every curve here is generated by bpmcal data synth.";
  info.rock = "Stand-in for the Kallered feed rock of the thesis (amphibolite-like), irregular crushed rocks";
  info.density_kg_m3 = o.density_kg_m3;
  info.provenance =
      "Generated, not measured. Honours the thesis: 116 tests, mean Hiramatsu-Oka strength 13.29 MPa over broken rocks, "
      "density 2630 kg/m3, height at 50 N, compression up to 10 %, manual-pump staircase, local crumbling, single and "
      "sequential fracture, scattered strength, about 8 kN for 23 mm rocks (thesis 5.2.1).";
  info.rig = "Virtual manually pumped hydraulic press between two flat plates, LabVIEW-like log";
  info.contact_threshold_N = o.contact_threshold_N;
  info.compression_limit = o.compression_limit;
  info.sample_rate_Hz = o.sample_rate_Hz;
  info.notes =
      "index.csv critical_force_N is the generator's true (noise-free) breakage force; bpmcal data check compares the "
      "detected one against it. height_mm is the noise-free gap at the contact threshold.";
  auto f = [](double v) { return format_number(v); };
  auto& g = info.generator;
  g = {
      {"command", synth_command(o, "data/spb/" + o.name)},
      {"seed", std::to_string(o.seed)},
      {"count", std::to_string(o.count)},
      {"random_numbers", "std::mt19937_64 per rock and purpose (parameters, strokes, noise), seeds by SplitMix64; "
                         "uniform = top 53 bits; normal by Box-Muller"},
      {"height", "log-normal, median " + f(o.height_median_m * 1e3) + " mm, sigma_ln " + f(o.height_sigma_ln) +
                     ", truncated to [" + f(o.height_min_m * 1e3) + ", " + f(o.height_max_m * 1e3) + "] mm by rejection"},
      {"mass", "density * shape_factor * D^3, shape factor log-normal, median " + f(o.shape_factor_median) + ", sigma_ln " +
                   f(o.shape_factor_sigma_ln) + "; 0.01 g"},
      {"strength", "Weibull, modulus " + f(o.weibull_modulus) + ", scale " + f(o.strength_scale_Pa * 1e-6) +
                       " MPa * (D / " + f(o.reference_height_m * 1e3) + " mm)^" + f(o.size_effect_exponent) +
                       " before rescaling; Fc = sigma pi D^2 / 2.8 (thesis Eq. 19)"},
      {"rescaling", std::string(o.rescale ? "on" : "off") + ": all strengths multiplied by " + format_fixed(factor, 9) +
                        " so that the mean Hiramatsu-Oka strength of the broken rocks, computed by bpmcal data stats "
                        "from the written curves, is " + f(o.target_mean_strength_Pa * 1e-6) + " MPa"},
      {"failure_compression", "log-normal, median " + f(o.failure_strain_median) + ", sigma_ln " +
                                  f(o.failure_strain_sigma_ln) + ", at least " + f(o.failure_strain_min) +
                                  "; beyond the compression limit the rock stays unbroken"},
      {"loading_law", "F = A x^" + f(o.hertz_exponent) + ", x the travel beyond touch; F(D) = contact threshold, "
                      "F(failure compression) = Fc"},
      {"pump_strokes", "period " + f(o.stroke_period_s) + " s +- " + f(o.stroke_period_jitter * 100) + " %, moving " +
                           f(o.stroke_duty * 100) + " % of it on a (1 - cos) profile, travel " +
                           f(o.stroke_strain * 100) + " % of D +- " + f(o.stroke_strain_jitter * 100) +
                           " % per stroke; start 0.3-1.0 stroke before touch"},
      {"relaxation", f(o.relaxation * 100) + " % force loss towards the end of a dwell, time constant " +
                         f(o.relaxation_time_s) + " s"},
      {"crumbling", "probability " + f(o.p_crumbling) + ", 1-3 sudden drops of " + f(o.crumble_drop_min * 100) + "-" +
                        f(o.crumble_drop_max * 100) + " % at " + f(o.crumble_force_min * 100) + "-" +
                        f(o.crumble_force_max * 100) + " % of Fc"},
      {"sequential_fracture", "probability " + f(o.p_sequential) + ", one chip dropping " + f(o.chip_drop_min * 100) +
                                  "-" + f(o.chip_drop_max * 100) + " % at " + f(o.chip_force_min * 100) + "-" +
                                  f(o.chip_force_max * 100) + " % of Fc, then reloading"},
      {"main_fracture", "the first sample reaching Fc is the last before the fall (its noise-free force is the true critical force); then the force falls to " + f(o.residual_min * 100) +
                            "-" + f(o.residual_max * 100) + " % of Fc and is logged " + f(o.post_break_s) + " s more"},
      {"noise", "normal, force sd " + f(o.noise_N) + " N + " + f(o.noise_rel * 100) + " % of the force, displacement sd " +
                    f(o.displacement_noise_m * 1e6) + " um; quantised to 0.1 N and 1 um"},
      {"sampling", f(o.sample_rate_Hz) + " Hz"},
      {"stop", "at breakage plus the post-break log, or at " + f(o.compression_limit * 100) +
                   " % compression from contact (unbroken, right-censored)"},
  };
  std::sort(g.begin(), g.end());
  return info;
}

}  // namespace

SynthResult synthesize_dataset(const SynthOptions& o) {
  SynthResult res;
  res.command = synth_command(o, "data/spb/" + o.name);
  double factor = 1.0;
  AnalysisOptions aopt;
  aopt.detection.contact_threshold_N = o.contact_threshold_N;
  aopt.detection.compression_limit = o.compression_limit;
  aopt.density_kg_m3 = o.density_kg_m3;
  const int iterations = o.rescale ? 8 : 1;
  for (int it = 0; it < iterations; ++it) {
    res.dataset = Dataset{};
    res.truth.assign(static_cast<std::size_t>(o.count), SynthTruth{});
    for (int i = 0; i < o.count; ++i)
      res.dataset.records.push_back(synth_record(o, i, factor, &res.truth[static_cast<std::size_t>(i)]));
    if (!o.rescale) break;
    const DatasetAnalysis an = analyse_dataset(res.dataset, aopt);
    double sum = 0.0;
    int nb = 0;
    for (const auto& ra : an.records)
      if (ra.usable && ra.breakage.broken) {
        sum += ra.strength_Pa;
        ++nb;
      }
    if (nb == 0) break;
    const double mean = sum / nb;
    if (std::fabs(mean - o.target_mean_strength_Pa) < 1e-4 * 1e6 * 0.5 || it + 1 == iterations) break;  // 4 decimals in MPa
    factor *= o.target_mean_strength_Pa / mean;
  }
  res.strength_factor = factor;
  res.dataset.info = synth_info(o, factor);
  return res;
}

}  // namespace bpmcal::calib
