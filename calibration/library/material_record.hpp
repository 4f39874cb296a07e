#pragma once
// A calibrated material: everything needed to run, trust and reproduce one BPM rock model
// (issue 7, thesis RQ1 and section 8's "library of calibrated BPM models").
//
// Design note
// -----------
// Format: TOML (schema 1), one file per material, NAME.toml. TOML because every other bpmcal
// input is TOML (scenes, SPB parameter files, specs), because comments can carry the units next
// to every number, and because the record's [bond], [rock], [steel], [rock_rock], [rock_steel],
// [test] and [batch] tables are literally an SPB parameter file (spb_config.hpp): the same keys,
// read by the same reader (read_spb_tables), so a record is recognisable to anyone who wrote a
// --params file. toml++ reads it; the writer is ours (material_record.cpp), so the layout,
// comments and number text are canonical: numbers are the shortest text that parses back to the
// same double, so write -> read -> write is byte-identical and read -> write -> read bit-identical.
//
// Self-contained: the cluster templates are embedded (every sphere, x y z r in metres), with the
// file they came from and its SHA-256 for provenance only. `bpmcal spb --material NAME` needs
// nothing but the record.
//
// Integrity: the second line is `checksum = "sha256:<hex>"`, the SHA-256 of the file's bytes with
// that one line taken out. Every byte counts (a flipped digit in a comment too), and a truncated
// file fails it (the checksum sits at the top, so truncation cannot remove it). A record whose
// checksum does not match is reported by name and never loaded. A file without a checksum is a
// draft: `bpmcal library add` reads it (cluster templates may then name a file instead of
// embedding spheres), writes the canonical record and stamps its checksum.
//
// Schema history: 0, the pre-release layout (flat [parameters] in lab units GN/m3, MPa, mm, no
// checksum, no provenance), is migrated on read with a note; 1 is this one.
#include <cstdint>
#include <filesystem>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "calibration/protocols/spb_config.hpp"
#include "calibration/protocols/spb_protocol.hpp"

namespace bpmcal::calib {

inline constexpr int kMaterialSchemaVersion = 1;

struct MaterialSizeClass {
  double radius_m = 0.0;       // nominal sphere radius of the class (m)
  double mass_fraction = 0.0;  // of the cluster's solid mass (-)
};

struct EmbeddedTemplate {
  ClusterTemplate spheres;     // name, centres and radii (m)
  std::string source;          // the file it was read from, as given ("" when generated); a calibration
                               // may have pruned weakly bonded spheres from it (plan.min_coordination)
  std::string source_sha256;   // that file's SHA-256 at the time ("" when unknown)
};

struct MaterialObjectiveRow {
  int evaluation = 0;          // 1-based evaluation number
  std::string stage;           // e.g. "screening", "response surface", "refine"
  double objective = 0.0;      // the calibration objective (-)
};

struct MaterialProvenance {
  std::string dataset_name;
  std::string dataset_path;
  std::string dataset_sha256;          // io::sha256_tree of the data set folder (or file digest)
  std::string calibration_spec;        // the spec file's text, verbatim
  std::string design_summary;          // e.g. "2^(6-2) resolution IV, 3 centre points"
  std::vector<MaterialObjectiveRow> objective_history;
  std::string bpmcal_version;          // engine/bpmcal version that calibrated it
  std::string date;                    // ISO 8601 UTC, e.g. 2026-12-12T16:00:00Z
  std::vector<std::pair<std::string, std::uint64_t>> seeds;  // name -> seed
};

struct CalibratedParameter {
  std::string name;             // preferably the record key it sets, e.g. "bond.kn"
  std::string unit;             // SI, e.g. "N/m3"
  double value = 0.0;
  double standard_error = std::numeric_limits<double>::quiet_NaN();  // same unit; nan: unknown
};

struct MaterialTarget {
  std::string name;             // e.g. "mean critical force"
  std::string unit;             // e.g. "N"
  double measured = 0.0;
  double achieved = 0.0;
};

// What the calibration's posterior says of the parameters (docs/calibration.md, "Posterior"),
// carried by the record so that whoever runs the material sees how well each value is known and
// which products of them the lab's data fix. Optional: a record without [posterior] has samples 0.
struct MaterialInterval {
  std::string name, unit;       // the calibration's parameter name and its unit (SI)
  double median = 0.0, lower95 = 0.0, upper95 = 0.0;  // posterior median and 2.5 / 97.5 % quantiles (unit)
  bool identified = true;       // false: the interval spans most of the calibration range
};

struct MaterialCombination {
  std::string label;            // "strength", "stiffness", ...
  std::string text;             // the product with its exponents, e.g. "sigma_c^1 x radius_multiplier^2 = ..."
  double median = 0.0, lower95 = 0.0, upper95 = 0.0;  // of the product (the product of the units)
  double half_width95 = 0.0;    // sqrt(upper95 / lower95) - 1 (-)
  double lab_floor_half_width95 = std::numeric_limits<double>::quiet_NaN();  // the lab's errors alone (-); nan: not computed
};

struct MaterialPosterior {
  int samples = 0;              // posterior draws behind it; 0: the record has no posterior
  double max_r_hat = std::numeric_limits<double>::quiet_NaN();  // largest split R-hat (-)
  std::vector<MaterialInterval> parameters;
  std::vector<MaterialCombination> combinations;
};

struct MaterialValidity {
  double height_min_m = 0.0;    // smallest rock height (m) it was calibrated on
  double height_max_m = 0.0;    // largest (m)
  double plate_speed_min_m_s = 0.0;  // loading rate range (m/s)
  double plate_speed_max_m_s = 0.0;
};

struct CalibratedMaterial {
  int schema_version = kMaterialSchemaVersion;
  std::string name;             // [A-Za-z0-9][A-Za-z0-9._-]*, the file stem
  std::string description;
  std::string rock_description; // rock type and origin (key rock_description; [rock] is the DEM material)
  std::string status;           // "calibrated", or why not (e.g. "not calibrated: thesis Table 6 values")
  SpbMaterial material;         // SI throughout
  SpbOptions options;           // the SPB protocol it was calibrated under
  BatchPlan plan;               // tests, seed, heights, orientation (templates: see below)
  std::vector<MaterialSizeClass> size_distribution;
  std::vector<std::pair<std::string, std::string>> packing;  // free key -> text
  std::vector<EmbeddedTemplate> templates;
  MaterialProvenance provenance;
  std::vector<CalibratedParameter> parameters;
  std::vector<std::vector<double>> correlation;  // parameters.size() square, or empty
  std::vector<MaterialTarget> targets;
  MaterialPosterior posterior;
  MaterialValidity validity;
};

// Empty when valid, else one line "key: rule" (names, templates, correlation matrix, parameter
// values that name a record key and disagree with it, the SPB material and options).
std::string validate(const CalibratedMaterial& m);

// The canonical record text, checksum line included.
std::string material_record_text(const CalibratedMaterial& m);

// How a record may be read.
struct RecordReadOptions {
  bool allow_draft = false;     // accept a file without a checksum (library add)
  std::string expected_name;    // non-empty: the record's name must equal it (the file stem)
};

// Parses a record. Throws InputError "record 'NAME' (FILE): ..." on a checksum mismatch, a
// missing checksum (unless a draft is allowed), or any malformed content, naming file, line and
// key. Older schemas are migrated; a line for each migration is appended to `notes`.
CalibratedMaterial parse_material_record(const std::string& text, const std::string& file,
                                         const RecordReadOptions& opt, std::vector<std::string>* notes);
CalibratedMaterial read_material_record(const std::filesystem::path& path, const RecordReadOptions& opt,
                                        std::vector<std::string>* notes);

// The SPB inputs of a material: its SpbMaterial, and a whole configuration (material, options,
// plan with the embedded templates).
SpbMaterial spb_material_of(const CalibratedMaterial& m);
SpbConfig spb_config_of(const CalibratedMaterial& m);

// A record started from an SPB configuration (a calibration's base, or its result applied to it):
// material, options and batch as they are; the templates are cfg.plan.templates, or, when none
// are loaded, read from cfg.cluster_files; where the files line up with the templates (the
// first cluster_files.size() templates, as `bpmcal spb` loads them) each gets its source path and
// SHA-256. Validity defaults to the batch's height range and the plate speed; bpmcal_version to
// this build. Status, description, provenance, parameters and targets are the caller's.
CalibratedMaterial material_from_config(const std::string& name, const SpbConfig& cfg);

// The text "x y z r" a line (m) of a template, and its SHA-256: identifies the spheres in diffs.
std::string template_text(const ClusterTemplate& t);

// The numeric record keys of the SPB tables with their values and SI units, in record order:
// "bond.kn" (N/m3), "bond.sigma_c" (Pa, a constant strength; a distribution gives
// "bond.sigma_c.scale" etc.), "rock.density" (kg/m3), "test.speed" (m/s), ...
struct RecordNumber {
  std::string key;
  double value = 0.0;
  std::string unit;
};
std::vector<RecordNumber> record_numbers(const SpbMaterial& m, const SpbOptions& o);

// Value of one such key; false when the key is not one.
bool material_value(const CalibratedMaterial& m, const std::string& key, double& out);

// True when `name` is a valid material name.
bool valid_material_name(const std::string& name);

}  // namespace bpmcal::calib
