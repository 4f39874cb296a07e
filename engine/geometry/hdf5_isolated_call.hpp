#pragma once
// Runs libhdf5 calls on a possibly damaged file in a fork()ed child with a CPU-time limit.
// Debian's libhdf5 1.10.8 has bugs that no check before the call can avoid: it segfaults listing
// the attributes of a damaged object header (H5A__close <- H5A__attr_release_table, found by
// fuzz_cluster_h5) and loops forever with flat memory reading a variable-length string through a
// damaged global heap (H5Aread -> H5T__conv_vlen -> H5HG_read -> H5C_protect, found by
// fuzz_hdf5_bundle; tests/fuzz/regressions/). In the child, a crash kills only the child and a
// loop ends at RLIMIT_CPU (SIGXCPU, then SIGKILL one second later); the parent also stops waiting
// at a wall-clock deadline. Either becomes a FormatError naming the file, and the parent's HDF5
// state is untouched. The work's result comes back as bytes through a pipe.
#include <functional>
#include <string>

namespace bpmcal::engine {

// CPU seconds the child may use on a file of `bytes` bytes: 5 s, plus 1 s per 32 MiB (reading a
// valid bundle or cluster file takes well under a second per 32 MiB).
int hdf5_cpu_limit_s(unsigned long long bytes);

// Runs `work` in a child process and returns the bytes it returned. `what` says what the child
// does ("reading the bundle"), for messages. A std::exception thrown by `work` becomes a
// FormatError with its message; a signal, the CPU limit or the wall deadline (30 s + 10 x the CPU
// limit) a FormatError "FILE: libhdf5 crashed (signal N) WHAT: the file is damaged" or
// "FILE: libhdf5 did not finish WHAT within N s of CPU time: the file is damaged".
std::string run_isolated(const std::string& file, const std::string& what, const std::function<std::string()>& work,
                         int cpu_limit_s);

// Where run_isolated runs its work. The product always forks (`child`, the default). A libFuzzer
// target may choose `in_process` (tests/fuzz/fuzz_hdf5_bundle.cpp, fuzz_cluster_h5.cpp): the
// child's coverage counters are its own copy, so libFuzzer sees nothing of the code run there and
// mutates blind. In process, the work runs unguarded and its exceptions become the same
// FormatErrors as the child's; libhdf5's crashes and loops on damaged files then end the fuzzing
// process, as libFuzzer crashes and timeouts (tests/fuzz/README.md says how they are triaged).
enum class Hdf5Isolation { child, in_process };
void set_hdf5_isolation(Hdf5Isolation mode);

}  // namespace bpmcal::engine
