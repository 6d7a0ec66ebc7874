// pcl_greenseg_local_surface: the local surface of every base ground point (Eqs. 10-13, 15)
// on a pcl_greenseg_ground_plane output.

#include <iostream>
#include <limits>

#include "pcl_greenseg/features/local_surface_estimation.h"
#include "pcl_greenseg/filters/normal_consistency_filter.h"
#include "tool_common.h"

namespace gs = pcl_greenseg;
namespace tools = pcl_greenseg::tools;

namespace {

constexpr const char* kTool = "pcl_greenseg_local_surface";

tools::ToolSpec spec() {
  std::vector<tools::OptionSpec> options = {
      {"-h", "", "print this help", ""},
      tools::planeOption("Eq. 7 on the label-1 points"),
      tools::outputFormatOption(),
  };
  options = tools::join(options, tools::stageParameterOptions({"r_neighbors", "n_neighbors"}));
  return {kTool, "input.pcd output.pcd [options]",
          "Stage 2 of GreenSeg, on a pcl_greenseg_ground_plane output: for every base ground\n"
          "point (label 1, finite) the covariance of its neighbours within r among P_valid\n"
          "(label != 0, finite) gives the normal m_i (normal_x/y/z), kappa_i, |N_i|\n"
          "(neighbours) and rho_i = |m_i . n| (Eqs. 10-13, 15); fewer than n_neighbors\n"
          "neighbours leave NaN. Labels are unchanged. A cloud without label-1 points is\n"
          "written unchanged. Next: pcl_greenseg_normal_consistency.",
          options, 2};
}

int run(int argc, char** argv) {
  tools::StageInput input;
  if (const auto status =
          tools::readStageInput(spec(), argc, argv, {}, tools::PlaneUse::kOptional, input))
    return *status;
  auto& stage = input.stage;
  const std::string name = tools::baseName(input.files[0]);
  std::string error;
  if (input.ground->empty()) {
    if (!tools::saveCloud(input.files[1], stage.toGreenSegCloud(), error, input.encoding))
      return tools::fail(kTool, error);
    std::cout << name << ": no label-1 points (no plane, no base ground): wrote the cloud unchanged"
              << std::endl;
    return 0;
  }

  // As the pipeline: the surface fields belong to the base ground only.
  gs::LocalSurfaceEstimation<pcl::PointXYZL> surface;
  surface.setInputCloud(stage.cloud);
  surface.setIndices(input.ground);
  surface.setSurfaceIndices(tools::labelledPoints(*stage.cloud));
  surface.setRadiusSearch(input.parameters.r_neighbors);
  surface.setMinNeighbours(input.parameters.n_neighbors);
  surface.computeAligned(*stage.normals, &stage.neighbours);
  stage.rho.assign(stage.rho.size(), std::numeric_limits<float>::quiet_NaN());
  if (input.plane) {
    for (const auto i : *input.ground)
      stage.rho[i] = gs::normalConsistency((*stage.normals)[i], input.plane->normal);  // Eq. 13
  }
  if (!tools::saveCloud(input.files[1], stage.toGreenSegCloud(), error, input.encoding))
    return tools::fail(kTool, error);
  std::cout << name << ": " << input.ground->size() << " base ground points, "
            << tools::countWithSurface(stage, *input.ground)
            << " with a local surface (|N_i| >= " << input.parameters.n_neighbors << ")";
  if (input.plane) {
    std::cout << "; plane: -plane " << tools::formatPlane(*input.plane) << std::endl;
  } else {
    std::cout << "; no unique plane through the label-1 points: rho not computed" << std::endl;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return tools::runTool(kTool, argc, argv, run); }
