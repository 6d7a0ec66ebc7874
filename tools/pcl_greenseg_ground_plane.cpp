// pcl_greenseg_ground_plane: the base stage alone (Eqs. 1-8) on one PCD file, written as the
// first intermediate of the stage tools.

#include <iostream>

#include "pcl_greenseg/segmentation/greenseg_pipeline.h"
#include "tool_common.h"

namespace gs = pcl_greenseg;
namespace tools = pcl_greenseg::tools;

namespace {

constexpr const char* kTool = "pcl_greenseg_ground_plane";

tools::ToolSpec spec() {
  std::vector<tools::OptionSpec> options = {
      {"-h", "", "print this help", ""},
      {"-json", "", "print the summary as one JSON object on stdout", ""},
      tools::outputFormatOption(),
  };
  options = tools::join(options, tools::extrinsicsOptions());
  options = tools::join(
      options, tools::stageParameterOptions(
                   {"max_surface_height", "max_incline", "robot_height", "max_distance_filtered",
                    "min_distance_filtered", "radial_min_distance", "distance_reference",
                    "plane_method", "height_reference", "ransac_iterations", "ransac_confidence",
                    "ransac_seed", "plane_refinement_iterations", "gpf_iterations",
                    "gpf_lpr_fraction", "gpf_seed_threshold", "plane_max_samples"}));
  return {kTool, "input.pcd output.pcd [options]",
          "Stage 1 of GreenSeg: Eq. 1 transform into base_link, range filters (Eq. 2), the\n"
          "global ground plane (Eqs. 3-5, refined by Eq. 7) and the base labels of Eq. 6:\n"
          "ground (1), obstacle (2), above (3), noise (4), unknown (0, not in P_valid).\n"
          "Writes a PointGreenSeg cloud (x y z rgb label normal_x normal_y normal_z rho kappa\n"
          "neighbours; the surface fields NaN) and prints the plane as -plane a,b,c,d for\n"
          "the later stages. Next: pcl_greenseg_local_surface.",
          options, 2};
}

int run(int argc, char** argv) {
  std::vector<std::string> files;
  if (const auto status = tools::parseCommandLine(spec(), argc, argv, files)) return *status;
  const tools::Arguments arguments(argc, argv);
  gs::GreenSegParameters parameters;
  tools::ExtrinsicsSource source;
  tools::Frame frame;
  std::optional<gs::Extrinsics> extrinsics;
  gs::PCDEncoding encoding = gs::PCDEncoding::kBinaryCompressed;
  std::string error;
  if (!tools::parseParameterOptions(arguments, parameters, error) ||
      !tools::parseOutputFormat(arguments, encoding, error) ||
      !tools::parseExtrinsicsOptions(arguments, source, error) ||
      !tools::loadFrame(files[0], frame, error) || !source.lookup(files[0], extrinsics, error))
    return tools::fail(kTool, error);

  gs::GreenSegPipeline pipeline(parameters, gs::Method::kBase);  // exactly Eqs. 1-8
  tools::setFramePose(pipeline, frame, extrinsics);
  gs::GreenSegResult result;
  pipeline.compute(*frame.cloud, result);
  if (!tools::saveCloud(files[1], result.toGreenSegCloud(), error, encoding))
    return tools::fail(kTool, error);

  if (result.plane_found) {
    // The later stages recompute the plane by Eq. 7 from the label-1 points; say so when
    // that would not give this plane back (the refinement stopped before its fixed point).
    gs::GroundPlane refit;
    const auto ground = tools::finitePointsWithLabel(*result.cloud, gs::Label::kGround);
    if (!gs::fitPlaneLeastSquares(*result.cloud, *ground, refit) ||
        tools::formatPlane(refit) != tools::formatPlane(result.plane))
      std::cerr << kTool << ": warning: plane_refinement_iterations ended before Eq. 7's fixed "
                << "point; give the later stages -plane " << tools::formatPlane(result.plane)
                << std::endl;
  }
  if (arguments.has("-json")) {
    std::cout << result.summaryJson() << std::endl;
    return 0;
  }
  std::cout << tools::baseName(files[0]) << ": " << result.summary() << std::endl;
  if (result.plane_found)
    std::cout << "plane: -plane " << tools::formatPlane(result.plane) << std::endl;
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return tools::runTool(kTool, argc, argv, run); }
