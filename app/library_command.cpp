// `bpmcal library ...`: the calibrated material library (app/runners/library_run.hpp).
#include <iostream>
#include <memory>

#include "app/command_registry.hpp"
#include "app/runners/library_run.hpp"

namespace bpmcal::cli {
namespace {

using namespace bpmcal::calib;

void setup_library(CLI::App& app) {
  CLI::App* lib = app.add_subcommand("library", "calibrated material library: list, show, add, remove, diff, export");
  lib->require_subcommand(1);
  lib->footer("The library is a folder of records NAME.toml: --library DIR, else $BPMCAL_LIBRARY, else data/materials.\n"
              "Examples:\n"
              "  bpmcal library list\n"
              "  bpmcal library show table6-example\n"
              "  bpmcal library add my-draft.toml [--force]\n"
              "  bpmcal library diff table6-example granite-a\n"
              "  bpmcal library export table6-example --format edem\n"
              "  bpmcal spb --material table6-example --tests 8 --out out/table6-material");
  auto o = std::make_shared<LibraryCommandOptions>();
  auto with_library = [o](CLI::App* c) {
    c->add_option("--library", o->library, "library folder (default $BPMCAL_LIBRARY or data/materials)");
  };
  CLI::App* list = lib->add_subcommand("list", "every record with its status; bad records are named (exit 1)");
  with_library(list);
  list->callback([o] { command_exit_status() = run_library_list(*o, std::cout, std::cerr); });

  CLI::App* show = lib->add_subcommand("show", "one record as a readable summary (markdown)");
  show->add_option("NAME", o->name, "material name")->required();
  with_library(show);
  show->callback([o] { command_exit_status() = run_library_show(*o, std::cout, std::cerr); });

  CLI::App* add = lib->add_subcommand("add", "add a record or draft file (checksum stamped; no overwrite without --force)");
  add->add_option("FILE", o->file, "record or draft (TOML, data/materials/README.md)")->required();
  add->add_flag("--force", o->force, "replace an existing record of the same name");
  with_library(add);
  add->callback([o] { command_exit_status() = run_library_add(*o, std::cout, std::cerr); });

  CLI::App* rm = lib->add_subcommand("remove", "remove a record");
  rm->add_option("NAME", o->name, "material name")->required();
  with_library(rm);
  rm->callback([o] { command_exit_status() = run_library_remove(*o, std::cout, std::cerr); });

  CLI::App* diff = lib->add_subcommand("diff", "parameter-by-parameter differences of two records");
  diff->add_option("A", o->name, "first material")->required();
  diff->add_option("B", o->other, "second material")->required();
  with_library(diff);
  diff->callback([o] { command_exit_status() = run_library_diff(*o, std::cout, std::cerr); });

  CLI::App* ex = lib->add_subcommand("export", "write a record as toml, json, csv, markdown or an EDEM parameter table");
  ex->add_option("NAME", o->name, "material name")->required();
  ex->add_option("--format", o->format, "toml | json | csv | markdown | edem (default markdown)");
  ex->add_option("--out", o->out, "write to this file (atomically) instead of standard output");
  with_library(ex);
  ex->callback([o] { command_exit_status() = run_library_export(*o, std::cout, std::cerr); });
}

const CommandRegistration reg(75, setup_library);

}  // namespace
}  // namespace bpmcal::cli
