// The calibration result type: calibration.json written and read back by the same code gives the
// same type (every section, the optional ones absent or present), the same terminal table, and
// refusals that name the file and the key.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>
#include <cmath>
#include <sstream>
#include <string>

#include "calibration/calibrate/calibration_result.hpp"
#include "calibration/calibrate/calibration_summary.hpp"
#include "calibration/util/input_error.hpp"

using namespace bpmcal::calib;

namespace {

ParameterResult parameter(const std::string& name, const std::string& units, double value, double coded, double low,
                          double high, const std::string& scale, bool active, const std::string& screening, double se) {
  ParameterResult p;
  p.name = name;
  p.units = units;
  p.value = value;
  p.coded = coded;
  p.low = low;
  p.high = high;
  p.scale = scale;
  p.active = active;
  p.screening = screening;
  p.standard_error = se;
  return p;
}

CalibrationResult sample_result() {
  CalibrationResult r;
  r.name = "granite";
  r.description = "a \"quoted\" description\nwith a newline";
  r.provenance.dataset = "data/spb/lab";
  r.provenance.dataset_sha256 = "ab12";
  r.provenance.bpmcal_version = "0.1.0";
  r.provenance.seed = "18446744073709551615";  // the largest 64-bit seed survives as text
  r.provenance.tests_per_evaluation = 32;
  r.provenance.validation_seed = "99";
  r.provenance.templates = "rock_1, rock_2";
  r.provenance.evaluations = 3;
  r.provenance.virtual_tests_simulated = 64;
  r.provenance.ranks = 2;
  r.provenance.run_time_s = 125.5;
  r.provenance.date = "2000-01-01";
  ParameterResult kn = parameter("kn", "N/m3", 1.5e13, 0.25, 1e12, 1e14, "log", true, "active: effect 0.3", 2e12);
  kn.identifiable = true;
  kn.rocks_factor = 2.5;
  kn.at_range_end = "upper";
  kn.dependence_known = true;
  kn.fixed_range_error = 1e12;
  kn.depends_on = {{"shear_modulus", 0.1, 1.2e13, 1.8e13}};
  const ParameterResult g =
      parameter("shear_modulus", "Pa", 3e10, 0.0, 1e10, 5e10, "linear", false, "fixed: no effect", std::nan(""));
  r.parameters = {kn, g};
  r.fixed = {{"poisson", 0.25}};
  r.mass_scale = 17.95;
  r.correlation_parameters = {"kn"};
  r.correlation = {{1.0}};
  r.ridges = {{"kn", "sigma_c", 0.95, -2.4, 3.1e7, 0.05, 0.4, 0.3}};
  r.targets = {{TargetKind::mean_strength, "mean_strength", "Pa", 1.0, 1.329e7, 1.3e7, -0.0218, 0.03},
               {TargetKind::strength_distance, "strength_distance", "-", 0.5, 0.0, 0.04, 0.04, std::nan("")}};
  r.objective = 0.0012;
  r.best_evaluation = 3;
  r.best_stage = "refinement";
  r.tests_behind_targets = 64;
  r.screening.ran = true;
  r.screening.design = "2^(3-1) III";
  r.screening.responses = {{"objective", 0.1, 1, "mean of the observed runs", {{"kn", 0.5}, {"shear_modulus", -0.01}}}};
  r.screening.weighted_effects = {{"kn", 0.5, 0.4, true, 0.9}, {"shear_modulus", 0.01, 0.0, false, 0.3}};
  r.screening.bootstrap_resamples = 200;
  r.screening.bootstrap_sets = {{{"kn"}, 0.7}};
  r.fitting.present = true;
  r.fitting.active = {"kn"};
  r.fitting.rounds = {{1, "surrogate", 0.5, 0.01, 0.02, 2, true}};
  r.fitting.surrogates = {{"mean_strength", 0.9, 0.7, 14, "linear", {{"1", {0}, 16.4}, {"A", {1}, 0.3}}}};
  r.validation.present = true;
  r.validation.ran = true;
  r.validation.tests_per_candidate = 32;
  r.validation.candidates = {{2, "fitting", 0.01, 0.02, 0.015, true, 0}};
  r.validation.surface.present = true;
  r.validation.surface.used = true;
  r.validation.surface.computed = true;
  r.validation.surface.points = 22;
  r.validation.surface.predicted_objective = 0.001;
  r.validation.surface.scatter_log = 0.04;
  r.validation.surface.candidate_evaluation = 2;
  r.validation.surface.candidate_pooled_objective = 0.015;
  r.validation.models = {{{"kn"}, 0.7, 0.015, true}};
  r.refinement.present = true;
  r.refinement.ran = true;
  r.refinement.covariance = true;
  r.refinement.jacobian_method = "regression";
  r.refinement.jacobian_points = 12;
  r.refinement.jacobian_radius = 0.3;
  r.refinement.jacobian_scatter = 1.1;
  r.refinement.central_standard_errors = {{"kn", 1.5e12}};
  r.refinement.near_standard_errors = {{"kn", 1.8e12}};
  r.refinement.region_standard_errors = {{"kn", 2e12}};
  r.refinement.region_points = 40;
  r.history = {{1, "screening", 0.5, {1e13, 3e10}}, {2, "fitting", std::nan(""), {2e13, 3e10}}, {3, "refinement", 0.0012, {1.5e13, 3e10}}};
  return r;
}

std::string table(const CalibrationResult& r) {
  std::ostringstream os;
  print_full_report(r, os);
  return os.str();
}

}  // namespace

TEST_CASE("calibration result: calibration.json read back gives the same JSON and the same table") {
  const CalibrationResult r = sample_result();
  const std::string text = calibration_json_text(r);
  const CalibrationResult back = parse_calibration_json(text, "c.json");
  CHECK(calibration_json_text(back) == text);
  CHECK(table(back) == table(r));
  CHECK(back.provenance.seed == "18446744073709551615");
  CHECK(back.description == r.description);
  CHECK(std::isnan(back.history[1].objective));
  CHECK(std::isnan(back.parameters[1].standard_error));
  REQUIRE(back.fitting.surrogates.size() == 1);
  CHECK(back.fitting.surrogates[0].terms[1].powers == std::vector<int>{1});
  // ln(target) = 16.4 + 0.3 A at A = 0.5
  CHECK(back.fitting.surrogates[0].predict({0.5}) == Approx(16.55).epsilon(1e-15));
  CHECK(back.targets[1].kind == TargetKind::strength_distance);
  CHECK(back.history_has_parameters());
}

TEST_CASE("calibration result: the table says what the result holds") {
  const std::string t = table(sample_result());
  CHECK(t.find("Calibrated granite in 2m05s (3 evaluations, 64 virtual tests simulated, the rest from the store)") !=
        std::string::npos);
  CHECK(t.find("mean_strength          13.290       13.000   -2.2 %  MPa") != std::string::npos);
  CHECK(t.find("kn                  1.5e+13 N/m3    2e+12      1e+12         active, at the upper end of its range") !=
        std::string::npos);
  CHECK(t.find("shear_modulus       3e+10 Pa        -          -             fixed by screening") != std::string::npos);
  CHECK(t.find("ridge: kn and sigma_c (correlation +0.95): the data fix kn x sigma_c^-2.4 = 3.1e+07 within 5.0 %") !=
        std::string::npos);
  // 0.3 of 200 resamples freed the fixed shear modulus: reported as a decision of these rocks.
  CHECK(t.find("note: the result fixes shear_modulus, yet the screening frees it in 30 % of 200 bootstrap resamples") !=
        std::string::npos);
  CHECK(t.find("mass scale 17.95") != std::string::npos);
  CHECK(brief_report(sample_result()) ==
        "bpmcal calibrate granite: objective 0.0012 at evaluation 3, 3 evaluations, largest target error 2.18 % "
        "(mean_strength), 1 of 2 parameters free");
}

TEST_CASE("calibration result: optional sections may be absent") {
  CalibrationResult r = sample_result();
  r.fitting = {};
  r.validation = {};
  r.refinement = {};
  const CalibrationResult back = parse_calibration_json(calibration_json_text(r), "c.json");
  CHECK_FALSE(back.fitting.present);
  CHECK_FALSE(back.validation.present);
  CHECK_FALSE(back.refinement.present);
  CHECK_FALSE(back.bed.has_value());
}

TEST_CASE("calibration result: a file that is not a result is refused with the file and the key") {
  auto error_of = [](const std::string& text) {
    try {
      parse_calibration_json(text, "c.json");
    } catch (const bpmcal::InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  CHECK(error_of("{") .rfind("c.json: not valid JSON: ", 0) == 0);
  CHECK(error_of("[]") == "c.json: document: expected an object (the output of bpmcal calibrate), found an array");
  CHECK(error_of(R"({"format": "other"})") == "c.json: format: expected \"bpmcal calibration 1\", found \"other\"");
  std::string text = calibration_json_text(sample_result());
  const std::string good = "\"best_evaluation\": 3";
  REQUIRE(text.find(good) != std::string::npos);
  text.replace(text.find(good), good.size(), "\"best_evaluation\": 3.5");
  CHECK(error_of(text) == "c.json: best_evaluation: expected a whole number");
}

TEST_CASE("calibration result: the posterior's combinations, R-hat and ESS survive the round trip and reach the table") {
  CalibrationResult r = sample_result();
  PosteriorSection& p = r.posterior;
  p.present = p.ran = true;
  p.emulators = {{"mean_strength", 40, 0.95, 32, 0.975, 0.25}};
  p.parameters = {{"kn", "N/m3", 1.5e13, 1e13, 2e13, 0.4, false}};
  p.correlation = {{1.0}};
  p.samples = 38400;
  p.acceptance_rate = 0.3;
  p.max_r_hat = 1.04;
  p.combinations = {{"strength", "sigma_c^1 x exp(-1.4 strength_cov) = 5e+07 (95 %: 4e+07 .. 6.25e+07), +-25 %",
                     {{"sigma_c", 1.0}, {"strength_cov", -1.4}}, {"strength_cov"}, 5e7, 4e7, 6.25e7, 0.25, 0.125}};
  p.r_hat = {{"kn", 1.04}};
  p.effective_sample_size = {{"kn", 2947.0}};
  p.min_effective_sample_size = 2947.0;
  p.floor_max_r_hat = 1.13;
  const std::string text = calibration_json_text(r);
  const CalibrationResult back = parse_calibration_json(text, "c.json");
  CHECK(calibration_json_text(back) == text);
  REQUIRE(back.posterior.combinations.size() == 1);
  CHECK(back.posterior.combinations[0].linear == std::vector<std::string>{"strength_cov"});
  CHECK(back.posterior.combinations[0].exponents[1].value == -1.4);
  CHECK(back.posterior.min_effective_sample_size == 2947.0);
  CHECK(table(back).find("best-known strength combination: sigma_c^1 x exp(-1.4 strength_cov) = 5e+07") != std::string::npos);
  REQUIRE(back.posterior.emulators.size() == 1);
  CHECK(back.posterior.emulators[0].interior_points == 32);
  CHECK(back.posterior.emulators[0].interior_predicted_r2 == 0.975);
  CHECK(table(back).find("mean_strength 0.95 (40 points; 0.975 on the 32 not at a corner; 25 % of the noise independent)") !=
        std::string::npos);
  CHECK(back.posterior.combinations[0].lab_floor_half_width95 == 0.125);
  CHECK(table(back).find("+-25 % (the lab's own errors alone: +-12.5 %; below that only more lab rocks help)") != std::string::npos);
  // The floor's own sampler: its R-hat survives, and above 1.1 the table says to read it with care.
  CHECK(back.posterior.floor_max_r_hat == 1.13);
  CHECK(table(back).find("the lab's floors: a second sampler with the emulators exact and no batch term, R-hat 1.13 (> 1.1: read them with care)") !=
        std::string::npos);
  // A file from before the identification block reads back without it.
  nlohmann::json doc = nlohmann::json::parse(text);
  for (const char* k : {"combinations", "r_hat", "effective_sample_size", "min_effective_sample_size", "floor_max_r_hat"})
    doc["posterior"].erase(k);
  doc["posterior"]["emulators"][0].erase("interior_points");
  doc["posterior"]["emulators"][0].erase("interior_predicted_r2");
  doc["posterior"]["emulators"][0].erase("independent_noise_fraction");
  const CalibrationResult old = parse_calibration_json(doc.dump(), "old.json");
  CHECK(old.posterior.combinations.empty());
  CHECK(old.posterior.emulators[0].interior_points == 0);
  CHECK(std::isnan(old.posterior.emulators[0].interior_predicted_r2));
  CHECK(std::isnan(old.posterior.emulators[0].independent_noise_fraction));
  CHECK(std::isnan(old.posterior.min_effective_sample_size));
  CHECK(std::isnan(old.posterior.floor_max_r_hat));
  CHECK(table(old).find("the lab's floors") == std::string::npos);
}
