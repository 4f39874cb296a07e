#include "engine/geometry/hdf5_isolated_call.hpp"

#include <poll.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <exception>
#include <new>

#include "engine/geometry/format_error.hpp"

// The sanitizers' runtime, when linked (weak: absent from a normal build).
extern "C" void __sanitizer_set_death_callback(void (*callback)(void)) __attribute__((weak));

namespace bpmcal::engine {

namespace {

Hdf5Isolation isolation = Hdf5Isolation::child;

// The work's result, or its exception as the FormatError message the child would send: one
// mapping for both places the work runs.
std::string run_work(const std::string& file, const std::string& what, const std::function<std::string()>& work,
                     bool& failed) {
  failed = false;
  try {
    return work();
  } catch (const std::bad_alloc&) {
    failed = true;
    return file + ": out of memory " + what + " (a damaged file?)";
  } catch (const std::exception& e) {
    failed = true;
    return e.what();
  }
}

void write_all(int fd, const std::string& bytes) {
  for (std::size_t done = 0; done < bytes.size();) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return;  // the parent stopped reading (its deadline): nothing left to tell it
    done += static_cast<std::size_t>(n);
  }
}

// The child: 'R' and the work's bytes, or 'E' and a message. Never returns.
[[noreturn]] void child(int fd, const std::string& file, const std::string& what,
                        const std::function<std::string()>& work, int cpu_limit_s) {
  // Default dispositions: a crash or SIGXCPU kills the child by its signal, which the parent
  // reports, instead of running a handler the child inherited (a sanitizer's or a fuzzer's).
  for (const int sig : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT, SIGXCPU, SIGALRM}) std::signal(sig, SIG_DFL);
  // Under a sanitizer, a memory error that libhdf5 makes on a damaged file (fuzz_hdf5_bundle:
  // memcpy-param-overlap in H5HG_read) is reported and ends the child with a non-zero status,
  // which the parent refuses; libFuzzer's death callback, inherited, would also write a crash
  // artifact from the child as if the fuzzed process had died.
  if (__sanitizer_set_death_callback != nullptr) __sanitizer_set_death_callback(nullptr);
  // No core file of a damaged input's crash in the user's folder.
  const rlimit no_core{0, 0};
  ::setrlimit(RLIMIT_CORE, &no_core);
  // Soft limit: SIGXCPU; hard limit one second later: SIGKILL, should SIGXCPU be blocked.
  const rlimit cpu{static_cast<rlim_t>(cpu_limit_s), static_cast<rlim_t>(cpu_limit_s) + 1};
  ::setrlimit(RLIMIT_CPU, &cpu);
  bool failed = false;
  const std::string result = run_work(file, what, work, failed);
  write_all(fd, (failed ? "E" : "R") + result);
  ::_exit(0);  // no atexit handlers: the parent's stdio buffers and HDF5 state stay the parent's
}

// Reads the child's answer until end of file or the deadline; false at the deadline.
bool read_until(int fd, std::chrono::steady_clock::time_point deadline, std::string& in) {
  char buf[65536];
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) return false;
    pollfd p{fd, POLLIN, 0};
    const int r = ::poll(&p, 1, static_cast<int>(left.count()));
    if (r < 0 && errno == EINTR) continue;
    if (r == 0) return false;
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return true;
    in.append(buf, static_cast<std::size_t>(n));
  }
}

}  // namespace

void set_hdf5_isolation(Hdf5Isolation mode) { isolation = mode; }

int hdf5_cpu_limit_s(unsigned long long bytes) {
  return 5 + static_cast<int>(bytes / (32ull << 20));
}

std::string run_isolated(const std::string& file, const std::string& what, const std::function<std::string()>& work,
                         int cpu_limit_s) {
  if (isolation == Hdf5Isolation::in_process) {
    bool failed = false;
    std::string result = run_work(file, what, work, failed);
    if (failed) throw FormatError(result);
    return result;
  }
  int fds[2];
  if (::pipe(fds) != 0) throw FormatError(file, 0, "cannot start " + what + ": pipe: " + std::strerror(errno));
  const pid_t pid = ::fork();
  if (pid < 0) {
    const int err = errno;
    ::close(fds[0]);
    ::close(fds[1]);
    throw FormatError(file, 0, "cannot start " + what + ": fork: " + std::strerror(err));
  }
  if (pid == 0) {
    ::close(fds[0]);
    child(fds[1], file, what, work, cpu_limit_s);
  }
  ::close(fds[1]);
  // The CPU limit ends a loop; the wall deadline, generous for a loaded machine, ends a child
  // that waits without using CPU.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30 + 10 * cpu_limit_s);
  std::string in;
  const bool finished = read_until(fds[0], deadline, in);
  ::close(fds[0]);
  if (!finished) ::kill(pid, SIGKILL);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  const std::string limit = std::to_string(cpu_limit_s) + " s of CPU time";
  if (!finished || (WIFSIGNALED(status) && (WTERMSIG(status) == SIGXCPU || WTERMSIG(status) == SIGKILL)))
    throw FormatError(file, 0, "libhdf5 did not finish " + what + " within " + limit + ": the file is damaged");
  if (WIFSIGNALED(status))
    throw FormatError(file, 0, "libhdf5 crashed (signal " + std::to_string(WTERMSIG(status)) + ") " + what +
                                   ": the file is damaged");
  if (WIFEXITED(status) && WEXITSTATUS(status) != 0)
    throw FormatError(file, 0, "libhdf5 failed " + what + " (the reading process exited with status " +
                                   std::to_string(WEXITSTATUS(status)) + "): the file is damaged");
  if (in.empty() || (in[0] != 'R' && in[0] != 'E')) throw FormatError(file, 0, "cannot finish " + what + " (damaged file?)");
  if (in[0] == 'E') throw FormatError(in.substr(1));
  return in.substr(1);
}

}  // namespace bpmcal::engine
