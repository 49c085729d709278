#pragma once
// Outputs are written to an unnamed file in the target's folder (O_TMPFILE), named
// `<target>.tmp.<pid>` and renamed into place only on success (docs/file-formats.md), so a killed
// or failed tool never leaves a half-written file that make would take as done, and a kill during
// the write leaves no temporary file either. Where the file system has no O_TMPFILE the file is
// named from the start.
#include <string>
#include <string_view>

namespace dembreak {

class AtomicFile {
 public:
  /// Reserves `<target>.tmp.<pid>` in the target's folder (nothing is created yet). Throws
  /// InputError when the folder does not exist.
  explicit AtomicFile(std::string target);
  ~AtomicFile();  // removes the temporary file unless committed
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  /// The temporary name, for a writer that creates the file itself (a plotting program); such a
  /// file is renamed by commit() without write().
  const std::string& temp_path() const { return temp_; }
  const std::string& target() const { return target_; }
  /// Writes `bytes` to a new temporary file (replacing an earlier one) and syncs it to disk.
  /// Throws RunError naming the target and the system's reason (e.g. "No space left on
  /// device"); the temporary file is then removed.
  void write(std::string_view bytes);
  /// Names the written file `temp_path()` and renames it onto the target. Throws RunError.
  void commit();
  /// True while the written bytes are in a file without a name (O_TMPFILE).
  bool unnamed() const { return fd_ >= 0 && !named_; }

 private:
  std::string target_;
  std::string temp_;
  int fd_ = -1;          // the written file while it is open
  bool named_ = false;   // the written file has the name temp_
  bool committed_ = false;
  void discard();        // closes and removes the written file
};

/// Writes `text` to `path` atomically.
void write_text_atomic(const std::string& path, const std::string& text);

/// Checks, before a tool starts its work, that `path` can be written: its folder exists, is a
/// folder and takes a new file (a probe file is created and removed), and `path` is not a folder.
/// Throws InputError naming the path and the reason.
void check_output_path(const std::string& path);

/// Checks that `folder` is a writable folder or can be created (its nearest existing ancestor is
/// a writable folder and nothing but a folder has its name). Throws InputError naming it.
void check_output_folder(const std::string& folder);

}  // namespace dembreak
