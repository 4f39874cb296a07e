#pragma once
// Scene files (TOML): materials, interactions, particle sets, walls and their motion, how long
// to run and what to write. The schema is documented, with a complete example, in
// data/scenes/README.md. Every error is one line "FILE:LINE: KEY: what was expected" (an
// InputError), raised before anything runs or is written.
#include <filesystem>
#include <memory>
#include <string>

#include "engine/bond_model.hpp"
#include "engine/world.hpp"

namespace bpmcal::calib {

struct SceneOutput {
  double series_interval = 0.0;    // time between rows of series.csv (s); 0: duration / 1000
  double snapshot_interval = 0.0;  // time between HDF5 snapshots (s); 0: start and end only
};

struct SceneStop {
  double duration = 0.0;          // simulated time (s)
  double kinetic_below = -1.0;    // stop early when kinetic + rotational energy < this (J); <0 off
  double min_time = 0.0;          // ... but not before this time (s)
};

struct Scene {
  std::filesystem::path file;
  engine::World world;  // set up and initialised (time step fixed and checked)
  SceneStop stop;
  SceneOutput output;
  std::string source_text;  // the scene file as read, echoed into the output folder
  // [[rocks]]: the library material they are made of and their bonds (null without rocks).
  std::string rock_material;
  std::shared_ptr<engine::BondModel> bonds;
};

// Parses, validates and initialises. Throws InputError.
Scene load_scene(const std::filesystem::path& file);

}  // namespace bpmcal::calib
