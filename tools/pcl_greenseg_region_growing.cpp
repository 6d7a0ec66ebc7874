// pcl_greenseg_region_growing: seeded region growing (Eqs. 17-19) on a pcl_greenseg_curvature
// output.

#include <iostream>

#include "pcl_greenseg/segmentation/seeded_region_growing.h"
#include "tool_common.h"

namespace gs = pcl_greenseg;
namespace tools = pcl_greenseg::tools;

namespace {

constexpr const char* kTool = "pcl_greenseg_region_growing";

tools::ToolSpec spec() {
  std::vector<tools::OptionSpec> options = {
      {"-h", "", "print this help", ""},
      tools::planeOption("Eq. 7 on the label-1 points; pass ground_plane's to match pcl_greenseg"),
  };
  options = tools::join(options, tools::filterOutputOptions(false));
  options = tools::join(options,
                        tools::stageParameterOptions({"max_surface_height", "rho_min", "r_growing",
                                                      "seed_rule", "seed_band", "max_step"}));
  return {kTool, "input.pcd output.pcd [options]",
          "Stage 5 of GreenSeg (Eqs. 17-19): grows the verified ground from a seed near the\n"
          "robot over the candidates (label 1, finite x y z) within max_surface_height of the\n"
          "plane with rho >= rho_min, neighbours within r_growing. Output: the region's points\n"
          "with all their fields; with -keep_organized every slot, candidates outside the\n"
          "region get NaN x y z, other points (label != 1) stay as they are.\n"
          "Next: pcl_greenseg_fuse (needs this output written with -keep_organized).",
          options, 2};
}

int run(int argc, char** argv) {
  tools::StageInput input;
  if (const auto status =
          tools::readStageInput(spec(), argc, argv, {"normal_x", "normal_y", "normal_z"},
                                tools::PlaneUse::kRequired, input))
    return *status;
  const auto& stage = input.stage;
  gs::SeededRegionGrowing<pcl::PointXYZL> growing;
  growing.setParameters(input.parameters);
  growing.setInputCloud(stage.cloud);
  growing.setIndices(input.ground);
  growing.setInputNormals(stage.normals);
  growing.setGroundPlane(input.plane.value_or(gs::GroundPlane()));
  pcl::PointIndices region;
  growing.segment(region);
  const auto output = tools::filterOutput(stage.toGreenSegCloud(), region.indices,
                                          tools::complementOf(*input.ground, region.indices),
                                          input.arguments.has("-keep_organized"));
  std::string error;
  if (!tools::saveCloud(input.files[1], output, error, input.encoding))
    return tools::fail(kTool, error);

  std::cout << tools::baseName(input.files[0]) << ": region " << region.indices.size() << " of "
            << input.ground->size() << " candidates";
  if (const auto seed = growing.getSeedIndex(); seed >= 0) {
    const auto& p = (*stage.cloud)[static_cast<std::size_t>(seed)];
    std::cout << ", seed " << seed << " at (" << p.x << ", " << p.y << ", " << p.z << ")";
  } else {
    std::cout << ", no seed";
  }
  std::cout << "; wrote " << output.size() << " points"
            << tools::missingSurfaceHint(input.ground->size(),
                                         tools::countWithSurface(stage, *input.ground))
            << std::endl;
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return tools::runTool(kTool, argc, argv, run); }
