#pragma once

// Shared parsing and I/O of the pcl_greenseg command-line tools: each tool is argument
// parsing and file handling around library calls, and all of it lives here once.

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include <pcl/PCLPointCloud2.h>
#include <pcl/conversions.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "pcl_greenseg/extrinsics.h"
#include "pcl_greenseg/greenseg_pipeline.h"
#include "pcl_greenseg/greenseg_result.h"
#include "pcl_greenseg/ground_plane.h"
#include "pcl_greenseg/labels.h"
#include "pcl_greenseg/normal_predicate_filter.h"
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

/// Writes "<tool>: error: <message>" as one line on stderr, control bytes of the message
/// escaped as \xNN; returns the exit status 1.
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

/// A whole-number option from `min` to `max`; `out` keeps its value when the option is absent.
bool parseCount(const Arguments& arguments, const std::string& name, int min, int max, int& out,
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

// ---- batches that lose nothing (issue 7) -------------------------------------------------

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

// ---- shared by the stage tools (pcl_greenseg_<stage>) ----------------------------------

/// A tool's command line, for parseCommandLine.
struct ToolSpec {
  std::string name;
  std::string synopsis;  ///< after the tool's name, e.g. "input.pcd output.pcd [options]"
  std::string description;
  std::vector<OptionSpec> options;
  std::size_t files = 2;  ///< how many positional file names the tool takes
};

/// -h (or no argument at all) prints the help and gives the exit status (0, or 1 without
/// arguments); a bad option or a wrong number of file names gives a one-line error and 1.
/// Returns std::nullopt, with the file names in `files`, when the tool should run.
std::optional<int> parseCommandLine(const ToolSpec& spec, int argc, char** argv,
                                    std::vector<std::string>& files);

/// A tool's main(): PCL's console silenced (errors are one line each), `run`, and any
/// exception turned into one error line.
int runTool(const std::string& tool, int argc, char** argv, int (*run)(int, char**));

/// -config plus the `-<key>` options of the named GreenSegParameters fields only, with their
/// defaults: each stage tool takes the parameters of its stage. parseParameterOptions reads
/// them.
std::vector<OptionSpec> stageParameterOptions(const std::vector<std::string>& keys);

/// Sets where the camera of `frame` is: the extrinsics of Eq. 1 when given, else the
/// VIEWPOINT of a cloud already in base_link (as this project's tools write it).
void setFramePose(GreenSegPipeline& pipeline, const Frame& frame,
                  const std::optional<Extrinsics>& extrinsics);

/// pcl::fromPCLPointCloud2 without its empty-cloud undefined behaviour (PCL 1.13 binds a
/// reference to &cloud[0] of the empty output; UBSan stops there).
template <typename PointT>
void fromBlob(const pcl::PCLPointCloud2& blob, pcl::PointCloud<PointT>& cloud) {
  if (static_cast<std::uint64_t>(blob.width) * blob.height == 0) {
    cloud.clear();
    return;
  }
  pcl::fromPCLPointCloud2(blob, cloud);
}

/// Reads an intermediate PointGreenSeg cloud (what the stage tools write) into the per-point
/// part of a GreenSegResult: x y z and label in `cloud` (PointXYZL, the pipeline's own point
/// type), normal_x/y/z and kappa in `normals` (kappa as pcl::Normal::curvature), `rho` and
/// `neighbours`, organization and VIEWPOINT kept. toGreenSegCloud() writes it back field for
/// field. x y z label and the fields named in `required` must exist; every PointGreenSeg
/// field present must have its type; absent optional fields read NaN (neighbours 0). Labels
/// must be in the greenseg scheme (0..4). Prints "Loading ..." like loadFrame.
bool loadStageCloud(const std::string& path, const std::vector<std::string>& required,
                    GreenSegResult& stage, std::string& error, bool verbose = true);

/// Indices, in cloud order, of the points with finite x y z and the given label.
pcl::IndicesPtr finitePointsWithLabel(const pcl::PointCloud<pcl::PointXYZL>& cloud, Label label);
/// P_valid of an intermediate: the points with finite x y z and a label other than 0.
pcl::IndicesPtr labelledPoints(const pcl::PointCloud<pcl::PointXYZL>& cloud);

/// `-plane a,b,c,d`: the ground plane n^T p + d = 0 (Eq. 3).
OptionSpec planeOption(const std::string& default_text);
/// The plane of -plane when given (a unit normal, within 1e-6, is taken exactly as given,
/// else it is normalised; oriented up), else Eq. 7 on `ground` with fitPlaneLeastSquares
/// (std::nullopt when they have no unique plane). False with `error` on a malformed -plane.
bool resolvePlane(const Arguments& arguments, const pcl::PointCloud<pcl::PointXYZL>& cloud,
                  const pcl::Indices& ground, std::optional<GroundPlane>& plane,
                  std::string& error);
/// "a,b,c,d" with every float exactly (9 significant digits): reads back through -plane.
std::string formatPlane(const GroundPlane& plane);

/// -negative and -keep_organized, documented with pcl::FilterIndices' semantics.
/// filterModesHelp() is the paragraph of the verification tools' -h that explains them.
std::vector<OptionSpec> filterOutputOptions(bool with_negative);
std::string filterModesHelp();

/// What pcl::FilterIndices::filter(PointCloud&) with setIndices writes, with every field of
/// the cloud carried: the `kept` points only (unorganized); or, with `keep_organized`,
/// every point in its slot, the `removed` ones with NaN x y z and all else left alone
/// (points that were not indexed keep their slot unchanged).
pcl::PointCloud<PointGreenSeg> filterOutput(const pcl::PointCloud<PointGreenSeg>& cloud,
                                            const pcl::Indices& kept, const pcl::Indices& removed,
                                            bool keep_organized);

/// How many of `indices` have a local surface (finite normal and kappa).
std::size_t countWithSurface(const GreenSegResult& stage, const pcl::Indices& indices);
/// "; none of them has a local surface: run pcl_greenseg_local_surface first" when `tested`
/// points had no surface at all, else "".
std::string missingSurfaceHint(std::size_t tested, std::size_t with_surface);

/// The indices of `all` that are not in `subset`, both ascending: what a selection removed.
pcl::Indices complementOf(const pcl::Indices& all, const pcl::Indices& subset);

/// Whether a stage needs the ground plane: not at all, when there is one (local_surface: rho
/// is NaN without it), or always when it has label-1 points to test.
enum class PlaneUse { kNone, kOptional, kRequired };

/// What a stage tool starts from: its file names, parameters, input cloud, the label-1
/// points with finite x y z, and the plane (-plane, else Eq. 7 on those points).
struct StageInput {
  std::vector<std::string> files;
  Arguments arguments{0, nullptr};
  GreenSegParameters parameters;
  GreenSegResult stage;
  pcl::IndicesPtr ground = pcl::make_shared<pcl::Indices>();
  std::optional<GroundPlane> plane;
};

/// parseCommandLine, parseParameterOptions, loadStageCloud(files[0], required), the ground
/// indices and the plane as `plane_use` asks. Returns the exit status when the tool must
/// stop (help printed, or an error line written), else std::nullopt.
std::optional<int> readStageInput(const ToolSpec& spec, int argc, char** argv,
                                  const std::vector<std::string>& required, PlaneUse plane_use,
                                  StageInput& input);

/// The whole of a verification filter's tool (pcl_greenseg_normal_consistency, _curvature):
/// readStageInput (normals and kappa needed), `setup` sets the filter's thresholds (and
/// plane), the filter runs on the label-1 points honouring -negative, and filterOutput
/// (-keep_organized) goes to output.pcd. Returns the exit status.
int runFilterTool(const ToolSpec& spec, int argc, char** argv, PlaneUse plane_use,
                  NormalPredicateFilter<pcl::PointXYZL>& filter,
                  const std::function<void(const StageInput&)>& setup);

}  // namespace pcl_greenseg::tools
