#pragma once

// What the stage tools (pcl_greenseg_ground_plane ... pcl_greenseg_fuse) share: their
// intermediate PointGreenSeg clouds, the ground plane option, FilterIndices-style outputs.

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "pcl_greenseg/common/labels.h"
#include "pcl_greenseg/common/parameters.h"
#include "pcl_greenseg/common/point_types.h"
#include "pcl_greenseg/filters/normal_predicate_filter.h"
#include "pcl_greenseg/segmentation/greenseg_result.h"
#include "pcl_greenseg/segmentation/ground_plane.h"
#include "tool_arguments.h"
#include "tool_inputs.h"

namespace pcl_greenseg::tools {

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

/// -negative, -keep_organized (documented with pcl::FilterIndices' semantics) and
/// -output_format.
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
  PCDEncoding encoding = PCDEncoding::kBinaryCompressed;  ///< -output_format
};

/// parseCommandLine, parseParameterOptions, -output_format (when the tool takes it),
/// loadStageCloud(files[0], required), the ground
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
