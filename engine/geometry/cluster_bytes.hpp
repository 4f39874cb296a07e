#pragma once
// A cluster template as bytes, for passing it out of the child process that reads a cluster HDF5
// file (cluster_io.cpp, hdf5_isolated_call.hpp). Not a file format: both ends are the same build,
// so doubles travel as their raw 8 bytes (exact) and nothing is versioned. The name is not carried
// (the reader sets it). decode_cluster throws FormatError naming `file` on bytes it cannot take apart.
#include <string>

#include "engine/geometry/cluster_template.hpp"

namespace bpmcal::engine {

std::string encode_cluster(const ClusterTemplate& c);
ClusterTemplate decode_cluster(const std::string& bytes, const std::string& file);

}  // namespace bpmcal::engine
