// `bpmcal spb` (virtual SPB tests of one parameter set) and `bpmcal bench spb` (its speed).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "calibration/cli/command_registry.hpp"
#include "calibration/input_error.hpp"
#include "calibration/protocols/cluster_source.hpp"
#include "calibration/protocols/spb_test.hpp"

namespace bpmcal::cli {

namespace {

using calib::ClusterTemplate;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

struct BenchSpbOptions {
  std::string which = "all";  // rock | ball | all
  std::string rock = "data/clusters/rock26mm.xyzr";
  std::string ball = "data/bench/spb_ball_40mm.xyzr";
  int repeat = 3;
  double speed = 0.0;  // 0: the case's default
  double dt_fraction = 0.5;
  double damping = 0.0;
  double contact_factor = 1.0;
  int batch = 32;
  int threads = 2;
};

void print_result(const char* what, const calib::SpbResult& r, double sec) {
  const double ps = static_cast<double>(r.spheres) * static_cast<double>(r.press.steps);
  std::printf("  %s: %.3f s, %zu spheres, %zu bonds (%zu broken: %zu tension, %zu shear), dt %.3g s, "
              "%llu steps, %.4g particle-steps/s; stop: %s; height %.3f mm, peak %.1f N at %.3f %% "
              "compression; %zu fragments, largest %.3f, t10 %.2f %%\n",
              what, sec, r.spheres, r.bonds, r.broken_bonds, r.broken_tension, r.broken_shear, r.dt,
              static_cast<unsigned long long>(r.press.steps), ps / sec, r.press.stop_reason.c_str(),
              1e3 * r.press.height_m, r.press.peak_force_N, 0.0, r.fragments.fragments.size(),
              r.fragments.largest_mass_fraction, r.t10);
  double total = 0.0;
  for (const auto& [n, s] : r.stage_seconds) total += s;
  for (const auto& [n, s] : r.stage_seconds)
    std::printf("      %-14s %5.1f %%  %6.1f ns/particle-step\n", n.c_str(), 100.0 * s / total, 1e9 * s / ps);
}

void bench_case(const char* name, const ClusterTemplate& t, const calib::SpbMaterial& m,
                const calib::SpbOptions& o, const calib::SpbPlacement& p, int repeat) {
  std::printf("case %s: %s, %zu spheres\n", name, t.name.c_str(), t.size());
  std::vector<double> secs, rates;
  for (int k = 0; k < repeat; ++k) {
    const auto t0 = std::chrono::steady_clock::now();
    const calib::SpbResult r = calib::run_spb_test(t, m, o, p);
    const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    secs.push_back(sec);
    rates.push_back(static_cast<double>(r.spheres) * static_cast<double>(r.press.steps) / sec);
    print_result(("run " + std::to_string(k + 1)).c_str(), r, sec);
  }
  std::printf("case %s median: %.3f s per test, %.4g particle-steps/s/core\n", name, median(secs), median(rates));
}

void run_bench_spb(const BenchSpbOptions& b) {
  if (b.which == "ball" || b.which == "all") {
    const ClusterTemplate t = calib::read_cluster_template(b.ball);
    calib::SpbMaterial m;
    m.formation.contact_factor = b.contact_factor;
    m.bond.damping_ratio = b.damping;
    calib::SpbOptions o;
    o.press.speed = b.speed > 0 ? b.speed : 0.05;
    o.dt_fraction = b.dt_fraction;
    bench_case("b (40 mm ball)", t, m, o, {}, b.repeat);
  }
  if (b.which == "rock" || b.which == "all") {
    ClusterTemplate t;
    if (std::filesystem::exists(b.rock)) {
      t = calib::read_cluster_template(b.rock);
    } else {
      t = calib::generated_rock({});
    }
    calib::SpbMaterial m;
    m.formation.contact_factor = b.contact_factor;
    m.bond.damping_ratio = b.damping;
    calib::SpbOptions o;
    o.press.speed = b.speed > 0 ? b.speed : 0.2;
    o.dt_fraction = b.dt_fraction;
    calib::SpbPlacement p;
    p.height_m = 26e-3;
    bench_case("a (26 mm rock)", t, m, o, p, b.repeat);
  }
}

void setup(CLI::App& app) {
  CLI::App* bench = app.get_subcommand("bench");
  auto bo = std::make_shared<BenchSpbOptions>();
  auto* bs = bench->add_subcommand("spb", "virtual SPB test benchmarks (s per test, particle-steps/s/core)");
  bs->add_option("--case", bo->which, "rock | ball | all");
  bs->add_option("--rock", bo->rock, "case (a) cluster, x y z r (m) a line");
  bs->add_option("--ball", bo->ball, "case (b) cluster, x y z r (m) a line");
  bs->add_option("--repeat", bo->repeat, "runs per case (the median is reported)");
  bs->add_option("--speed", bo->speed, "plate speed (m/s), 0: the case default");
  bs->add_option("--dt-fraction", bo->dt_fraction, "fraction of the critical step");
  bs->add_option("--bond-damping", bo->damping, "bond damping ratio");
  bs->add_option("--contact-factor", bo->contact_factor, "contact radius factor");
  bs->callback([bo] { run_bench_spb(*bo); });
}

const CommandRegistration reg(60, setup);

}  // namespace

}  // namespace bpmcal::cli
