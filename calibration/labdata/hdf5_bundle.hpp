#pragma once
// A data set as one HDF5 file ("bundle"), the archival form of a folder, lossless: every field
// of DatasetInfo and every record (doubles exactly, SI units) survives bundle -> folder ->
// bundle. Layout (HDF5 C API, format "bpmcal-spb-bundle" version 1):
//   /                 attributes format, format_version
//   /info             string attributes name, description, rock, provenance, rig, notes;
//                     double attributes density_kg_m3, contact_threshold_N, compression_limit,
//                     sample_rate_Hz; int attribute synthetic
//   /info/generator   one string attribute per generator key
//   /records          int attribute count; groups 000000, 000001, ... in data set order, each
//                     with attributes id, mass_kg, height_m, gap0_m, critical_force_N, broken,
//                     mode, notes and 1-D double datasets time_s, displacement_m, force_N
#include <filesystem>

#include "calibration/labdata/spb_record.hpp"

namespace bpmcal::calib {

// Written through a temporary sibling and renamed into place (atomic).
void write_hdf5_bundle(const Dataset& ds, const std::filesystem::path& path);
Dataset read_hdf5_bundle(const std::filesystem::path& path);
bool is_hdf5_bundle(const std::filesystem::path& path);

}  // namespace bpmcal::calib
