#pragma once
// Outputs are written to a temporary name beside the target and renamed into place only on
// success (docs/architecture.md, "Conventions"), so a killed or failed tool never leaves a half-written file that make
// would take as done.
#include <string>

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
  /// Renames the temporary file onto the target. Throws RunError on failure.
  void commit();

 private:
  std::string target_;
  std::string temp_;
  bool committed_ = false;
};

/// Writes `text` to `path` atomically.
void write_text_atomic(const std::string& path, const std::string& text);

}  // namespace dembreak
