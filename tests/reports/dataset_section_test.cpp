// The data-set part of a report says what the data set is: its kind comes from dataset.toml
// (synthetic, provenance, generator.command), and the warning and the curves' caption follow it.
#include <catch2/catch.hpp>

#include "reports/dataset_adapter.hpp"
#include "reports/dataset_section.hpp"
#include "tests/reports/sample_views.hpp"

using namespace bpmcal;
using namespace bpmcal::reports;

namespace {

calib::DatasetInfo info(bool synthetic, const std::string& provenance, const std::string& command = "") {
  calib::DatasetInfo i;
  i.synthetic = synthetic;
  i.provenance = provenance;
  if (!command.empty()) i.generator = {{"command", command}};
  return i;
}

std::string section_of(DatasetKind kind, const std::string& plate_programme = "") {
  DatasetView d = test::sample_dataset(30);
  d.kind = kind;
  d.provenance = "bpmcal 0.1.0 virtual SPB test";
  d.generator_command = "bpmcal data synth --seed 1 --out x";
  d.plate_programme = plate_programme;
  d.rig = "hydraulic press, 100 kN load cell";
  HtmlReport r("t");
  add_dataset_sections(r, d);
  return r.html();
}

bool has(const std::string& s, const std::string& what) { return s.find(what) != std::string::npos; }

}  // namespace

TEST_CASE("data set kind: lab, synthetic reconstruction, virtual tests, other synthetic, from dataset.toml") {
  CHECK(dataset_kind(info(false, "measured at LTU, 2011")) == DatasetKind::lab);
  // What bpmcal data synth writes (calibration/labdata/spb_synth.cpp).
  CHECK(dataset_kind(info(true, "Generated, not measured.", "bpmcal data synth --seed 20120601 --out data/spb/k")) ==
        DatasetKind::reconstruction);
  // What bpmcal spb and the calibration's best/ write (calibration/protocols/spb_batch.cpp).
  CHECK(dataset_kind(info(true, "bpmcal 0.1.0 virtual SPB test")) == DatasetKind::virtual_tests);
  CHECK(dataset_kind(info(true, "bpmcal 0.1.0 virtual SPB test; material 'x' of library y")) == DatasetKind::virtual_tests);
  CHECK(dataset_kind(info(true, "drawn from a Weibull distribution by hand")) == DatasetKind::synthetic);
}

TEST_CASE("data set section: the warning and the curves' caption follow the kind") {
  const std::string lab = section_of(DatasetKind::lab);
  CHECK_FALSE(has(lab, "not a record of real rocks"));
  CHECK_FALSE(has(lab, "manually pumped"));
  CHECK(has(lab, "Rig: hydraulic press, 100 kN load cell."));

  const std::string rec = section_of(DatasetKind::reconstruction);
  CHECK(has(rec, "synthetic reconstruction"));
  CHECK(has(rec, "(bpmcal data synth --seed 1 --out x) to honour what the thesis states"));
  CHECK(has(rec, "generator&#39;s model of the thesis&#39;s manually pumped rig"));

  const std::string virt = section_of(DatasetKind::virtual_tests, "constant speed");
  CHECK(has(virt, "This data set is virtual: bonded-particle simulations"));
  CHECK(has(virt, "virtual single particle breakage tests"));
  CHECK(has(virt, "moves at constant speed, so the curves have no pump steps"));
  CHECK_FALSE(has(virt, "thesis states"));
  CHECK_FALSE(has(virt, "manually pumped"));
  CHECK_FALSE(has(virt, "not a record of real rocks"));

  const std::string other = section_of(DatasetKind::synthetic);
  CHECK(has(other, "This data set is synthetic (generated, not measured"));
  CHECK_FALSE(has(other, "thesis states"));
  CHECK_FALSE(has(other, "manually pumped"));
}

TEST_CASE("data set section: figures with nothing to show are left out with a sentence") {
  DatasetView d = test::sample_dataset(20);
  for (auto& s : d.specimens) {
    s.broken = false;
    s.strength_MPa = std::nan("");
    s.mass_g = std::nan("");
  }
  d.has_weibull = false;
  d.has_statistics = false;
  d.has_force_vs_mass = false;
  d.weibull.plot_F.clear();
  d.weibull.plot_strength_MPa.clear();
  d.curves.clear();
  HtmlReport r("t");
  add_dataset_sections(r, d);
  const std::string html = r.html();
  CHECK(r.figure_count() == 1);  // force against height, the unbroken rocks' largest forces
  CHECK(has(html, "No rock broke: the Weibull plot and the strength histogram have nothing to show — figures left out."));
  CHECK(has(html, "No rock has a mass: critical force against mass has nothing to show — figure left out."));
  CHECK(has(html, "No record has a force–displacement curve — figure left out."));
}
