#pragma once

// Shared parsing and I/O of the pcl_greenseg command-line tools: each tool is argument
// parsing and file handling around library calls, and all of it lives here once.

#include <map>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "pcl_greenseg/extrinsics.h"
#include "pcl_greenseg/labels.h"
#include "pcl_greenseg/parameters.h"
#include "pcl_greenseg/pcd_io.h"
#include "pcl_greenseg/point_types.h"

namespace pcl_greenseg::tools {

/// One command-line option, described once for both the help text and the typo check.
struct OptionSpec {
  std::string name;           ///< with its dash, e.g. "-truth_map"
  std::string value;          ///< placeholder of its value ("name", "file"); empty = switch
  std::string help;           ///< one line
  std::string default_value;  ///< shown as "(default: ...)" when not empty
};

/// PCL tool style: "Syntax is: <tool> <synopsis>", the description, then one line per
/// option with its default.
void printHelp(std::ostream& out, const std::string& tool, const std::string& synopsis,
               const std::string& description, const std::vector<OptionSpec>& options);

/// pcl::console silently ignores unknown options and a valued option given last without
/// its value; a mistyped option must not run with defaults instead. Fails with a one-line
/// `error` on either; otherwise returns the positional arguments in order.
bool checkArguments(int argc, const char* const* argv, const std::vector<OptionSpec>& options,
                    std::vector<std::string>& positional, std::string& error);

/// Writes "<tool>: error: <message>" as one line on stderr; returns the exit status 1.
int fail(const std::string& tool, const std::string& message);

/// Read access to `-name value` options and switches, after checkArguments accepted them.
class Arguments {
 public:
  Arguments(int argc, char** argv) : argc_(argc), argv_(argv) {}
  /// `name` with its dash.
  std::optional<std::string> value(const std::string& name) const;
  bool has(const std::string& name) const;

 private:
  int argc_;
  char** argv_;
};

/// Concatenates option lists.
std::vector<OptionSpec> join(std::vector<OptionSpec> first, const std::vector<OptionSpec>& second);

/// -config plus one `-<key>` per GreenSegParameters field, with its value in `defaults`.
std::vector<OptionSpec> parameterOptions(const GreenSegParameters& defaults = GreenSegParameters());
/// -config F.yaml first, then each `-<key> value` on top, all checked by parseParameters.
bool parseParameterOptions(const Arguments& arguments, GreenSegParameters& parameters,
                           std::string& error);

/// -transform, -extrinsics, -extrinsics_file, -extrinsics_table.
std::vector<OptionSpec> extrinsicsOptions();
/// How a frame reaches base_link: one transform for every frame, a per-file table, or none
/// (the input is already in base_link).
struct ExtrinsicsSource {
  std::optional<Extrinsics> fixed;
  std::map<std::string, Extrinsics> table;
  bool use_table = false;
  /// The transform of the file at `path` (looked up by file name in a table).
  bool lookup(const std::string& path, std::optional<Extrinsics>& out, std::string& error) const;
};
bool parseExtrinsicsOptions(const Arguments& arguments, ExtrinsicsSource& source,
                            std::string& error);

/// -label_scheme greenseg|reference|groundfloor (default greenseg).
OptionSpec labelSchemeOption();
bool parseLabelScheme(const Arguments& arguments, LabelScheme& scheme, std::string& error);

/// A loaded input frame: the file as read, and its x y z as PointXYZL (labels 0).
struct Frame {
  PCDCloud pcd;
  pcl::PointCloud<pcl::PointXYZL>::Ptr cloud = pcl::make_shared<pcl::PointCloud<pcl::PointXYZL>>();
  double load_ms = 0.0;
};
/// loadPCD + toXYZL; prints PCL's "Loading file [done, N ms : M points]" when `verbose`.
bool loadFrame(const std::string& path, Frame& frame, std::string& error, bool verbose = true);

/// The camera pose recorded in a PCD VIEWPOINT, when it is not the default identity.
std::optional<Eigen::Isometry3f> viewpointPose(const PCDCloud& pcd);

/// Writes any registered point type as binary-compressed PCD, through a temporary file.
template <typename PointT>
bool saveCloud(const std::string& path, const pcl::PointCloud<PointT>& cloud, std::string& error);

/// Sorted `.pcd` files of a folder; error if the folder cannot be read.
bool listPCDFiles(const std::string& folder, std::vector<std::string>& files, std::string& error);

/// The file name without its folder.
std::string baseName(const std::string& path);

/// Joins folder and file name.
std::string joinPath(const std::string& folder, const std::string& name);

/// Creates the folder (and parents) if missing.
bool ensureFolder(const std::string& folder, std::string& error);

}  // namespace pcl_greenseg::tools
