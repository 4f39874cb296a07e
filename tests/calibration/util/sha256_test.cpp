#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

#include "calibration/util/sha256.hpp"

using namespace bpmcal;

// FIPS 180-4 / NIST CSRC example values (SHA256.pdf, "abc" and the two-block message).
TEST_CASE("sha256 matches the NIST example digests") {
  CHECK(io::sha256_hex("") == "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  CHECK(io::sha256_hex("abc") == "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  CHECK(io::sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq") ==
        "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
}

TEST_CASE("sha256 of a folder changes with any file and not with its location") {
  namespace fs = std::filesystem;
  const fs::path a = fs::temp_directory_path() / "bpmcal_sha_tree_a";
  const fs::path b = fs::temp_directory_path() / "bpmcal_sha_tree_b";
  fs::remove_all(a);
  fs::remove_all(b);
  fs::create_directories(a / "records");
  std::ofstream(a / "dataset.toml") << "name = \"x\"\n";
  std::ofstream(a / "records" / "r1.csv") << "time_s,force_N\n0,1\n";
  const std::string h1 = io::sha256_tree(a);
  fs::copy(a, b, fs::copy_options::recursive);
  CHECK(io::sha256_tree(b) == h1);
  std::ofstream(b / "records" / "r1.csv") << "time_s,force_N\n0,2\n";
  CHECK(io::sha256_tree(b) != h1);
  std::ofstream(a / ".hidden") << "ignored";
  CHECK(io::sha256_tree(a) == h1);
  fs::remove_all(a);
  fs::remove_all(b);
}
