#pragma once
/// @file output_file.hpp
/// The one output layer of wos: every file a command writes goes through OutputFile. It refuses
/// to overwrite one of the command's inputs or anything but a regular file (a directory, a
/// device such as /dev/full, a pipe), writes to a temporary file beside the target, checks
/// every write, and renames the temporary file onto the target only once all of it is written:
/// a failed run leaves no half-written output, and an earlier output stays as it was. The one
/// device taken is /dev/null, written directly: `-o /dev/null` discards an output. A temporary
/// file is removed when its OutputFile goes, and also on SIGINT, SIGTERM or SIGHUP once
/// removeTemporaryOutputsOnSignals() was called.

#include <fstream>
#include <string>
#include <vector>

namespace wos {

/// One output file, written atomically (see the file comment). Not copyable.
class OutputFile {
 public:
  /// Prepares writing `path`, named by `field` in errors (e.g. "-o"); `inputs` are the files
  /// the command reads (empty entries are ignored). Throws InputError naming the path if the
  /// name is empty or too long, its folder does not exist, the target is not a regular file, or
  /// it is one of the inputs.
  OutputFile(std::string path, std::string field, const std::vector<std::string>& inputs = {});
  /// Removes the temporary file unless commit() succeeded.
  ~OutputFile();
  OutputFile(const OutputFile&) = delete;             ///< not copyable
  OutputFile& operator=(const OutputFile&) = delete;  ///< not copyable

  /// The target's path.
  const std::string& path() const { return path_; }
  /// The temporary file beside the target, for writers that take a file name (cairo, fopen);
  /// /dev/null itself when the target is /dev/null.
  const std::string& temporaryPath() const { return temp_; }
  /// A stream on the temporary file (opened on first use).
  std::ostream& stream();
  /// Checks that every write succeeded (stream() state, or that a writer of temporaryPath()
  /// left a file there), closes and renames the temporary file onto the target. Throws
  /// InputError naming the target on failure (e.g. no space left).
  void commit();

 private:
  std::string path_, field_, temp_;
  std::ofstream out_;
  bool opened_ = false, committed_ = false, discard_ = false;
  int slot_ = -1;  // the temporary file's entry in the signal handler's table (-1: none)
};

/// Installs handlers of SIGINT, SIGTERM and SIGHUP that remove every OutputFile's temporary file
/// still open, then end the process as the signal would have (the command line calls it once).
void removeTemporaryOutputsOnSignals();

/// True if `path` is the null device (/dev/null, or another name of it).
bool isNullDevice(const std::string& path);

/// The checks of OutputFile's constructor alone, for outputs written as a stream (the JSON lines
/// of a campaign): throws InputError naming `path` and `field` if the name is empty or too long,
/// its folder does not exist, the target is neither a regular file nor /dev/null, or it is one
/// of the `inputs`.
void checkOutputTarget(const std::string& path, const std::string& field,
                       const std::vector<std::string>& inputs = {});

/// Writes `text` to `path` through OutputFile (same checks and errors).
void writeTextFile(const std::string& path, const std::string& text, const std::string& field,
                   const std::vector<std::string>& inputs = {});

/// Throws InputError if two of the `outputs` (pairs of field and path; empty paths ignored)
/// name the same file, e.g. `-o plan.png --png plan.png`, or one of them is one of the `inputs`.
void checkOutputPaths(const std::vector<std::pair<std::string, std::string>>& outputs,
                      const std::vector<std::string>& inputs = {});

/// True if `a` and `b` name the same file (existing: the same inode; otherwise the same
/// absolute, normalised path).
bool sameFile(const std::string& a, const std::string& b);

}  // namespace wos
