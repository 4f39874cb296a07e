#pragma once
// ParaView output of a finished virtual test, as two legacy-VTK polydata files (ASCII, readable
// by ParaView and VisIt without an XDMF reader):
//   <stem>_spheres.vtk  one point per sphere with point data radius_m (use a Glyph filter with
//                       scale by radius_m) and fragment_id (the progeny label, fragments.hpp);
//   <stem>_bonds.vtk    one line per bond between the two sphere centres with cell data
//                       intact (1/0) and normal_stress_Pa (tension positive, the last evaluation).
#include <filesystem>

#include "calibration/protocols/spb_protocol.hpp"

namespace bpmcal::calib {

// Needs a result run with keep_state = true. Writes atomically.
void write_paraview(const SpbResult& r, const std::filesystem::path& stem);

}  // namespace bpmcal::calib
