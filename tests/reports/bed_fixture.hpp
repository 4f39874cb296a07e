#pragma once
// A hand-made `bpmcal bed` output folder and lab bed record with known numbers, for the bed
// report tests (bed_section_test.cpp) and the rendering test (figure_render_test.cpp).
#include <filesystem>
#include <fstream>
#include <string>

#include "calibration/labdata/bed_dataset.hpp"

namespace bpmcal::reports::test {

namespace fs = std::filesystem;

inline void put(const fs::path& f, const std::string& text) {
  std::ofstream o(f);
  o << text;
}

// A record: bed height 40 mm, 200 g, die 100 mm, a linear force ramp to F_end over 4 mm
// (10 % strain), product 50 % passing 8 mm, 20 % passing 4 mm, 10 % passing 2 mm (pan).
inline calib::BedRecord record(const std::string& id, double f_end_N) {
  calib::BedRecord r;
  r.id = id;
  r.mass_kg = 0.2;
  r.bed_height_m = 0.04;
  r.die_diameter_m = 0.1;
  r.t10_reference_m = 0.02;  // t10 = passing 2 mm
  for (int k = 0; k <= 4; ++k) {
    r.time_s.push_back(1e-3 * k);
    r.displacement_m.push_back(1e-3 * k);
    r.force_N.push_back(f_end_N * k / 4.0);
  }
  r.has_product = true;
  r.product.sieve_m = {16e-3, 8e-3, 4e-3, 2e-3};
  r.product.retained_kg = {0.0, 0.1, 0.06, 0.02, 0.02};  // passing 8: 50 %, 4: 20 %, 2: 10 %
  return r;
}

inline void write_set(const fs::path& dir, const std::string& name, const calib::BedRecord& r) {
  calib::BedDataset ds;
  ds.info.name = name;
  ds.info.die_diameter_m = 0.1;
  ds.records.push_back(r);
  calib::write_bed_dataset(ds, dir);
}

// A simulated folder: the record with F_end = 4 kN, plus series.csv and t10_energy.csv.
inline fs::path sim_folder(const fs::path& root) {
  const fs::path d = root / "sim";
  fs::create_directories(d);
  calib::BedRecord r = record("sim", 4000.0);
  write_set(d, "tiny-sim", r);
  put(d / "series.csv",
      "time_s,travel_mm,force_N,pressure_MPa,strain,work_J,specific_energy_J_kg,broken_bonds\n"
      "0.001,0,0,0,0,0,0,3\n0.002,1,1000,0.1273,0.025,0.5,2.5,5\n0.003,2,2000,0.2546,0.05,2,10,9\n"
      "0.004,3,3000,0.382,0.075,4.5,22.5,12\n0.005,4,4000,0.509,0.1,8,40,20\n");
  put(d / "t10_energy.csv",
      "specific_energy_J_kg,t10_percent,strain,force_N,broken_bonds,fragments,largest_mass_fraction,t10_sieved_percent\n"
      "10,2,0.05,2000,9,10,0.3,3\n40,10,0.1,4000,20,25,0.2,12\n");
  return d;
}

}  // namespace bpmcal::reports::test
