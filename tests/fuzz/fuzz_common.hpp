#pragma once
// Shared by the fuzz_<name>.cpp targets: a scratch directory, file writes,
// the "only this exception is allowed" rule and the input filter that keeps
// a fuzzed file name away from devices and pseudo files.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

namespace platoon::fuzz {

// Any report here is a finding: abort() makes libFuzzer save the input.
[[noreturn]] inline void fail(const std::string& what) {
  std::fprintf(stderr, "FUZZ CONTRACT VIOLATION: %s\n", what.c_str());
  std::fflush(stderr);
  std::abort();
}

// A private directory under $TMPDIR (run_fuzz.sh points it into the build
// tree), removed at normal exit.
class ScratchDir {
 public:
  ScratchDir() {
    const char* tmp = std::getenv("TMPDIR");
    std::string pattern = std::string(tmp && *tmp ? tmp : "/tmp") + "/platoon-fuzz-XXXXXX";
    if (::mkdtemp(pattern.data()) == nullptr) fail("mkdtemp " + pattern);
    path_ = pattern;
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

inline ScratchDir& scratch() {
  static ScratchDir dir;
  return dir;
}

// Unlinks first: rewriting a file in place by truncation makes ext4 flush it
// at close (auto_da_alloc), which costs a disk write per fuzz input.
inline void write_file(const std::filesystem::path& file, std::string_view bytes) {
  std::error_code ec;
  std::filesystem::remove(file, ec);
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  out.close();
  if (!out) fail("cannot write " + file.string());
}

// Scenario and channel files name other files (profile_file, trace_file).
// Reading /dev/zero or a FIFO would hang by design, not by bug: inputs that
// could name one are skipped.
inline bool names_special_files(std::string_view bytes) {
  for (const std::string_view bad : {"dev/", "proc/", "sys/", "run/", "fd/"})
    if (bytes.find(bad) != std::string_view::npos) return true;
  return false;
}

inline std::string_view as_text(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

}  // namespace platoon::fuzz
