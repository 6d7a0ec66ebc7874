#pragma once

// Batches that lose nothing: interrupts between frames, -resume, stale temporaries.

#include <cstddef>
#include <functional>
#include <string>

namespace pcl_greenseg::tools {

/// SIGINT and SIGTERM only set a flag, so a batch finishes the frame in hand (its output is
/// written whole) and stops between frames; a second signal ends the tool at once, as if
/// no handler were installed.
void installInterruptHandler();
/// The signal that asked the tool to stop (SIGINT or SIGTERM), or 0.
int interruptSignal();
/// Prints "<tool>: interrupted after <done> of <total> frames (...)" (total 0 = unknown) and
/// returns the shell's status for that signal, 128 + signal (130 SIGINT, 143 SIGTERM).
int interrupted(const std::string& tool, std::size_t done, std::size_t total);

/// A batch output that -resume can skip: a regular file that loadPCD reads whole. A
/// leftover temporary, a truncated file or an empty one is not complete.
bool isCompleteOutput(const std::string& path);
/// Removes what an earlier, killed run of a tool left in `folder`: the temporary files
/// "<name>.tmp.<pid>" of savePCDAtomic, for the output names `is_output` accepts. Returns
/// how many were removed.
std::size_t removeStaleTemporaries(const std::string& folder,
                                   const std::function<bool(const std::string&)>& is_output);
/// Same folder (both must exist)?
bool sameFolder(const std::string& a, const std::string& b);

}  // namespace pcl_greenseg::tools
