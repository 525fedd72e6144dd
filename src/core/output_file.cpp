#include "wos/core/output_file.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <system_error>
#include <utility>

#include "wos/core/error.hpp"

namespace wos {

namespace fs = std::filesystem;

namespace {

constexpr std::size_t kMaxNameBytes = 255;  // NAME_MAX of Linux file systems

// The temporary files the signal handler removes: the c_str() of each live OutputFile's temp_
// (stable while it lives). Lock-free slots, so that the handler only reads atomics and calls
// unlink(), both async-signal-safe.
constexpr int kSignalSlots = 256;
std::array<std::atomic<const char*>, kSignalSlots> gTemporaryFiles{};

int registerTemporary(const char* path) {
  for (int i = 0; i < kSignalSlots; ++i) {
    const char* expected = nullptr;
    if (gTemporaryFiles[static_cast<std::size_t>(i)].compare_exchange_strong(expected, path))
      return i;
  }
  return -1;  // more than 256 outputs at once: this one is only removed by its destructor
}

void unregisterTemporary(int slot) {
  if (slot >= 0) gTemporaryFiles[static_cast<std::size_t>(slot)].store(nullptr);
}

extern "C" void removeTemporariesAndExit(int sig) {
  for (std::atomic<const char*>& slot : gTemporaryFiles) {
    const char* p = slot.exchange(nullptr);
    if (p != nullptr) ::unlink(p);
  }
  std::raise(sig);  // SA_RESETHAND restored the default action
}

fs::path normalised(const std::string& p) {
  std::error_code ec;
  const fs::path a = fs::weakly_canonical(fs::absolute(p, ec), ec);
  return ec ? fs::path(p).lexically_normal() : a;
}

}  // namespace

void removeTemporaryOutputsOnSignals() {
  for (const int sig : {SIGINT, SIGTERM, SIGHUP}) {
    struct sigaction action {};
    action.sa_handler = removeTemporariesAndExit;
    sigemptyset(&action.sa_mask);
    action.sa_flags = SA_RESETHAND;
    ::sigaction(sig, &action, nullptr);
  }
}

bool isNullDevice(const std::string& path) {
  struct stat a {
  }, b{};
  return !path.empty() && ::stat(path.c_str(), &a) == 0 && ::stat("/dev/null", &b) == 0 &&
         S_ISCHR(a.st_mode) && a.st_rdev == b.st_rdev;
}

bool sameFile(const std::string& a, const std::string& b) {
  if (a.empty() || b.empty()) return false;
  std::error_code ec;
  if (fs::exists(a, ec) && fs::exists(b, ec)) return fs::equivalent(a, b, ec);
  return normalised(a) == normalised(b);
}

void checkOutputPaths(const std::vector<std::pair<std::string, std::string>>& outputs,
                      const std::vector<std::string>& inputs) {
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    for (std::size_t j = i + 1; j < outputs.size(); ++j)
      if (sameFile(outputs[i].second, outputs[j].second))
        throw InputError(outputs[j].second, outputs[j].first,
                         "names the same file as " + outputs[i].first);
    for (const std::string& in : inputs)
      if (sameFile(outputs[i].second, in))
        throw InputError(outputs[i].second, outputs[i].first,
                         "is one of this command's input files: not overwritten");
  }
}

void checkOutputTarget(const std::string& path, const std::string& field,
                       const std::vector<std::string>& inputs) {
  if (path.empty()) throw InputError("command line", field, "the output file name is empty");
  if (isNullDevice(path)) return;  // discarded: nothing to overwrite
  const fs::path p(path);
  const std::string name = p.filename().string();
  if (name.empty() || name == "." || name == "..")
    throw InputError(path, field, "not a file name (a folder?)");
  if (name.size() > kMaxNameBytes)
    throw InputError(path.substr(0, 60) + "...", field,
                     "file name longer than 255 bytes (" + std::to_string(name.size()) + ")");
  const fs::path dir = p.has_parent_path() ? p.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw InputError(path, field, "its folder does not exist");
  const fs::file_status st = fs::status(p, ec);
  if (fs::exists(st)) {
    if (fs::is_directory(st)) throw InputError(path, field, "is a folder, not a file");
    if (!fs::is_regular_file(st))
      throw InputError(path, field,
                       "not a regular file (a device or a pipe; only /dev/null is taken): "
                       "not replaced");
  }
  for (const std::string& in : inputs)
    if (sameFile(path, in))
      throw InputError(path, field, "is one of this command's input files: not overwritten");
}

OutputFile::OutputFile(std::string path, std::string field, const std::vector<std::string>& inputs)
    : path_(std::move(path)), field_(std::move(field)) {
  checkOutputTarget(path_, field_, inputs);
  if (isNullDevice(path_)) {  // written directly, never renamed over
    discard_ = true;
    temp_ = path_;
    return;
  }
  const fs::path p(path_);
  const fs::path dir = p.has_parent_path() ? p.parent_path() : fs::path(".");
  std::string pattern = (dir / ".wos-tmp-XXXXXX").string();
  const int fd = ::mkstemp(pattern.data());
  if (fd < 0)
    throw InputError(path_, field_,
                     std::string("cannot write in its folder: ") + std::strerror(errno));
  // mkstemp's 0600, widened to what the umask allows a new file (or the old file's mode).
  const mode_t mask = ::umask(0);
  ::umask(mask);
  mode_t mode = static_cast<mode_t>(0666 & ~mask);
  struct stat old {};
  if (::stat(path_.c_str(), &old) == 0) mode = old.st_mode & 07777;
  (void)::fchmod(fd, mode);
  ::close(fd);
  temp_ = pattern;
  slot_ = registerTemporary(temp_.c_str());
}

OutputFile::~OutputFile() {
  unregisterTemporary(slot_);
  if (committed_ || temp_.empty() || discard_) return;
  if (out_.is_open()) out_.close();
  std::remove(temp_.c_str());
}

std::ostream& OutputFile::stream() {
  if (!opened_) {
    out_.open(temp_, std::ios::binary | std::ios::trunc);
    opened_ = true;
    if (!out_) throw InputError(path_, field_, "cannot write the output file");
  }
  return out_;
}

void OutputFile::commit() {
  if (committed_) return;
  if (opened_) {
    out_.flush();
    const bool good = static_cast<bool>(out_);
    out_.close();
    if (!good || out_.fail())
      throw InputError(path_, field_, "writing failed (no space left on the device?)");
  }
  if (discard_) {
    committed_ = true;
    return;
  }
  std::error_code ec;
  if (!fs::is_regular_file(temp_, ec))
    throw InputError(path_, field_, "the output was not written");
  if (std::rename(temp_.c_str(), path_.c_str()) != 0)
    throw InputError(path_, field_,
                     std::string("cannot replace the file: ") + std::strerror(errno));
  unregisterTemporary(slot_);
  slot_ = -1;
  committed_ = true;
}

void writeTextFile(const std::string& path, const std::string& text, const std::string& field,
                   const std::vector<std::string>& inputs) {
  OutputFile f(path, field, inputs);
  f.stream() << text;
  f.commit();
}

}  // namespace wos
