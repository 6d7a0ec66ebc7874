// pcl_greenseg_curvature: Eq. 16 on a pcl_greenseg_normal_consistency output.

#include "pcl_greenseg/filters/curvature_filter.h"
#include "tool_common.h"

namespace gs = pcl_greenseg;
namespace tools = pcl_greenseg::tools;

namespace {

constexpr const char* kTool = "pcl_greenseg_curvature";

tools::ToolSpec spec() {
  std::vector<tools::OptionSpec> options = {{"-h", "", "print this help", ""}};
  options = tools::join(options, tools::filterOutputOptions(true));
  options = tools::join(options, tools::stageParameterOptions({"kappa_max"}));
  return {kTool, "input.pcd output.pcd [options]",
          "Stage 4 of GreenSeg (Eq. 16): keeps the points with kappa <= kappa_max.\n" +
              tools::filterModesHelp() +
              "\nNext: pcl_greenseg_region_growing (use -keep_organized to chain the stages).",
          options, 2};
}

int run(int argc, char** argv) {
  gs::CurvatureFilter<pcl::PointXYZL> filter;
  return tools::runFilterTool(spec(), argc, argv, tools::PlaneUse::kNone, filter,
                              [&filter](const tools::StageInput& input) {
                                filter.setKappaMax(static_cast<float>(input.parameters.kappa_max));
                              });
}

}  // namespace

int main(int argc, char** argv) { return tools::runTool(kTool, argc, argv, run); }
