#pragma once
// Outputs are written to a temporary name beside the target and renamed into place only on
// success (docs/file-formats.md, "Atomic outputs"), so a killed or failed tool never leaves a
// half-written file that make would take as done.
#include <string>
#include <string_view>

namespace dembreak {

class AtomicFile {
 public:
  /// Reserves `<target>.tmp.<pid>` in the target's folder. Throws InputError when the folder
  /// does not exist.
  explicit AtomicFile(std::string target);
  ~AtomicFile();  // removes the temporary file unless committed
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  const std::string& temp_path() const { return temp_; }
  const std::string& target() const { return target_; }
  /// Writes `bytes` to the temporary file (replacing it) and syncs it to disk. Throws RunError
  /// naming the target and the system's reason (e.g. "No space left on device"); the temporary
  /// file is then removed.
  void write(std::string_view bytes);
  /// Renames the temporary file onto the target. Throws RunError on failure.
  void commit();

 private:
  std::string target_;
  std::string temp_;
  bool committed_ = false;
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
