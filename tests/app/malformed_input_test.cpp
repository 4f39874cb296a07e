// Issue 27's malformed-input suite, through the executable as a user meets it: each case writes
// its input files into a fresh folder, runs one command, and checks that it was refused — a
// non-zero exit (no signal), a message naming the file (and the line and key where the format
// has them) or the option — and that nothing was left in the output place: no output, no
// temporary, no half-written folder. Table-driven: one table per parser or command.
#include <catch2/catch.hpp>

#include "tests/cli_run.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>
#include <utility>
#include <vector>

namespace fs = std::filesystem;

namespace {

struct Case {
  std::string name;
  std::vector<std::pair<std::string, std::string>> files;  // relative path, content
  std::string args;                                        // "$T" is the case's folder
  std::vector<std::string> expect;                         // substrings of the message ("$T" too)
};

std::string subst(std::string s, const std::string& t) {
  for (std::size_t p; (p = s.find("$T")) != std::string::npos;) s.replace(p, 2, t);
  return s;
}

std::string source(const std::string& rel) {
  std::ifstream in(std::string(BPMCAL_SOURCE_DIR) + "/" + rel, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The first `line` of `text` replaced, for one-key damage of a valid file.
std::string with_line(const std::string& text, const std::string& from, const std::string& to) {
  const std::size_t p = text.find(from);
  REQUIRE(p != std::string::npos);
  return text.substr(0, p) + to + text.substr(p + from.size());
}

// Anything an output could have left: the out* names and the temporaries of atomic writes.
std::vector<std::string> leftovers(const fs::path& dir) {
  std::vector<std::string> bad;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    const std::string n = e.path().filename().string();
    if (n.rfind("out", 0) == 0 || n.find(".tmp.") != std::string::npos || n.find(".partial.") != std::string::npos ||
        n.find("write-probe") != std::string::npos)
      bad.push_back(e.path().string());
  }
  return bad;
}

fs::path case_dir(const std::string& table, std::size_t i) {
  const fs::path d = fs::temp_directory_path() / ("bpmcal_malformed_" + std::to_string(::getpid())) / table /
                     std::to_string(i);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// Runs every case of a table; returns how many were refused as they should be.
void run_table(const std::string& table, const std::vector<Case>& cases) {
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const Case& c = cases[i];
    const fs::path dir = case_dir(table, i);
    for (const auto& [rel, text] : c.files) {
      fs::create_directories((dir / rel).parent_path());
      std::ofstream(dir / rel, std::ios::binary) << text;
    }
    const auto r = bpmcal::test_support::run_cli(subst(c.args, dir.string()));
    INFO(table << " case " << i << ": " << c.name << "\n$ bpmcal " << subst(c.args, dir.string()) << "\n" << r.output);
    CHECK(r.status > 0);  // -1 would be a signal (a crash)
    for (const auto& e : c.expect) CHECK(r.output.find(subst(e, dir.string())) != std::string::npos);
    CHECK(r.output.find("HDF5-DIAG") == std::string::npos);  // no diagnostic flood,
    CHECK(r.output.find("HDF5: ") == std::string::npos);     // no "infinite loop closing library" at exit
    CHECK(leftovers(dir).empty());
  }
}

const std::string kIndexHeader = "id,mass_g,height_mm,gap0_mm,critical_force_N,broken,mode,notes\n";

std::string data_toml() { return source("data/spb/kallered-synthetic/dataset.toml"); }

}  // namespace

TEST_CASE("malformed lab data: refused with file, line and key; nothing written", "[malformed][data]") {
  const std::string toml = data_toml();
  const std::string one = kIndexHeader + "spb001,18.2,18.28,18.391,4659.6,true,sequential,x\n";
  const std::string rec = source("data/spb/kallered-synthetic/records/spb001.csv");
  auto folder = [&](const std::string& t, const std::string& idx) {
    return std::vector<std::pair<std::string, std::string>>{{"ds/dataset.toml", t}, {"ds/index.csv", idx},
                                                            {"ds/records/spb001.csv", rec}};
  };
  std::vector<Case> cases = {
      {"contact threshold inf", folder(with_line(toml, "contact_threshold_N = 50.0", "contact_threshold_N = inf"), one),
       "data import $T/ds --out $T/out", {"dataset.toml:14: rig.contact_threshold_N: expected a finite number"}},
      {"contact threshold nan", folder(with_line(toml, "contact_threshold_N = 50.0", "contact_threshold_N = nan"), one),
       "data check $T/ds", {"dataset.toml:14: rig.contact_threshold_N"}},
      {"density -inf", folder(with_line(toml, "density_kg_m3 = 2630.0", "density_kg_m3 = -inf"), one),
       "data check $T/ds", {"dataset.toml:10: rock.density_kg_m3"}},
      {"sample rate negative", folder(with_line(toml, "sample_rate_Hz = 50.0", "sample_rate_Hz = -50.0"), one),
       "data check $T/ds", {"dataset.toml:16: rig.sample_rate_Hz: expected a positive rate"}},
      {"empty dataset.toml", folder("", one), "data import $T/ds --out $T/out", {"dataset.toml:1: empty file"}},
      {"stats of zero records", folder(toml, kIndexHeader), "data stats $T/ds", {"$T/ds: the data set holds no records"}},
      {"random bytes named .h5 (check)", {{"rand.h5", std::string("\x89PNG\r\n\x1a\n\x00\x01garbage,1,2\n", 21)}},
       "data check $T/rand.h5", {"rand.h5: not an HDF5 file, though named .h5"}},
      {"random bytes named .h5 (import)", {{"rand.h5", "id,time_s\nr1,0\n"}}, "data import $T/rand.h5 --out $T/out",
       {"rand.h5: not an HDF5 file, though named .h5"}},
      {"cluster file given as a bundle", {{"c.h5", source("tests/fuzz/corpus/cluster_h5/valid.h5")}}, "data check $T/c.h5",
       {"c.h5: format: expected \"bpmcal-spb-bundle\", found \"bpmcal-cluster\""}},
      {"truncated bundle", {{"t.h5", source("tests/fuzz/corpus/hdf5_bundle/valid.h5").substr(0, 3000)}},
       "data import $T/t.h5 --out $T/out", {"t.h5"}},
      {"--skip-lines past the end", {{"log.txt", "a\nb\nc\n"}}, "data import $T/log.txt --out $T/out --skip-lines 10",
       {"log.txt:3: skip_lines: no header line after skipping 10 line(s)"}},
      {"--skip-lines negative", {{"log.txt", "a\n"}}, "data import $T/log.txt --out $T/out --skip-lines -1",
       {"--skip-lines: expected a non-negative number of lines, found -1"}},
      {"output under a file", {{"long.csv", source("tests/fuzz/corpus/long_csv/valid.csv")}, {"plain", "x"}},
       "data import $T/long.csv --out $T/plain/out --keep-errors", {"cannot create the folder $T/plain"}},
      // Checked before the batch: the refusal comes in well under a second, not after the tests.
      {"spb output under a file", {{"plain", "x"}}, "spb --generated-rock --tests 2 --out $T/plain/out",
       {"$T/plain/out: cannot create the folder $T/plain"}},
      {"long CSV non-finite force", {{"l.csv", "id,time_s,displacement_mm,force_N\nr1,0,0,nan\n"}},
       "data import $T/l.csv --out $T/out", {"l.csv:2:"}},
      // A bundle whose force_N is stored as 16-byte floats (tests/fuzz/corpus/hdf5_bundle/): the
      // element-type check that keeps libhdf5 from sizing a conversion buffer by a damaged type.
      {"bundle with a 16-byte float dataset", {{"b.h5", source("tests/fuzz/corpus/hdf5_bundle/bad_float_16_bytes.h5")}},
       "data import $T/b.h5 --out $T/out", {"b.h5: force_N: expected floating-point values of at most 8 bytes"}},
      {"--confidence 1.5", folder(toml, one), "data stats $T/ds --confidence 1.5", {"--confidence: expected a confidence level in (0, 1)"}},
      {"--confidence nan", folder(toml, one), "data stats $T/ds --confidence nan", {"--confidence:"}},
  };
  for (const auto& [opt, bad] : std::vector<std::pair<std::string, std::string>>{
           {"--count", "0"}, {"--count", "-3"}, {"--count", "1e9"}, {"--density", "0"}, {"--density", "nan"},
           {"--weibull-modulus", "-1"}, {"--weibull-modulus", "inf"}, {"--target-mean-MPa", "0"}, {"--noise-N", "-1"},
           {"--noise-rel", "nan"}, {"--p-sequential", "1.5"}, {"--p-crumbling", "-0.1"}, {"--sample-rate", "1"},
           {"--sample-rate", "inf"}})
    cases.push_back({"data synth " + opt + " " + bad, {}, "data synth --out $T/out " + opt + " " + bad, {opt + ": expected"}});
  run_table("data", cases);
}

TEST_CASE("pack options: finite, in range, named; nothing written", "[malformed][pack]") {
  std::vector<Case> cases;
  for (const auto& [opt, bad] : std::vector<std::pair<std::string, std::string>>{
           {"--solid-fraction", "-1"}, {"--solid-fraction", "nan"}, {"--solid-fraction", "0.8"}, {"--solid-fraction", "abc"},
           {"--unit", "0"}, {"--unit", "-1e-3"}, {"--unit", "inf"}, {"--max-overlap", "0"}, {"--max-overlap", "0.6"},
           {"--max-overlap", "nan"}, {"--initial-fraction", "-1"}, {"--initial-fraction", "0"},
           {"--initial-fraction", "2"}, {"--initial-fraction", "nan"}, {"--max-steps", "0"}, {"--max-steps", "-5"},
           {"--repeat", "0"}, {"--repeat", "101"}})
    cases.push_back({"pack " + opt + " " + bad, {}, "pack --container box:0.02,0.02,0.02 --output $T/out.xyzr " + opt + " " + bad,
                     {opt + ": expected"}});
  cases.push_back({"pack into a file's folder", {{"plain", "x"}}, "pack --container box:0.02,0.02,0.02 --solid-fraction 0.3 --output $T/plain/out.h5",
                   {"cannot create the folder $T/plain"}});
  run_table("pack", cases);
}

TEST_CASE("other commands' numeric options: finite, in range, named", "[malformed][options]") {
  std::vector<Case> cases;
  const std::string pack = "data/bench/spb_ball_40mm.xyzr";
  for (const auto& [opt, bad] : std::vector<std::pair<std::string, std::string>>{
           {"--size", "-1"}, {"--size", "nan"}, {"--nominal-radius", "0"}, {"--nominal-radius", "inf"},
           {"--overlap-tolerance", "-0.1"}, {"--overlap-tolerance", "nan"}})
    cases.push_back({"cluster " + opt + " " + bad, {},
                     "cluster --packing " + std::string(BPMCAL_SOURCE_DIR) + "/" + pack + " --shape sphere:0.01 -o $T/out.txt " + opt + " " + bad,
                     {opt + ": expected"}});
  const std::string factors = std::string(BPMCAL_SOURCE_DIR) + "/doe/examples/two_factors.toml";
  for (const auto& [opt, bad] : std::vector<std::pair<std::string, std::string>>{
           {"--replicates", "0"}, {"--replicates", "-2"}, {"--center", "-3"}, {"--blocks", "0"}, {"--runs", "-4"},
           {"--lhs-iterations", "0"}})
    cases.push_back({"doe design " + opt + " " + bad, {}, "doe design --factors " + factors + " -o $T/out.csv " + opt + " " + bad,
                     {opt + ": expected"}});
  for (const auto& [opt, bad] : std::vector<std::pair<std::string, std::string>>{
           {"--threads", "-1"}, {"--threads", "x"}})
    cases.push_back({"bed " + opt + " " + bad, {}, "bed " + std::string(BPMCAL_SOURCE_DIR) + "/data/bed/example.toml --out $T/out " + opt + " " + bad,
                     {opt + ": expected"}});
  for (const auto& [opt, bad] : std::vector<std::pair<std::string, std::string>>{
           {"--steps", "0"}, {"--repeat", "0"}, {"--threads", "-1"}, {"--scaling-steps", "0"}})
    cases.push_back({"bench settle " + opt + " " + bad, {}, "bench settle " + opt + " " + bad, {opt + ": expected"}});
  run_table("options", cases);
}

TEST_CASE("malformed DoE factor files and design CSVs: file, line, key", "[malformed][doe]") {
  const std::string full = source("tests/fuzz/corpus/design_csv/valid_full.csv");
  std::vector<Case> cases = {
      {"high = inf", {{"f.toml", "[[factor]]\nname = \"kn\"\nlow = 1e9\nhigh = inf\n"}}, "doe design --factors $T/f.toml -o $T/out.csv",
       {"f.toml:4: factor[1].high: expected a finite number"}},
      {"low = nan", {{"f.toml", "[[factor]]\nname = \"kn\"\nlow = nan\nhigh = 1\n"}}, "doe design --factors $T/f.toml -o $T/out.csv",
       {"f.toml:3: factor[1].low: expected a finite number"}},
      {"span overflows", {{"f.toml", "[[factor]]\nname = \"kn\"\nlow = -1.7e308\nhigh = 1.7e308\n"}},
       "doe design --factors $T/f.toml -o $T/out.csv", {"f.toml:4: factor[1].high: high - low overflows"}},
      {"log CCD beyond a double", {{"f.toml", "[[factor]]\nname = \"kn\"\nlow = 1\nhigh = 1e308\nscale = \"log\"\n"
                                               "[[factor]]\nname = \"ks\"\nlow = 1\nhigh = 2\n"}},
       "doe design --factors $T/f.toml --type ccd -o $T/out.csv", {"f.toml: factor kn: the design's point at coded"}},
      {"linear CCD beyond a double", {{"f.toml", "[[factor]]\nname = \"kn\"\nlow = 0\nhigh = 1.5e308\n"
                                                  "[[factor]]\nname = \"ks\"\nlow = 1\nhigh = 2\n"}},
       "doe design --factors $T/f.toml --type ccd -o $T/out.csv", {"factor kn: the design's point"}},
      {"coded 7 in a two-level design", {{"d.csv", with_line(full, "factorial,1,-1,170,30", "factorial,7,-1,170,30")}},
       "doe analyze $T/d.csv --response y", {"d.csv:8: column 5 (temperature_coded): expected -1 or +1"}},
      {"coded 0.5 in a two-level design", {{"d.csv", with_line(full, "factorial,1,-1,170,30", "factorial,0.5,-1,165,30")}},
       "doe analyze $T/d.csv --response y", {"d.csv:8: column 5 (temperature_coded)"}},
      {"natural contradicts coded", {{"d.csv", with_line(full, "factorial,-1,1,150,40", "factorial,-1,1,160,40")}},
       "doe analyze $T/d.csv --response y", {"d.csv:9: column 7 (temperature_degC): natural value 160 contradicts the coded value -1"}},
      {"centre point off 0", {{"d.csv", full + "5,5,1,center,0.2,0,162,35,3\n"}}, "doe analyze $T/d.csv --response y",
       {"d.csv:12: column 5 (temperature_coded): expected 0 (a centre point)"}},
      {"coded inf", {{"d.csv", with_line(full, "factorial,1,-1,170,30", "factorial,inf,-1,170,30")}},
       "doe analyze $T/d.csv --response y", {"d.csv:8: column 5 (temperature_coded): 'inf' is not a number"}},
      {"analyze --alpha 0", {{"d.csv", full}}, "doe analyze $T/d.csv --response y --alpha 0", {"--alpha: expected"}},
      {"analyze --alpha 1.5", {{"d.csv", full}}, "doe analyze $T/d.csv --response y --alpha 1.5", {"--alpha: expected"}},
      {"analyze --max-order 0", {{"d.csv", full}}, "doe analyze $T/d.csv --response y --max-order 0", {"--max-order: expected"}},
  };
  run_table("doe", cases);
}

TEST_CASE("malformed STL, clusters and scenes: refused before a run, naming file and facet or spheres", "[malformed][geometry]") {
  const std::string pack = std::string(BPMCAL_SOURCE_DIR) + "/data/bench/spb_ball_40mm.xyzr";
  const std::string stl = std::string(BPMCAL_SOURCE_DIR) + "/tests/fuzz/corpus/stl/";
  std::vector<Case> cases = {
      {"STL NaN vertex (binary)", {}, "cluster --packing " + pack + " --shape " + stl + "bad_nan_binary.stl --size 0.01 -o $T/out.txt",
       {"bad_nan_binary.stl: facet 2: vertex 2 is not a finite number"}},
      {"STL vertex beyond a float (ASCII)", {}, "cluster --packing " + pack + " --shape " + stl + "bad_inf_ascii.stl --size 0.01 -o $T/out.txt",
       {"bad_inf_ascii.stl:5: facet 1: vertex 2 is not a finite number"}},
      {"STL zero-area sliver", {}, "cluster --packing " + pack + " --shape " + stl + "bad_sliver_ascii.stl --size 0.01 -o $T/out.txt",
       {"bad_sliver_ascii.stl:36: facet 5: zero area"}},
      {"STL truncated", {}, "cluster --packing " + pack + " --shape " + stl + "bad_truncated_ascii.stl --size 0.01 -o $T/out.txt",
       {"bad_truncated_ascii.stl"}},
      {"xyzr coincident spheres", {{"c.xyzr", "0 0 0 0.001\n0 0 0 0.001\n0.003 0 0 0.001\n"}},
       "cluster --packing $T/c.xyzr --shape sphere:0.01 -o $T/out.txt", {"c.xyzr", "spheres 1 and 2"}},
      {"xyzr NaN", {{"c.xyzr", "0 0 nan 0.001\n"}}, "cluster --packing $T/c.xyzr --shape sphere:0.01 -o $T/out.txt", {"c.xyzr:1:"}},
      // Found by fuzz_cluster_h5: libhdf5 fails to open it and, with its error printing on,
      // printed "HDF5: infinite loop closing library" at exit.
      {"damaged cluster HDF5 (fuzz regression)", {}, "cluster --packing " + std::string(BPMCAL_SOURCE_DIR) +
           "/tests/fuzz/regressions/cluster_h5/huge_metadata_allocation.h5 --shape sphere:0.01 -o $T/out.txt",
       {"huge_metadata_allocation.h5: cannot open the HDF5 file"}},
      {"damaged HDF5 as a data set (fuzz regression)", {{"d.h5", source("tests/fuzz/regressions/cluster_h5/huge_metadata_allocation.h5")}},
       "data check $T/d.h5", {"d.h5: cannot open the bundle"}},
      // Found by fuzz_cluster_h5: libhdf5 segfaults listing this file's attributes.
      {"libhdf5 crash on a damaged header (fuzz regression)", {}, "cluster --packing " + std::string(BPMCAL_SOURCE_DIR) +
           "/tests/fuzz/regressions/cluster_h5/segv_attribute_name_index.h5 --shape sphere:0.01 -o $T/out.txt",
       // Whether libhdf5 crashes in the child that lists the attributes depends on the heap, so the
       // refusal is either that crash or the missing dataset after it: both name the file.
       {"segv_attribute_name_index.h5: "}},
      // Found by fuzz_cluster_h5 reading in process: spheres/radius declares a 4 GB float, and
      // H5Dread sized its conversion buffer by it (4.2 GB, 10 s) before failing.
      {"cluster HDF5 with a 4 GB element type (fuzz regression)", {}, "spb --cluster " + std::string(BPMCAL_SOURCE_DIR) +
           "/tests/fuzz/regressions/cluster_h5/float_of_4_gb_conversion_buffer.h5 --tests 1 --out $T/out",
       {"float_of_4_gb_conversion_buffer.h5: spheres/radius: expected floating-point values of at most 8 bytes"}},
      // Found by fuzz_cluster_h5 reading in process: libhdf5 reads past a heap block opening the
      // attribute "format" of this damaged header (H5Aopen -> H5O__msg_iterate_real); silent in
      // Release, an ASan report under a sanitizer. The whole file is now read in the child.
      {"libhdf5 over-read opening an attribute (fuzz regression)", {}, "spb --cluster " + std::string(BPMCAL_SOURCE_DIR) +
           "/tests/fuzz/regressions/cluster_h5/h5aopen_format_heap_overflow.h5 --tests 1 --out $T/out",
       {"h5aopen_format_heap_overflow.h5: "}},
      // Found by fuzz_cluster_h5: H5Fopen asks for 8 GB on this damaged superblock (in libhdf5,
      // before any check of bpmcal's); glibc maps it lazily and the open fails. Under
      // AddressSanitizer the reading child reached its 5 s CPU limit instead (measured in CI's
      // sanitizer pass): either way a refusal naming the file.
      {"cluster HDF5 whose superblock asks for 8 GB (fuzz regression)", {}, "spb --cluster " + std::string(BPMCAL_SOURCE_DIR) +
           "/tests/fuzz/regressions/cluster_h5/superblock_8_gb_metadata_allocation.h5 --tests 1 --out $T/out",
       {"superblock_8_gb_metadata_allocation.h5: "}},
      // Found by fuzz_hdf5_bundle: libhdf5 loops forever (flat memory) reading a variable-length
      // string through this bundle's damaged global heap. The bundle is read in a child with a
      // CPU-time limit (engine/geometry/hdf5_isolated_call.hpp): the loop becomes a refusal.
      {"libhdf5 loop on a damaged bundle (fuzz regression, check)", {}, "data check " + std::string(BPMCAL_SOURCE_DIR) +
           "/tests/fuzz/regressions/hdf5_bundle/vlen_string_global_heap_loop.h5",
       {"vlen_string_global_heap_loop.h5: libhdf5 did not finish reading the bundle within 5 s of CPU time: the file is damaged"}},
      {"libhdf5 loop on a damaged bundle (fuzz regression, import)",
       {{"loop.h5", source("tests/fuzz/regressions/hdf5_bundle/vlen_string_global_heap_loop.h5")}},
       "data import $T/loop.h5 --out $T/out", {"$T/loop.h5: libhdf5 did not finish reading the bundle"}},
      // Found by fuzz_hdf5_bundle: libhdf5 reads far out of bounds (memcpy-param-overlap in
      // H5HG_read under ASan, a segfault without) on this bundle's damaged global heap; in the
      // reading child that is a crash (Release) or a sanitizer's exit status (ASan): both name the file.
      {"libhdf5 memory error on a damaged bundle (fuzz regression)", {}, "data check " + std::string(BPMCAL_SOURCE_DIR) +
           "/tests/fuzz/regressions/hdf5_bundle/global_heap_memcpy_overlap.h5",
       {"global_heap_memcpy_overlap.h5: libhdf5 ", "reading the bundle", "the file is damaged"}},
      // Found by hand after the scene's fuzz finding: the same far sphere in a cluster template.
      {"cluster sphere 5e68 m out", {{"far.xyzr", "0 0 0 0.001\n0.002 0 0 0.001\n0 0.002 0 0.001\n5e68 0 0 0.001\n"}},
       "spb --cluster $T/far.xyzr --tests 1 --out $T/out",
       {"far.xyzr: sphere 4 lies 5e+68 m from the others: a cluster's spheres must lie within 1e9 smallest diameters"}},
      {"thesis count too large", {{"c.txt", "5\n0 0 0 1\n"}}, "cluster --packing $T/c.txt --shape sphere:0.01 -o $T/out.txt",
       {"c.txt:2: the first line says 5 spheres but 1 rows follow"}},
      // Found by fuzz_scene: a sphere 5.8e68 m out overflowed the engine's sphere order (UB).
      {"scene sphere 1e68 m out (fuzz regression)", {{"s.toml", source("tests/fuzz/regressions/scene/sphere_1e68_m_out_morton_overflow.toml")}},
       "sim $T/s.toml --out $T/out --quiet",
       {"s.toml:8: particles: sphere 0 (line 8) lies 5.778e+68 m from the others: the spheres must lie within 1e9 smallest diameters"}},
      {"scene coincident spheres", {{"s.toml", source("tests/fuzz/corpus/scene/bad_coincident.toml")}}, "sim $T/s.toml --out $T/out --quiet",
       {"s.toml:9: particles: spheres 0 (line 8) and 1 (line 9) are coincident"}},
      {"scene deep overlap", {{"s.toml", with_line(source("tests/fuzz/corpus/scene/bad_coincident.toml"), "[0.0, 0.0, 0.01, 0.002],\n]",
                                                   "[0.0, 0.0, 0.0115, 0.002],\n]")}},
       "sim $T/s.toml --out $T/out --quiet", {"s.toml:9: particles: spheres 0 (line 8) and 1 (line 9) overlap deeply"}},
  };
  run_table("geometry", cases);
}

// A write-size limit (RLIMIT_FSIZE, SIGXFSZ ignored: write(2) fails with EFBIG) stands in for a
// full disk: one line naming the output, exit 2, no temporary, no crash at exit.
TEST_CASE("a full disk ends in one line naming the file, no temporary, no crash", "[malformed][full-disk]") {
  const fs::path dir = case_dir("full-disk", 0);
  const std::string bin = BPMCAL_BINARY;
  const std::string ds = std::string(BPMCAL_SOURCE_DIR) + "/data/spb/kallered-synthetic";
  const std::vector<std::pair<std::string, std::string>> runs = {
      {"data import " + ds + " --out " + (dir / "out.h5").string(), "out.h5: write failed"},
      {"data import " + ds + " --out " + (dir / "out").string(), "write failed"},
      {"pack --container box:0.03,0.03,0.03 --solid-fraction 0.4 --output " + (dir / "out.h5").string(), "out.h5: write failed"},
      {"pack --container box:0.03,0.03,0.03 --solid-fraction 0.4 --output " + (dir / "out.xyzr").string(), "out.xyzr: write failed"},
  };
  for (const auto& [args, expected] : runs) {
    // ulimit -f counts 1024-byte blocks: 8 kB, below every output here.
    const std::string cmd = "sh -c 'ulimit -f 8; trap \"\" XFSZ; exec " + bin + " " + args + "' 2>&1";
    const auto r = bpmcal::test_support::run_shell(cmd);
    const std::string& out = r.output;
    INFO(cmd << "\n" << out);
    REQUIRE(r.status != -1);
    CHECK(r.status == 2);
    CHECK(out.find(expected) != std::string::npos);
    CHECK(out.find("HDF5-DIAG") == std::string::npos);
    std::size_t errors = 0;
    for (std::size_t at = 0; (at = out.find("bpmcal: error:", at)) != std::string::npos; ++at) ++errors;
    CHECK(errors == 1);
    CHECK(leftovers(dir).empty());
  }
}

// One key of a valid file damaged at a time: the refusal names the file, the key's line and key.
struct KeyDamage {
  const char* from;  // text of the valid file
  const char* to;    // its damaged replacement
  int line;          // the line the message must name
  const char* key;   // the key the message must name
};

TEST_CASE("malformed scenes: one damaged key each, refused with file, line and key", "[malformed][scene]") {
  const std::string scene = source("data/scenes/example_pour.toml");
  const KeyDamage damage[] = {
      {"duration = 0.06 ", "duration = nan ", 7, "duration"},
      {"duration = 0.06 ", "duration = -1.0 ", 7, "duration"},
      {"time_step_fraction = 0.2 ", "time_step_fraction = 5.0 ", 8, "time_step_fraction"},
      {"time_step_fraction = 0.2 ", "time_step_fraction = inf ", 8, "time_step_fraction"},
      {"gravity = [0.0, 0.0, -9.81]", "gravity = [0.0, nan, -9.81]", 9, "gravity"},
      {"max_speed = 20.0 ", "max_speed = -20.0 ", 10, "max_speed"},
      {"threads = 1", "threads = -3", 12, "threads"},
      {"series_interval = 0.001 ", "series_interval = 0.0 ", 15, "series_interval"},
      {"density = 2630.0 ", "density = 0.0 ", 20, "density"},
      {"shear_modulus = 5.571e8 ", "shear_modulus = -5.571e8 ", 21, "shear_modulus"},
      {"poisson = 0.35", "poisson = 0.5", 22, "poisson"},
      {"poisson = 0.35", "poisson = 1.0", 22, "poisson"},
      {"friction = 0.5", "friction = -0.5", 29, "friction"},
      {"restitution = 0.2", "restitution = 1.5", 30, "restitution"},
      {"rolling_friction = 0.001\n\n[[interaction]]", "rolling_friction = nan\n\n[[interaction]]", 31, "rolling_friction"},
      {"count = 150", "count = 0", 41, "count"},
      {"count = 150", "count = 2000000000", 41, "count"},
      {"[0.0, 0.0, 0.036, 0.002]", "[0.0, 0.0, 0.036, -0.002]", 47, "spheres"},
      {"[0.0, 0.0, 0.036, 0.002]", "[0.0, 0.0, inf, 0.002]", 47, "spheres"},
      {"radius = 0.016", "radius = -0.016", 57, "radius"},
      {"axis = [0.0, 0.0, 1.0]", "axis = [0.0, 0.0, 0.0]", 56, "axis"},
      {"normal = [0.0, 0.0, -1.0]", "normal = [nan, 0.0, -1.0]", 66, "normal"},
      {"half_size = [0.015, 0.015]", "half_size = [0.015, -0.015]", 68, "half_size"},
      {"times = [0.03, 0.04, 0.06]", "times = [0.04, 0.03, 0.06]", 71, "times"},
  };
  std::vector<Case> cases;
  for (const auto& d : damage)
    cases.push_back({std::string(d.key) + ": " + d.to, {{"s.toml", with_line(scene, d.from, d.to)}}, "sim $T/s.toml --out $T/out --quiet",
                     {"s.toml:" + std::to_string(d.line) + ":", d.key}});
  run_table("scene", cases);
}

TEST_CASE("malformed SPB parameter files: one damaged key each, refused before any test", "[malformed][params]") {
  const std::string params = source("data/spb-examples/table6.toml");
  const KeyDamage damage[] = {
      {"kn = 1670e9", "kn = -1670e9", 7, "kn"},
      {"kn = 1670e9", "kn = nan", 7, "kn"},
      {"ks = 667e9", "ks = 0.0", 8, "ks"},
      {"sigma_c = 36e6", "sigma_c = inf", 9, "sigma_c"},
      {"tau_c = 24e6", "tau_c = -1.0", 10, "tau_c"},
      {"radius_multiplier = 1.0", "radius_multiplier = 2.0", 11, "bond.radius_multiplier: expected at most 1"},
      {"contact_radius_factor = 1.05", "contact_radius_factor = 0.5", 13,
       "bond.contact_radius_factor: expected 1 <= contact_radius_factor < 2, found 0.5"},
      {"damping_ratio = 0.0", "damping_ratio = -1.0", 14, "damping_ratio"},
      {"density = 2630.0", "density = -2630.0", 17, "density"},
      {"poisson = 0.35", "poisson = 1.0", 19, "poisson"},
      {"friction = 0.5", "friction = nan", 27, "friction"},
      {"compression_limit = 0.10", "compression_limit = 1.5", 37, "compression_limit"},
      {"contact_threshold_N = 50.0", "contact_threshold_N = -50.0", 38, "contact_threshold_N"},
      {"tests = 8", "tests = -8", 42, "tests"},
      {"heights_mm = [22.0, 26.0, 30.0]", "heights_mm = [22.0, nan, 30.0]", 44, "heights_mm"},
  };
  std::vector<Case> cases;
  for (const auto& d : damage)
    cases.push_back({std::string(d.key) + ": " + d.to, {{"p.toml", with_line(params, d.from, d.to)}},
                     "spb --params $T/p.toml --generated-rock --tests 1 --out $T/out",
                     {"p.toml:" + std::to_string(d.line) + ":", d.key}});
  run_table("params", cases);
}

TEST_CASE("malformed option values of the geometry, DoE and data commands: the option named", "[malformed][values]") {
  const std::string p = std::string(BPMCAL_SOURCE_DIR) + "/data/bench/spb_ball_40mm.xyzr";
  const std::string f = std::string(BPMCAL_SOURCE_DIR) + "/doe/examples/two_factors.toml";
  const std::string d = std::string(BPMCAL_SOURCE_DIR) + "/tests/fuzz/corpus/design_csv/valid_full.csv";
  const std::vector<std::pair<std::string, std::string>> runs = {
      {"pack --container cylinder:-1,1 --output $T/out.xyzr", "--container: sizes in 'cylinder:-1,1' must be > 0"},
      {"pack --container box:nan,1,1 --output $T/out.xyzr", "--container: 'nan' in 'nan,1,1' is not a number"},
      {"pack --container cylinder:1 --output $T/out.xyzr", "--container: expected 2 comma-separated numbers"},
      {"pack --container sphere:1 --output $T/out.xyzr", "--container: expected cylinder:RADIUS,HEIGHT"},
      {"pack --container box:0.02,0.02,0.02 --mode 2,0.5,1,3,nan --output $T/out.xyzr", "--mode: 'nan'"},
      {"pack --container box:0.02,0.02,0.02 --mode 2,0.5,3,1,1 --output $T/out.xyzr", "--mode/--unit: mode 1"},
      {"pack --container box:0.02,0.02,0.02 --output $T/out.txt", "--output: expected a file name ending in .xyzr or .h5"},
      {"cluster --packing " + p + " --shape bogus:1 -o $T/out.txt", "--shape: expected sphere:R"},
      {"cluster --packing " + p + " --shape sphere:-1 -o $T/out.txt", "--shape: sizes in 'sphere:-1' must be > 0"},
      {"cluster --packing " + p + " --shape ellipsoid:1,nan,1 -o $T/out.txt", "--shape: 'nan'"},
      {"cluster --packing " + p + " --shape box:0,1,1 -o $T/out.txt", "--shape: sizes in 'box:0,1,1' must be > 0"},
      {"cluster --packing " + p + " --shape sphere:0.01 --position 0,nan,0 -o $T/out.txt", "--position: 'nan'"},
      {"cluster --packing " + p + " --shape sphere:0.01 --rotation 0,0,0,0 -o $T/out.txt", "--rotation: the quaternion '0,0,0,0' has zero length"},
      {"cluster --packing " + p + " --shape sphere:0.01 --size-of bogus -o $T/out.txt", "--size-of: expected height, extent or eqdiam"},
      {"cluster --packing $T/none.xyzr --shape sphere:0.01 -o $T/out.txt", "$T/none.xyzr: cannot open the file"},
      {"doe design --factors " + f + " --type bogus -o $T/out.csv", "--type: expected full, fractional"},
      {"doe design --factors " + f + " --type ccd --ccd bogus -o $T/out.csv", "--ccd: expected circumscribed"},
      {"doe design --factors " + f + " --type ccd --alpha bogus -o $T/out.csv", "--alpha: expected rotatable or orthogonal"},
      {"doe design --factors " + f + " --type fractional --resolution 99 -o $T/out.csv", "--resolution: expected"},
      {"doe design --factors " + f + " --type lhs -o $T/out.csv", "--runs: a Latin hypercube needs --runs N"},
      {"doe design --factors " + f + " --foldover Z -o $T/out.csv", "--foldover: 'Z' is neither"},
      {"doe design --factors $T/none.toml -o $T/out.csv", "$T/none.toml: cannot open factor file"},
      {"data import $T/none --out $T/out", "$T/none: cannot open"},
      {"data import " + p + " --from bogus --out $T/out", "--from: expected auto, folder, bundle, long or raw"},
      {"data import " + p + " --from raw --delimiter x --out $T/out", "--delimiter: expected tab"},
      {"data synth --out $T/out --curve-model bogus", "--curve-model"},
      {"doe analyze $T/none.csv --response y", "$T/none.csv: cannot open design file"},
      {"doe analyze " + d + " --response y --model bogus", "--model: expected auto, linear"},
      {"doe analyze " + d + " --response nope", "valid_full.csv:7: --response nope: no such response column"},
      {"doe analyze " + d + " --response y --desirability y:max:2:1", "--desirability y:max:2:1: needs L < T"},
      {"shape --rock --elongation 0 -o $T/out.stl", "--elongation: expected a ratio in (0, 1]"},
      {"shape --rock --flatness 1.5 -o $T/out.stl", "--flatness: expected a ratio in (0, 1]"},
      {"shape --rock --facets -1 -o $T/out.stl", "--facets: expected an integer 0..1000"},
      {"shape --rock --max-cut nan -o $T/out.stl", "--max-cut: expected a fraction in [0, 0.9]"},
      {"shape --rock --subdivision 9 -o $T/out.stl", "--subdivision: expected an icosphere level 1..6"},
  };
  std::vector<Case> cases;
  for (const auto& [args, expected] : runs) cases.push_back({args, {}, args, {expected}});
  run_table("values", cases);
}
