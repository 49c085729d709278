#include "io/atomic_file.hpp"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "core/errors.hpp"

namespace dembreak {

AtomicFile::AtomicFile(std::string target) : target_(std::move(target)) {
  if (target_.empty()) throw InputError("output path is empty");
  const auto parent = std::filesystem::path(target_).parent_path();
  if (!parent.empty() && !std::filesystem::is_directory(parent))
    throw InputError(target_ + ": output folder " + parent.string() + " does not exist");
  temp_ = target_ + ".tmp." + std::to_string(::getpid());
}

AtomicFile::~AtomicFile() {
  if (!committed_) std::remove(temp_.c_str());
}

void AtomicFile::commit() {
  if (std::rename(temp_.c_str(), target_.c_str()) != 0)
    throw RunError(target_ + ": cannot rename " + temp_ + " into place");
  committed_ = true;
}

void write_text_atomic(const std::string& path, const std::string& text) {
  AtomicFile out(path);
  {
    std::ofstream f(out.temp_path(), std::ios::binary);
    if (!f) throw RunError(path + ": cannot write " + out.temp_path());
    f << text;
    f.flush();
    if (!f) throw RunError(path + ": write failed");
  }
  out.commit();
}

}  // namespace dembreak
