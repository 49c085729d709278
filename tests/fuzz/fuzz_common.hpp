#pragma once
// Shared by the libFuzzer harnesses (docs/testing.md, "Fuzzing"): the readers take file names, so
// each input is written to a private temporary file first. Every InputError is the expected
// outcome for a bad input; anything else that escapes (another exception type, a crash, a
// sanitizer report, a leak) is a finding.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

#include "core/errors.hpp"

namespace dembreak::fuzz {

/// A file under $TMPDIR (default /tmp) unique to this process and `tag`, removed at exit. The pid
/// is written with a fixed width, so that the name's length (which error messages carry) does not
/// vary from run to run: a fixed-seed run (tests/fuzz/smoke.sh) then sees the same inputs.
inline std::string temp_file(const std::string& tag, const std::string& ext) {
  const char* dir = std::getenv("TMPDIR");
  char pid[16];
  std::snprintf(pid, sizeof pid, "%010ld", static_cast<long>(::getpid()));
  return std::string(dir && *dir ? dir : "/tmp") + "/dembreak-fuzz-" + pid + "-" + tag + ext;
}

inline void write_bytes(const std::string& path, std::string_view bytes) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

/// Splits `bytes` at NUL bytes (the harnesses that read several files or strings use NUL as the
/// separator, which no JSON text contains).
inline std::vector<std::string> split_nul(std::string_view bytes) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    const auto end = bytes.find('\0', start);
    parts.emplace_back(bytes.substr(start, end == std::string_view::npos ? std::string_view::npos : end - start));
    if (end == std::string_view::npos) break;
    start = end + 1;
  }
  return parts;
}

/// Runs `body`; an InputError is the documented answer to a bad input and is swallowed. A
/// RunError is too when `run_error_ok` (a computation that may legitimately fail on valid but
/// extreme input, e.g. a fit that does not converge).
template <class F>
void expect_input_error_only(F&& body, bool run_error_ok = false) {
  try {
    body();
  } catch (const InputError&) {
  } catch (const RunError&) {
    if (!run_error_ok) throw;
  }
}

/// HDF5 takes a lock on every open file; the fuzzers open thousands a second.
inline void no_hdf5_locking() { setenv("HDF5_USE_FILE_LOCKING", "FALSE", 1); }

/// The input of LLVMFuzzerTestOneInput as bytes.
inline std::string_view as_bytes(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

/// The body of LLVMFuzzerInitialize for a harness of HDF5 readers: no file locking, and each of
/// `load` (the harness's fixed, valid companion files) loaded once before the first input.
template <class... Load>
int initialize_hdf5(Load&&... load) {
  no_hdf5_locking();
  ((void)load(), ...);
  return 0;
}

/// The body of LLVMFuzzerTestOneInput for a reader of one file: writes the input to this
/// harness's temporary file <tag><ext> and runs `read(path)` under expect_input_error_only.
template <class Read>
int read_one_file(std::string_view bytes, const char* tag, const char* ext, Read&& read) {
  static const std::string path = temp_file(tag, ext);
  write_bytes(path, bytes);
  expect_input_error_only([&] { read(path); });
  return 0;
}

}  // namespace dembreak::fuzz
