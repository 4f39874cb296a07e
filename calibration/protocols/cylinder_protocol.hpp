#pragma once
// The BPM_coarse cylinder test (thesis 5.2.2): instead of a rock-shaped cluster, a bonded
// cylindrical bed of bimodal fraction spheres is pressed between the same two plates. The
// thesis used it to calibrate its coarse bed quickly (no particle replacement needed; the same
// bed for every strength setting) and matched ~95 kN, the force its Eq. 19 gives for 13.3 MPa
// with D ~ 80 mm.
//
// The bed: thesis_bimodal(unit) radii (engine/geometry/size_distribution.hpp) for the target
// solid fraction of the cylinder, packed by radius growth inside the cylinder itself
// (engine/geometry/radius_growth_packing.hpp), so the bed's envelope is the cylinder. Loading:
// axial (plates on the flat ends, the usual uniaxial test) or diametral (plates on the curved
// side, a Brazilian-type test). Everything after that is the SPB protocol (spb_protocol.hpp): the
// same record, the same detection, the same fragment analysis.
#include <cstdint>
#include <string>

#include "calibration/protocols/spb_protocol.hpp"

namespace bpmcal::calib {

struct CylinderSpec {
  double diameter = 0.08;   // (m) thesis 5.2.2: D ~ 80 mm for 95 kN at 13.3 MPa
  double height = 0.08;     // (m)
  double unit = 2e-3;       // nominal fraction radius (m): BPM_coarse uses large fraction spheres
  double fraction = 0.58;   // packing solid fraction (-)
  std::uint64_t seed = 52;  // packing seed
  enum class Loading { axial, diametral } loading = Loading::axial;
};

std::string validate(const CylinderSpec& s);

// The packed bed in its own frame: axis z, centred on the origin.
ClusterTemplate cylinder_bed(const CylinderSpec& s);

// The placement that loads the bed as the spec says (identity: axial; 90 deg about x: diametral).
SpbPlacement cylinder_placement(const CylinderSpec& s, std::uint64_t strength_seed);

// One cylinder test: bed, placement, SPB protocol.
SpbResult run_cylinder_test(const CylinderSpec& s, const SpbMaterial& m, const SpbOptions& o,
                            std::uint64_t strength_seed = 1, bool keep_state = false);

}  // namespace bpmcal::calib
