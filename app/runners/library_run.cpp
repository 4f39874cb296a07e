#include "app/runners/library_run.hpp"

#include <cmath>
#include <cstdio>

#include "calibration/util/input_error.hpp"
#include "calibration/util/atomic_file.hpp"
#include "calibration/util/sha256.hpp"
#include "calibration/util/number_text.hpp"
#include "calibration/library/material_export.hpp"
#include "calibration/library/material_library.hpp"

namespace bpmcal::calib {

namespace {

Library library_of(const LibraryCommandOptions& o) { return Library(Library::resolve_root(o.library)); }

void print_notes(const std::vector<std::string>& notes, std::ostream& err) {
  for (const auto& n : notes) err << "note: " << n << "\n";
}

std::string pad(const std::string& s, std::size_t w) { return s.size() >= w ? s : s + std::string(w - s.size(), ' '); }

}  // namespace

int run_library_list(const LibraryCommandOptions& o, std::ostream& out, std::ostream& err) {
  const Library lib = library_of(o);
  const auto entries = lib.list();
  int bad = 0;
  out << "library " << lib.root().string() << ": " << entries.size() << " record(s)\n";
  for (const auto& e : entries) {
    if (!e.ok) {
      ++bad;
      out << pad(e.name, 24) << " BAD: not loaded (see below)\n";
      err << e.error << "\n";
      continue;
    }
    print_notes(e.notes, err);
    const auto& m = e.material;
    std::size_t spheres = 0;
    for (const auto& t : m.templates) spheres += t.spheres.size();
    out << pad(e.name, 24) << " " << pad(m.status, 40) << " " << m.parameters.size() << " calibrated parameter(s), "
        << m.templates.size() << " template(s) (" << spheres << " spheres)\n";
  }
  return bad ? 1 : 0;
}

int run_library_show(const LibraryCommandOptions& o, std::ostream& out, std::ostream& err) {
  std::vector<std::string> notes;
  const CalibratedMaterial m = library_of(o).load(o.name, &notes);
  print_notes(notes, err);
  out << export_material(m, ExportFormat::markdown);
  return 0;
}

int run_library_add(const LibraryCommandOptions& o, std::ostream& out, std::ostream& err) {
  if (o.file.empty()) throw InputError("", 0, "FILE", "a record or draft file is required");
  std::vector<std::string> notes;
  const CalibratedMaterial m = read_material_draft(o.file, &notes);
  print_notes(notes, err);
  const Library lib = library_of(o);
  add_material(lib, m, o.force);
  out << "added '" << m.name << "' to " << lib.root().string() << " (" << lib.path_of(m.name).string() << ", sha256 "
      << io::sha256_file(lib.path_of(m.name)).substr(0, 16) << "...)\n";
  return 0;
}

int run_library_remove(const LibraryCommandOptions& o, std::ostream& out, std::ostream&) {
  const Library lib = library_of(o);
  lib.remove(o.name);
  out << "removed '" << o.name << "' from " << lib.root().string() << "\n";
  return 0;
}

int run_library_diff(const LibraryCommandOptions& o, std::ostream& out, std::ostream& err) {
  const Library lib = library_of(o);
  std::vector<std::string> notes;
  const CalibratedMaterial a = lib.load(o.name, &notes), b = lib.load(o.other, &notes);
  print_notes(notes, err);
  std::vector<DiffRow> rows;
  for (auto& r : diff_materials(a, b))
    if (r.key != "name") rows.push_back(std::move(r));
  if (rows.empty()) {
    out << "'" << a.name << "' and '" << b.name << "' " << (a.name == b.name ? "are the same record" : "differ in name only")
        << "\n";
    return 0;
  }
  std::size_t wk = 3, wa = a.name.size(), wb = b.name.size();
  for (const auto& r : rows) {
    wk = std::max(wk, r.key.size());
    wa = std::max(wa, std::min<std::size_t>(r.a.size(), 40));
    wb = std::max(wb, std::min<std::size_t>(r.b.size(), 40));
  }
  auto cut = [](const std::string& s) { return s.size() > 40 ? s.substr(0, 37) + "..." : s; };
  out << pad("key", wk) << "  " << pad(a.name, wa) << "  " << pad(b.name, wb) << "  unit     change\n";
  for (const auto& r : rows) {
    out << pad(r.key, wk) << "  " << pad(cut(r.a), wa) << "  " << pad(cut(r.b), wb) << "  " << pad(r.unit, 7) << "  "
        << (std::isfinite(r.relative_change) ? (r.relative_change >= 0 ? "+" : "") + format_fixed(100.0 * r.relative_change, 2) + " %"
                                             : std::string(""))
        << "\n";
  }
  return 0;
}

int run_library_export(const LibraryCommandOptions& o, std::ostream& out, std::ostream& err) {
  const ExportFormat f = parse_export_format(o.format);
  std::vector<std::string> notes;
  const CalibratedMaterial m = library_of(o).load(o.name, &notes);
  print_notes(notes, err);
  const std::string text = export_material(m, f);
  if (o.out.empty()) {
    out << text;
  } else {
    io::write_file_atomic(o.out, text);
    out << "wrote " << o.out << "\n";
  }
  return 0;
}

}  // namespace bpmcal::calib
