#include "calibration/library/material_library.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include "calibration/util/input_error.hpp"
#include "calibration/util/atomic_file.hpp"

namespace bpmcal::calib {

namespace {

// An exclusive flock(2) on DIR/.lock for the life of the object.
class FolderLock {
public:
  explicit FolderLock(const std::filesystem::path& dir) {
    const std::filesystem::path p = dir / ".lock";
    fd_ = ::open(p.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) throw InputError(p.string(), 0, "", std::string("cannot open the library lock: ") + std::strerror(errno));
    int rc;
    do {
      rc = ::flock(fd_, LOCK_EX);
    } while (rc != 0 && errno == EINTR);
    if (rc != 0) {
      const int err = errno;
      ::close(fd_);
      throw InputError(p.string(), 0, "", std::string("cannot lock the library: ") + std::strerror(err));
    }
  }
  ~FolderLock() {
    ::flock(fd_, LOCK_UN);
    ::close(fd_);
  }
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

private:
  int fd_ = -1;
};

}  // namespace

Library::Library(std::filesystem::path root) : root_(std::move(root)) {}

std::filesystem::path Library::resolve_root(const std::string& explicit_dir) {
  if (!explicit_dir.empty()) return explicit_dir;
  if (const char* env = std::getenv("BPMCAL_LIBRARY"); env && *env) return env;
  return "data/materials";
}

std::filesystem::path Library::path_of(const std::string& name) const {
  if (!valid_material_name(name))
    throw InputError("", 0, "NAME", "'" + name + "' is not a material name (letters, digits, '.', '_', '-')");
  return root_ / (name + ".toml");
}

bool Library::contains(const std::string& name) const { return std::filesystem::exists(path_of(name)); }

std::vector<LibraryEntry> Library::list() const {
  if (!std::filesystem::is_directory(root_))
    throw InputError(root_.string(), 0, "--library", "not a library folder (it does not exist)");
  std::vector<LibraryEntry> out;
  for (const auto& e : std::filesystem::directory_iterator(root_)) {
    if (!e.is_regular_file() || e.path().extension() != ".toml") continue;
    LibraryEntry le;
    le.name = e.path().stem().string();
    le.path = e.path();
    try {
      RecordReadOptions opt;
      opt.expected_name = le.name;
      le.material = read_material_record(e.path(), opt, &le.notes);
      le.ok = true;
    } catch (const InputError& err) {
      le.error = err.what();
    }
    out.push_back(std::move(le));
  }
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.name < b.name; });
  return out;
}

CalibratedMaterial Library::load(const std::string& name, std::vector<std::string>* notes) const {
  const std::filesystem::path p = path_of(name);
  if (!std::filesystem::exists(p))
    throw InputError(root_.string(), 0, "NAME", "no material '" + name + "' in this library (bpmcal library list)");
  RecordReadOptions opt;
  opt.expected_name = name;
  return read_material_record(p, opt, notes);
}

void Library::add(const CalibratedMaterial& m, bool force) const {
  if (std::string msg = validate(m); !msg.empty()) throw InputError("", 0, "", "record '" + m.name + "': " + msg);
  const std::filesystem::path p = path_of(m.name);
  const std::string text = material_record_text(m);
  {
    // What is written must read back (text that is not UTF-8 would not, say): check first.
    RecordReadOptions opt;
    opt.expected_name = m.name;
    parse_material_record(text, p.string(), opt, nullptr);
  }
  std::error_code ec;
  std::filesystem::create_directories(root_, ec);
  if (!std::filesystem::is_directory(root_))
    throw InputError(root_.string(), 0, "--library", "cannot create the library folder");
  FolderLock lock(root_);
  if (std::filesystem::exists(p) && !force)
    throw InputError(p.string(), 0, "", "record '" + m.name + "' exists already (pass --force to replace it)");
  io::write_file_atomic(p, text);
}

void Library::remove(const std::string& name) const {
  const std::filesystem::path p = path_of(name);
  if (!std::filesystem::is_directory(root_))
    throw InputError(root_.string(), 0, "--library", "not a library folder (it does not exist)");
  FolderLock lock(root_);
  if (!std::filesystem::exists(p))
    throw InputError(root_.string(), 0, "NAME", "no material '" + name + "' in this library");
  std::filesystem::remove(p);
}

void add_material(const Library& lib, const CalibratedMaterial& m, bool force) { lib.add(m, force); }

CalibratedMaterial load_material(const Library& lib, const std::string& name, std::vector<std::string>* notes) {
  return lib.load(name, notes);
}

CalibratedMaterial read_material_draft(const std::filesystem::path& file, std::vector<std::string>* notes) {
  RecordReadOptions opt;
  opt.allow_draft = true;
  return read_material_record(file, opt, notes);
}

}  // namespace bpmcal::calib
