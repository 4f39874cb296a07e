#pragma once
// Carving a packing with a shape leaves surface spheres held by one or two bonds, or none (their
// neighbours fell outside the shape). Under the plate such a sphere is the first to be loaded: its
// bond breaks at a few hundred newtons, the force drops to almost nothing, and the lab-data
// detection (the drop that sheds the most force, when nothing else breaks) reads that as the rock's breakage — a virtual artefact
// a lab rock has no counterpart of. Pruning the spheres with fewer than `min_neighbours`
// would-be bonds, repeatedly until none is left (removing one can weaken another), keeps
// every remaining sphere held in at least that many directions (cf. the "floater" removal of
// Potyondy & Cundall 2004, section 3.1).
#include "calibration/protocols/spb_protocol.hpp"

namespace bpmcal::calib {

// Pairs count as bonded when |xi - xj| < contact_factor (ri + rj), as at bond formation.
// `removed` receives the number of spheres pruned.
ClusterTemplate prune_weakly_bonded(const ClusterTemplate& t, double contact_factor, int min_neighbours,
                                    int* removed = nullptr);

}  // namespace bpmcal::calib
