// run_isolated (engine/geometry/hdf5_isolated_call.hpp): the work's bytes come back unchanged; a
// thrown message, a crash and an endless loop each become one FormatError naming the file, and
// the loop ends at the CPU limit, not at the caller's patience.
#include <catch2/catch.hpp>

#include <chrono>
#include <csignal>
#include <new>
#include <stdexcept>
#include <string>

#include "engine/geometry/format_error.hpp"
#include "engine/geometry/hdf5_isolated_call.hpp"

using bpmcal::engine::FormatError;
using bpmcal::engine::run_isolated;

namespace {

std::string refusal(const std::function<std::string()>& work, int cpu_limit_s) {
  try {
    run_isolated("f.h5", "reading the thing", work, cpu_limit_s);
  } catch (const FormatError& e) {
    return e.what();
  }
  return "accepted";
}

}  // namespace

TEST_CASE("run_isolated: bytes back exactly, including NUL bytes and a large answer", "[hdf5_isolated]") {
  std::string big(3u << 20, '\0');  // beyond a pipe's buffer: the parent reads while the child writes
  for (std::size_t k = 0; k < big.size(); ++k) big[k] = static_cast<char>(k * 2654435761u >> 13);
  CHECK(run_isolated("f.h5", "x", [&] { return big; }, 5) == big);
  CHECK(run_isolated("f.h5", "x", [] { return std::string(); }, 5).empty());
}

TEST_CASE("run_isolated: a message, a crash and a loop become one refusal naming the file", "[hdf5_isolated]") {
  CHECK(refusal([]() -> std::string { throw FormatError("f.h5", 3, "bad attribute"); }, 5) == "f.h5:3: bad attribute");
  CHECK(refusal([]() -> std::string { throw std::bad_alloc(); }, 5) ==
        "f.h5: out of memory reading the thing (a damaged file?)");
  CHECK(refusal([]() -> std::string {
          std::raise(SIGSEGV);
          return "unreachable";
        }, 5) == "f.h5: libhdf5 crashed (signal 11) reading the thing: the file is damaged");
  // An endless loop with a 1 s CPU limit: refused after about 1 s of the child's CPU time (the
  // wall time on a loaded machine may be longer, but below the 40 s wall deadline for 1 s).
  const auto t0 = std::chrono::steady_clock::now();
  CHECK(refusal([]() -> std::string {
          volatile unsigned long k = 0;
          for (;;) {
            const unsigned long next = k + 1;
            k = next;
          }
        }, 1) == "f.h5: libhdf5 did not finish reading the thing within 1 s of CPU time: the file is damaged");
  CHECK(std::chrono::steady_clock::now() - t0 < std::chrono::seconds(40));
}

TEST_CASE("hdf5_cpu_limit_s: 5 s, plus 1 s per 32 MiB", "[hdf5_isolated]") {
  CHECK(bpmcal::engine::hdf5_cpu_limit_s(0) == 5);
  CHECK(bpmcal::engine::hdf5_cpu_limit_s((32ull << 20) - 1) == 5);
  CHECK(bpmcal::engine::hdf5_cpu_limit_s(32ull << 20) == 6);
  CHECK(bpmcal::engine::hdf5_cpu_limit_s(1ull << 30) == 37);
}

TEST_CASE("set_hdf5_isolation(in_process): the work runs in this process, with the child's refusals", "[hdf5_isolated]") {
  using bpmcal::engine::Hdf5Isolation;
  using bpmcal::engine::set_hdf5_isolation;
  // A side effect of the work is seen here only when it ran in this process (a child's writes
  // stay in the child's copy of memory): the test that the fuzz targets' coverage can see it.
  int calls = 0;
  const auto work = [&] {
    ++calls;
    return std::string("a\0b", 3);
  };
  CHECK(run_isolated("f.h5", "x", work, 5) == std::string("a\0b", 3));
  CHECK(calls == 0);
  set_hdf5_isolation(Hdf5Isolation::in_process);
  CHECK(run_isolated("f.h5", "x", work, 5) == std::string("a\0b", 3));
  CHECK(calls == 1);
  // The same messages as from the child (the test above).
  CHECK(refusal([]() -> std::string { throw FormatError("f.h5", 3, "bad attribute"); }, 5) == "f.h5:3: bad attribute");
  CHECK(refusal([]() -> std::string { throw std::bad_alloc(); }, 5) ==
        "f.h5: out of memory reading the thing (a damaged file?)");
  set_hdf5_isolation(Hdf5Isolation::child);
  CHECK(run_isolated("f.h5", "x", work, 5) == std::string("a\0b", 3));
  CHECK(calls == 1);
}
