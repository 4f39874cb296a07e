#pragma once
// `bpmcal library list | show NAME | add FILE [--force] | remove NAME | diff A B |
//  export NAME --format toml|json|csv|markdown|edem [--out FILE]` (thin CLI: the options structs
// and run functions live here, callable from tests; cli/library_command.cpp binds them).
// Input errors throw InputError (exit 2); run_library_list returns 1 when a record is bad.
#include <ostream>
#include <string>

namespace bpmcal::calib {

struct LibraryCommandOptions {
  std::string library;  // --library DIR ("" : $BPMCAL_LIBRARY or data/materials)
  std::string name;     // show, remove, export
  std::string other;    // diff: the second name
  std::string file;     // add
  bool force = false;   // add
  std::string format = "markdown";  // export
  std::string out;      // export: a file (atomic) instead of stdout
};

int run_library_list(const LibraryCommandOptions& o, std::ostream& out, std::ostream& err);
int run_library_show(const LibraryCommandOptions& o, std::ostream& out, std::ostream& err);
int run_library_add(const LibraryCommandOptions& o, std::ostream& out, std::ostream& err);
int run_library_remove(const LibraryCommandOptions& o, std::ostream& out, std::ostream& err);
int run_library_diff(const LibraryCommandOptions& o, std::ostream& out, std::ostream& err);
int run_library_export(const LibraryCommandOptions& o, std::ostream& out, std::ostream& err);

}  // namespace bpmcal::calib
