#include "tool_batches.h"

#include <signal.h>

#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "pcl_greenseg/io/pcd_io.h"

namespace pcl_greenseg::tools {

namespace {

volatile std::sig_atomic_t g_interrupt_signal = 0;

extern "C" void onInterrupt(int number) {
  if (g_interrupt_signal != 0) {  // asked twice: stop now (a temporary may stay; -resume cleans)
    std::signal(number, SIG_DFL);
    std::raise(number);
    return;
  }
  g_interrupt_signal = number;
}

bool allDigits(const std::string& text) {
  return !text.empty() && std::all_of(text.begin(), text.end(), [](char c) {
    return std::isdigit(static_cast<unsigned char>(c)) != 0;
  });
}

}  // namespace

void installInterruptHandler() {
  struct sigaction action {};
  action.sa_handler = onInterrupt;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART;  // a write in progress completes instead of failing with EINTR
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

int interruptSignal() { return static_cast<int>(g_interrupt_signal); }

int interrupted(const std::string& tool, std::size_t done, std::size_t total) {
  std::cerr << tool << ": interrupted after " << done
            << (total > 0 ? " of " + std::to_string(total) : std::string()) << " frames ("
            << (interruptSignal() == SIGTERM ? "SIGTERM" : "SIGINT")
            << "); run again with -resume to finish" << std::endl;
  return 128 + interruptSignal();
}

bool isCompleteOutput(const std::string& path) {
  PCDCloud cloud;
  std::string ignored;
  return loadPCD(path, cloud, ignored);
}

std::size_t removeStaleTemporaries(const std::string& folder,
                                   const std::function<bool(const std::string&)>& is_output) {
  std::size_t removed = 0;
  std::error_code code;
  for (std::filesystem::directory_iterator it(folder, code), end; !code && it != end;
       it.increment(code)) {
    // writeFileAtomic (pcd_io.cpp) names its temporary "<path>.tmp.<pid>".
    const std::string name = it->path().filename().string();
    const auto mark = name.rfind(".tmp.");
    if (mark == std::string::npos || !allDigits(name.substr(mark + 5)) ||
        !is_output(name.substr(0, mark)) || !it->is_regular_file(code))
      continue;
    std::error_code ignored;
    if (std::filesystem::remove(it->path(), ignored)) ++removed;
  }
  return removed;
}

bool sameFolder(const std::string& a, const std::string& b) {
  std::error_code code;
  return std::filesystem::equivalent(a, b, code) && !code;
}

}  // namespace pcl_greenseg::tools
