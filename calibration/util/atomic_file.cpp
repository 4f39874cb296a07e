#include "calibration/util/atomic_file.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <system_error>
#include <unistd.h>

#include "calibration/util/input_error.hpp"

namespace bpmcal::io {
namespace fs = std::filesystem;

void write_file_atomic(const fs::path& path, std::string_view content) {
  if (path.has_parent_path()) fs::create_directories(path.parent_path());
  const fs::path tmp = path.string() + ".tmp." + std::to_string(::getpid());
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) throw InputError(path.string(), 0, "", std::string("cannot create: ") + std::strerror(errno));
  const char* p = content.data();
  std::size_t left = content.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int err = errno;
      ::close(fd);
      ::unlink(tmp.c_str());
      throw InputError(path.string(), 0, "", std::string("write failed: ") + std::strerror(err));
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  ::fsync(fd);
  ::close(fd);
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    throw InputError(path.string(), 0, "", std::string("rename failed: ") + std::strerror(err));
  }
}

StagingDir::StagingDir(fs::path final_path, bool overwrite)
    : final_(std::move(final_path)), overwrite_(overwrite) {
  if (!overwrite_ && fs::exists(final_))
    throw InputError(final_.string(), 0, "", "exists already (pass --force to replace it)");
  const fs::path parent = final_.has_parent_path() ? final_.parent_path() : fs::path(".");
  fs::create_directories(parent);
  temp_ = parent / ("." + final_.filename().string() + ".partial." + std::to_string(::getpid()));
  fs::remove_all(temp_);
  fs::create_directories(temp_);
}

StagingDir::~StagingDir() {
  if (!committed_) {
    std::error_code ec;
    fs::remove_all(temp_, ec);
  }
}

void StagingDir::commit() {
  // A folder cannot be renamed over a non-empty one, so the old one is moved aside first and
  // removed only once the new one is in place: at every instant one complete version exists.
  fs::path old;
  if (fs::exists(final_)) {
    if (!overwrite_) throw InputError(final_.string(), 0, "", "exists already (pass --force to replace it)");
    old = temp_.string() + ".old";
    fs::remove_all(old);
    fs::rename(final_, old);
  }
  fs::rename(temp_, final_);
  committed_ = true;
  if (!old.empty()) fs::remove_all(old);
}

}  // namespace bpmcal::io
