#pragma once
// The spec file of `bpmcal bed` (TOML; documented with a complete example in data/bed/README.md,
// examples data/bed/example.toml and data/bed/benchmark.toml). Every key is optional except the
// feed's sieves and templates; units are in the key names. Paths are relative to the spec file.
//
//   name = "example"                     # written into the outputs
//   material = "../spb-examples/table6.toml"  # an SPB parameter file (its [bond], [rock], [steel],
//                                        # [rock_rock], [rock_steel]); default thesis Table 6
//   [die]        diameter_mm, confined
//   [feed]       particles, seed, clusters = ["file.xyzr", ...], generated_rock (bool),
//                sieves_mm = [...], retained_percent = [...]  (one per sieve; the top sieve's 0)
//   [settle]     gravity_factor, local_damping, kinetic_per_mass_J_kg, min_time_s, max_time_s,
//                candidates, orientations
//   [piston]     speed_m_s, one of target_strain | target_force_kN | target_pressure_MPa,
//                contact_threshold_N, max_strain, sample_spacing_mm, analysis_points,
//                start_clearance_mm, local_damping
//   [simulation] dt_fraction, mass_scale, skin_fraction, threads
//   [output]     product_sieves_mm = [...], t10_reference_mm, snapshots
//
// Errors: InputError "file:line: key: what was expected", before anything runs.
#include <filesystem>
#include <string>
#include <vector>

#include "calibration/protocols/bed_protocol.hpp"

namespace bpmcal::calib {

struct BedSpec {
  std::string file;         // as given
  std::string source_text;  // the file as read (echoed into the output)
  std::string name = "bed";
  std::string material_file;  // resolved path, or empty
  SpbMaterial material;
  std::vector<std::string> cluster_files;  // resolved paths
  bool generated_rock = false;
  std::vector<ClusterTemplate> templates;  // loaded
  BedGeometry geometry;
  BedFeed feed;
  BedOptions options;
};

// Parses, loads the templates and the material file, validates. Throws InputError.
BedSpec parse_bed_spec(const std::string& text, const std::string& file);
BedSpec read_bed_spec(const std::filesystem::path& path);

}  // namespace bpmcal::calib
