#pragma once

// Shared by the libFuzzer targets: the readers under test take file names, so each input is
// written to one file in a per-process temporary folder (removed at exit) and read back.

#include <fcntl.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <string>

#include <pcl/console/print.h>

namespace greenseg_fuzz {

class InputFile {
 public:
  InputFile() {
    const char* base = std::getenv("TMPDIR");
    std::string pattern = std::string(base && *base ? base : "/tmp") + "/greenseg_fuzz.XXXXXX";
    if (::mkdtemp(pattern.data()) == nullptr) std::abort();
    folder_ = pattern;
    // PCL's own warnings would flood libFuzzer's output at thousands of runs per second.
    pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  }
  ~InputFile() {
    std::error_code ignored;
    std::filesystem::remove_all(folder_, ignored);
  }
  InputFile(const InputFile&) = delete;
  InputFile& operator=(const InputFile&) = delete;

  /// Writes the input as `name` in the folder and returns its path.
  std::string write(const std::uint8_t* data, std::size_t size, const char* name = "input") {
    const std::string path = folder_ + "/" + name;
    const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
    if (fd < 0) std::abort();
    for (std::size_t done = 0; done < size;) {
      const ssize_t n = ::write(fd, data + done, size - done);
      if (n <= 0) std::abort();
      done += static_cast<std::size_t>(n);
    }
    ::close(fd);
    return path;
  }

 private:
  std::string folder_;
};

/// One per process: a static's destructor removes the folder when libFuzzer exits normally.
inline InputFile& inputFile() {
  static InputFile file;
  return file;
}

}  // namespace greenseg_fuzz
