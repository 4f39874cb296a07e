// Material records: exact round trip, checksum on every byte (a flipped digit, a truncated file),
// schema 0 migration, validation of what a record claims.
#include <cmath>

#include "calibration/library/material_export.hpp"
#include "calibration/util/input_error.hpp"
#include "calibration/util/sha256.hpp"
#include "library_test_util.hpp"

using namespace libtest;
using bpmcal::InputError;

namespace {

CalibratedMaterial parse(const std::string& text, const std::string& file = "mem/ball.toml") {
  return parse_material_record(text, file, {}, nullptr);
}

std::string error_of(const std::string& text, const std::string& file = "mem/ball.toml") {
  try {
    parse(text, file);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("material record: write then read gives the same material bit for bit") {
  const CalibratedMaterial m = make_material();
  REQUIRE(validate(m).empty());
  const std::string text = material_record_text(m);
  const CalibratedMaterial r = parse(text);
  // Byte-identical when written again: the writer is canonical.
  CHECK(material_record_text(r) == text);
  // And the values themselves, exactly (== on doubles: shortest round-trip text).
  CHECK(r.name == m.name);
  CHECK(r.status == m.status);
  CHECK(r.description == m.description);
  CHECK(r.rock_description == m.rock_description);
  CHECK(r.material.bond.kn == m.material.bond.kn);
  CHECK(r.material.bond.ks == m.material.bond.ks);
  CHECK(r.material.formation.sigma_c.kind == engine::StrengthDistribution::Kind::constant);
  CHECK(r.material.formation.sigma_c.value == m.material.formation.sigma_c.value);
  CHECK(r.material.formation.tau_c.kind == engine::StrengthDistribution::Kind::weibull);
  CHECK(r.material.formation.tau_c.modulus == 3.5);
  CHECK(r.material.formation.tau_c.scale == 2.2e6);
  CHECK(r.material.formation.contact_factor == 1.01);
  CHECK(r.material.rock.density == 2650.0);
  CHECK(r.material.steel.shear_modulus == 7e10);
  CHECK(r.material.rock_steel.friction == 0.7);
  CHECK(r.options.press.speed == 0.5);
  CHECK(r.plan.tests == 2);
  CHECK(r.plan.seed == 3);
  REQUIRE(r.plan.heights_m.size() == 2);
  CHECK(r.plan.heights_m[0] == m.plan.heights_m[0]);
  CHECK(r.plan.heights_m[1] == m.plan.heights_m[1]);
  REQUIRE(r.templates.size() == 1);
  const auto& a = m.templates[0].spheres;
  const auto& b = r.templates[0].spheres;
  REQUIRE(b.size() == a.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    CHECK(b.positions[k] == a.positions[k]);
    CHECK(b.radii[k] == a.radii[k]);
  }
  CHECK(r.templates[0].spheres.name == "fcc-ball");
  CHECK(r.packing == m.packing);
  CHECK(r.provenance.calibration_spec == m.provenance.calibration_spec);
  CHECK(r.provenance.seeds == m.provenance.seeds);
  REQUIRE(r.provenance.objective_history.size() == 3);
  CHECK(r.provenance.objective_history[2].objective == 0.1234567890123457);
  CHECK(r.provenance.objective_history[2].stage == "refine");
  REQUIRE(r.parameters.size() == 2);
  CHECK(r.parameters[0].standard_error == 4.2e10);
  CHECK(std::isnan(r.parameters[1].standard_error));
  CHECK(r.correlation == m.correlation);
  REQUIRE(r.targets.size() == 2);
  CHECK(r.targets[0].achieved == 799.25);
  CHECK(r.validity.height_max_m == 0.03);
  CHECK(r.validity.plate_speed_min_m_s == 0.25);
  // The SPB inputs of the record are its material and templates.
  const SpbConfig cfg = spb_config_of(r);
  CHECK(spb_material_of(r).bond.kn == m.material.bond.kn);
  CHECK(cfg.plan.templates.size() == 1);
  CHECK(cfg.plan.templates[0].size() == a.size());
}

TEST_CASE("material record: the resting orientation of the calibration survives the round trip") {
  // A material calibrated on resting rocks must be run on resting rocks by spb --material:
  // the same parameters on uniformly turned rocks gave a quarter of the strength.
  CalibratedMaterial m = make_material();
  CHECK(material_record_text(m).find("resting_orientation") == std::string::npos);  // old bytes kept
  m.plan.resting_orientation = true;
  const std::string text = material_record_text(m);
  CHECK(text.find("resting_orientation = true") != std::string::npos);
  const CalibratedMaterial r = parse(text);
  CHECK(r.plan.resting_orientation);
  CHECK(r.plan.random_orientation);
  CHECK(spb_config_of(r).plan.resting_orientation);
  CHECK(material_record_text(r) == text);
  // A resting pose is a random one: asking for it with fixed orientations is an error.
  std::string bad = text;
  const std::string on = "random_orientation = true";
  REQUIRE(bad.find(on) != std::string::npos);
  bad.replace(bad.find(on), on.size(), "random_orientation = false");
  const std::size_t c = bad.find("checksum = ");
  REQUIRE(c != std::string::npos);
  bad.erase(c, bad.find('\n', c) + 1 - c);  // a draft: the edit is what is judged, not the checksum
  RecordReadOptions draft;
  draft.allow_draft = true;
  CHECK_THROWS_WITH(parse_material_record(bad, "d.toml", draft, nullptr), Catch::Contains("batch.resting_orientation"));
}

TEST_CASE("material record: the checksum is the SHA-256 of the file without its checksum line") {
  const std::string text = material_record_text(make_material());
  const auto at = text.find("checksum = \"sha256:");
  REQUIRE(at != std::string::npos);
  const auto eol = text.find('\n', at);
  const std::string stored = text.substr(at + 19, 64);
  const std::string rest = text.substr(0, at) + text.substr(eol + 1);
  CHECK(stored == bpmcal::io::sha256_hex(rest));
  // It sits near the top, so truncation cannot cut it away.
  CHECK(at < 400);
}

TEST_CASE("material record: a flipped byte is reported by name and the record is not loaded") {
  const std::string text = material_record_text(make_material());
  // The last digit of kn (1.6701234567890123e12), before its comment.
  std::string bad = text;
  const auto at = bad.find("\nkn = ");
  REQUIRE(at != std::string::npos);
  const auto digit = bad.find("  #", at) - 1;
  REQUIRE(bad[digit] >= '0');
  REQUIRE(bad[digit] <= '9');
  bad[digit] = bad[digit] == '9' ? '8' : static_cast<char>(bad[digit] + 1);
  const std::string e = error_of(bad);
  CHECK_THAT(e, Catch::Contains("record 'ball'"));
  CHECK_THAT(e, Catch::Contains("corrupted or truncated"));
  CHECK_THAT(e, Catch::Contains("not loaded"));
  CHECK_THAT(e, Catch::Contains("mem/ball.toml"));
  // A byte in a comment counts as well.
  std::string comment = text;
  const auto c = comment.find("# normal stiffness");
  REQUIRE(c != std::string::npos);
  comment[c + 2] = 'N';
  CHECK_THAT(error_of(comment), Catch::Contains("corrupted or truncated"));
  // A flipped bit in the checksum itself.
  std::string sum = text;
  const auto s = sum.find("sha256:") + 7;
  sum[s] = sum[s] == '0' ? '1' : '0';
  CHECK_THAT(error_of(sum), Catch::Contains("corrupted or truncated"));
}

TEST_CASE("material record: a truncated file is reported by name and not loaded") {
  const std::string text = material_record_text(make_material());
  for (std::size_t keep : {text.size() - 1, text.size() / 2, std::size_t{500}}) {
    INFO(keep);
    const std::string e = error_of(text.substr(0, keep));
    CHECK_THAT(e, Catch::Contains("record 'ball'"));
    CHECK_THAT(e, Catch::Contains("corrupted or truncated"));
  }
  // Cut before the checksum line: no checksum left, so it is not a library record.
  CHECK_THAT(error_of(text.substr(0, 100)), Catch::Contains("record 'ball'"));
}

TEST_CASE("material record: a draft without checksum is read only when allowed") {
  std::string text = material_record_text(make_material());
  const auto at = text.find("checksum = ");
  text.erase(at, text.find('\n', at) - at + 1);
  CHECK_THAT(error_of(text), Catch::Contains("no checksum"));
  RecordReadOptions opt;
  opt.allow_draft = true;
  const CalibratedMaterial m = parse_material_record(text, "draft.toml", opt, nullptr);
  CHECK(m.material.bond.kn == 1.6701234567890123e12);
}

TEST_CASE("material record: schema 0 is migrated to schema 1 with a note") {
  const fs::path fixture = fs::path(BPMCAL_SOURCE_DIR) / "tests/calibration/library/fixtures/granite-v0.toml";
  std::vector<std::string> notes;
  RecordReadOptions opt;
  opt.expected_name = "granite-v0";
  const CalibratedMaterial m = read_material_record(fixture, opt, &notes);
  REQUIRE(notes.size() == 1);
  CHECK_THAT(notes[0], Catch::Contains("schema 0"));
  CHECK_THAT(notes[0], Catch::Contains("migrated to schema 1"));
  CHECK(m.schema_version == 1);
  // Lab units to SI: 1500 GN/m3, 30 MPa, 1.2 mm.
  CHECK(m.material.bond.kn == 1.5e12);
  CHECK(m.material.bond.ks == 6e11);
  CHECK(m.material.formation.sigma_c.value == 30e6);
  CHECK(m.material.formation.tau_c.value == 20e6);
  CHECK(m.material.formation.radius_mode == engine::BondFormationParams::RadiusMode::absolute);
  CHECK(m.material.formation.radius_absolute == Approx(1.2e-3).epsilon(1e-15));
  CHECK(m.material.formation.contact_factor == 1.02);
  CHECK(m.material.rock.density == 2700.0);
  CHECK(m.options.press.speed == 0.1);
  CHECK(m.rock_description == "granite, test fixture");
  // What schema 0 did not hold keeps the thesis Table 6 defaults.
  CHECK(m.material.rock.shear_modulus == 5.571e8);
  CHECK(m.material.rock_rock.friction == 0.5);
  REQUIRE(m.templates.size() == 1);
  REQUIRE(m.templates[0].spheres.size() == 4);
  CHECK(m.templates[0].spheres.positions[1].x() == Approx(3e-3).epsilon(1e-15));
  CHECK(m.templates[0].spheres.radii[0] == Approx(1.5e-3).epsilon(1e-15));
  // Written again it is a schema 1 record with a checksum that reads without a note.
  notes.clear();
  const CalibratedMaterial again = parse_material_record(material_record_text(m), "granite-v0.toml", opt, &notes);
  CHECK(notes.empty());
  CHECK(again.material.bond.kn == 1.5e12);
}

TEST_CASE("material record: malformed and inconsistent records name file line and key") {
  const std::string text = material_record_text(make_material());
  RecordReadOptions draft;
  draft.allow_draft = true;
  auto draft_error = [&](const std::string& t) {
    try {
      parse_material_record(t, "d.toml", draft, nullptr);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  CHECK_THAT(draft_error("schema_version = 7\nname = \"x\"\n"), Catch::Contains("schema 7 is not known"));
  CHECK_THAT(draft_error("schema_version = 1\nname = \"x\"\ncolour = 3\n"), Catch::Contains("d.toml:3: colour: unknown key"));
  CHECK_THAT(draft_error("schema_version = 1\nname = \"x\"\n"), Catch::Contains("at least one cluster template"));
  CHECK_THAT(draft_error("schema_version = 1\nname = \"x\"\n[bond]\nkn = \"hard\"\n"), Catch::Contains("d.toml:4: bond.kn"));
  // A calibrated parameter that names a record key must agree with it.
  CalibratedMaterial m = make_material();
  m.parameters[0].value = 1.6e12;
  CHECK_THAT(validate(m), Catch::Contains("disagrees"));
  m = make_material();
  m.correlation[0][1] = 0.5;
  CHECK_THAT(validate(m), Catch::Contains("symmetric"));
  m = make_material();
  m.name = "../evil";
  CHECK_THAT(validate(m), Catch::Contains("name"));
  // The name in the file must be the file's name.
  RecordReadOptions named;
  named.expected_name = "other";
  CHECK_THROWS_WITH(parse_material_record(text, "other.toml", named, nullptr), Catch::Contains("named 'ball'"));
}

TEST_CASE("material record: any text survives the round trip") {
  CalibratedMaterial m = make_material();
  m.description = "two\nlines with ''' inside";
  m.rock_description = "tab\there, DEL \x7f, bell \a, quote \" and backslash \\ and UTF-8 gn\xc3\xa9iss";
  m.status = "ends with a quote'";
  m.provenance.calibration_spec = "line 1\nline 2 ends with '\n";
  m.packing = {{"key with spaces = and \"quotes\"", "v"}, {"", "empty key"}};
  m.provenance.seeds = {{"a.b", 0}};
  const CalibratedMaterial r = parse(material_record_text(m));
  CHECK(r.description == m.description);
  CHECK(r.rock_description == m.rock_description);
  CHECK(r.status == m.status);
  CHECK(r.provenance.calibration_spec == m.provenance.calibration_spec);
  CHECK(r.packing == std::vector<std::pair<std::string, std::string>>{{"", "empty key"}, {"key with spaces = and \"quotes\"", "v"}});
  CHECK(r.provenance.seeds == m.provenance.seeds);
  CHECK(material_record_text(r) == material_record_text(m));
}

TEST_CASE("material record: a record started from an SPB parameter file embeds its cluster files") {
  const fs::path d = scratch("from-config");
  const fs::path ball = d / "ball.xyzr";
  write(ball, template_text(fcc_ball(1e-3, 3.6e-3)));
  write(d / "p.toml", "[bond]\nkn = 1.2e12\n[test]\nspeed = 0.4\n[batch]\nheights_mm = [8.0, 6.5]\nclusters = [\"" +
                          ball.string() + "\"]\n");
  SpbConfig cfg;
  read_spb_config(d / "p.toml", cfg);
  const CalibratedMaterial m = material_from_config("from-config", cfg);
  CHECK(validate(m).empty());
  REQUIRE(m.templates.size() == 1);
  CHECK(m.templates[0].spheres.size() == fcc_ball(1e-3, 3.6e-3).size());
  CHECK(m.templates[0].source == ball.string());
  CHECK(m.templates[0].source_sha256 == bpmcal::io::sha256_file(ball));
  CHECK(m.material.bond.kn == 1.2e12);
  CHECK(m.validity.height_min_m == 1e-3 * 6.5);
  CHECK(m.validity.height_max_m == 1e-3 * 8.0);
  CHECK(m.validity.plate_speed_max_m_s == 0.4);
  // Written as a record, the file names are gone: it is self-contained.
  const std::string text = material_record_text(m);
  CHECK(text.find("clusters =") == std::string::npos);
  CHECK(parse(text, "x/from-config.toml").templates[0].spheres.size() == m.templates[0].spheres.size());
}

TEST_CASE("material record: the posterior's intervals and products survive the round trip, reach library show, and are checked") {
  CalibratedMaterial m = make_material();
  m.posterior.samples = 38400;
  m.posterior.max_r_hat = 1.02;
  m.posterior.parameters = {{"sigma_c", "Pa", 1.783e8, 8.8e7, 3.47e8, true}, {"kn", "N/m3", 3.9e13, 1.07e13, 2.53e14, false}};
  m.posterior.combinations = {{"strength", "sigma_c^1 x radius_multiplier^2.02 = 7.7e7 (95 %: 6.27e7 .. 9.32e7), +-21.9 %", 7.7e7,
                               6.27e7, 9.32e7, 0.219, 0.16},
                              {"stiffness", "shear_modulus^1 x kn^0.17", 1e13, 3e12, 2.3e13, 1.77, std::nan("")}};
  REQUIRE(validate(m).empty());
  const std::string text = material_record_text(m);
  CHECK(text.find("[[posterior.parameter]]") != std::string::npos);
  const CalibratedMaterial r = parse(text);
  CHECK(material_record_text(r) == text);
  CHECK(r.posterior.samples == 38400);
  REQUIRE(r.posterior.parameters.size() == 2);
  CHECK(r.posterior.parameters[1].name == "kn");
  CHECK(r.posterior.parameters[1].upper95 == 2.53e14);
  CHECK_FALSE(r.posterior.parameters[1].identified);
  REQUIRE(r.posterior.combinations.size() == 2);
  CHECK(r.posterior.combinations[0].lab_floor_half_width95 == 0.16);
  CHECK(std::isnan(r.posterior.combinations[1].lab_floor_half_width95));
  // library show (the Markdown export) prints both tables; diff and CSV see the keys.
  const std::string md = export_material(r, ExportFormat::markdown);
  CHECK(md.find("## Posterior (38400 draws, largest R-hat 1.02)") != std::string::npos);
  CHECK(md.find("| kn | 3.9e+13 | 1.07e+13 | 2.53e+14 | N/m3 | no: the interval spans most of the range |") != std::string::npos);
  CHECK(md.find("| 21.9 | 16.0 |") != std::string::npos);
  CHECK(export_material(r, ExportFormat::csv).find("posterior.combination.strength.half_width95,0.219,-") != std::string::npos);
  // A record without [posterior] reads back without one, as before.
  CHECK(parse(material_record_text(make_material())).posterior.samples == 0);
  // An interval out of order is refused with the file, line and key; so is a bad flag.
  std::string bad = text;
  const std::string up = "upper95 = 2.53e+14";
  REQUIRE(bad.find(up) != std::string::npos);
  bad.replace(bad.find(up), up.size(), "upper95 = 1e13");
  RecordReadOptions draft;
  draft.allow_draft = true;
  auto draft_error = [&](std::string t) {
    t.erase(t.find("checksum = "), t.find('\n', t.find("checksum = ")) - t.find("checksum = ") + 1);
    try {
      parse_material_record(t, "d.toml", draft, nullptr);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  CHECK_THAT(draft_error(bad), Catch::Contains("posterior.parameter.median: expected lower95 <= median <= upper95"));
  std::string flag = text;
  flag.replace(flag.find("identified = false"), 18, "identified = 1");
  CHECK_THAT(draft_error(flag), Catch::Contains("posterior.parameter.identified: expected true or false"));
  CHECK(draft_error(text).empty());
  m.posterior.combinations[0].half_width95 = -0.1;
  CHECK_THAT(validate(m), Catch::Contains("posterior.combination 'strength': half_width95"));
}

TEST_CASE("material record: a template's envelope volume (the rock's mass) survives the round trip and is checked") {
  CalibratedMaterial m = make_material();
  const double solid = m.templates[0].spheres.solid_volume();
  // Without one the record has no such key, as before.
  CHECK(material_record_text(m).find("envelope_volume_m3") == std::string::npos);
  CHECK(std::isnan(parse(material_record_text(m)).templates[0].spheres.envelope_volume));
  m.templates[0].spheres.envelope_volume = 1.5 * solid;
  const std::string text = material_record_text(m);
  const CalibratedMaterial r = parse(text);
  CHECK(r.templates[0].spheres.envelope_volume == 1.5 * solid);
  CHECK(material_record_text(r) == text);
  // It reaches the SPB inputs, whose rock mass it sets (spb_protocol.cpp).
  CHECK(spb_config_of(r).plan.templates[0].envelope_volume == 1.5 * solid);
  // Smaller than the spheres: a packing fraction above 1. Refused with file, line and key.
  RecordReadOptions draft;
  draft.allow_draft = true;
  std::string bad = text;
  const std::string key = "envelope_volume_m3 = ";
  const std::size_t at = bad.find(key);
  bad.replace(at + key.size(), bad.find(' ', at + key.size()) - at - key.size(), "1e-30");
  const std::size_t sum = bad.find("\nchecksum = ");
  REQUIRE(sum != std::string::npos);
  bad.erase(sum + 1, bad.find('\n', sum + 1) - sum);  // a draft: no checksum to break
  try {
    parse_material_record(bad, "d.toml", draft, nullptr);
    FAIL("accepted an envelope smaller than its spheres");
  } catch (const InputError& e) {
    CHECK_THAT(std::string(e.what()), Catch::Contains("d.toml:") && Catch::Contains("template.envelope_volume_m3") &&
                                          Catch::Contains("at least the spheres' own"));
  }
}
