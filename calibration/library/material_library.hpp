#pragma once
// A material library: a folder of records, one file NAME.toml per material (material_record.hpp).
//
// Where: an explicit folder (--library DIR) wins, else the environment variable BPMCAL_LIBRARY,
// else data/materials/ relative to the working directory (the shipped library, when bpmcal runs
// from the repository root).
//
// Safety (issue 7):
//  - every write goes through io::write_file_atomic (temporary sibling, fsync, rename), so a
//    reader or a crash never sees half a record;
//  - add and remove hold an exclusive flock(2) on DIR/.lock for the whole check-then-write, so two
//    processes (or threads: each takes its own open file description) adding at once are
//    serialised: both records land when the names differ, and when they are the same the second
//    finds the first and fails unless forced; nothing is lost silently;
//  - an existing record is replaced only with force;
//  - every read verifies the record's checksum; list reports a bad record by name and goes on.
// There is no index file to keep in step: the folder is the index.
#include <filesystem>
#include <string>
#include <vector>

#include "calibration/library/material_record.hpp"

namespace bpmcal::calib {

struct LibraryEntry {
  std::string name;                 // file stem
  std::filesystem::path path;
  bool ok = false;                  // loaded and verified
  std::string error;                // why not (one line) when !ok
  std::vector<std::string> notes;   // migration notes
  CalibratedMaterial material;      // when ok
};

class Library {
public:
  explicit Library(std::filesystem::path root);

  // explicit_dir if non-empty, else $BPMCAL_LIBRARY if set and non-empty, else data/materials.
  static std::filesystem::path resolve_root(const std::string& explicit_dir);

  const std::filesystem::path& root() const { return root_; }
  std::filesystem::path path_of(const std::string& name) const;  // InputError on a bad name
  bool contains(const std::string& name) const;

  // Every *.toml record in name order; bad ones are entries with ok = false.
  std::vector<LibraryEntry> list() const;

  // Loads and verifies one record; InputError naming it when missing, corrupted or invalid.
  CalibratedMaterial load(const std::string& name, std::vector<std::string>* notes = nullptr) const;

  // Validates and writes the record under the lock (see above).
  void add(const CalibratedMaterial& m, bool force) const;

  void remove(const std::string& name) const;

private:
  std::filesystem::path root_;
};

// The calls of the calibration loop.
void add_material(const Library& lib, const CalibratedMaterial& m, bool force);
CalibratedMaterial load_material(const Library& lib, const std::string& name,
                                 std::vector<std::string>* notes = nullptr);

// A record or a draft (no checksum; templates may name cluster files, relative to the draft's
// folder) read for adding.
CalibratedMaterial read_material_draft(const std::filesystem::path& file, std::vector<std::string>* notes = nullptr);

}  // namespace bpmcal::calib
