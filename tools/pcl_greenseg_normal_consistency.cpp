// pcl_greenseg_normal_consistency: Eq. 14 on a pcl_greenseg_local_surface output.

#include "pcl_greenseg/filters/normal_consistency_filter.h"
#include "tool_common.h"

namespace gs = pcl_greenseg;
namespace tools = pcl_greenseg::tools;

namespace {

constexpr const char* kTool = "pcl_greenseg_normal_consistency";

tools::ToolSpec spec() {
  std::vector<tools::OptionSpec> options = {
      {"-h", "", "print this help", ""},
      tools::planeOption("Eq. 7 on the label-1 points"),
  };
  options = tools::join(options, tools::filterOutputOptions(true));
  options = tools::join(options, tools::stageParameterOptions({"rho_min", "raised_rho_min",
                                                               "raised_height", "raised_kappa"}));
  return {kTool, "input.pcd output.pcd [options]",
          "Stage 3 of GreenSeg (Eq. 14): keeps the points whose normal (normal_x/y/z) has\n"
          "rho = |m . n| >= rho_min (and, with -raised_rho_min > 0, the field profile's\n"
          "rule for what lies on the floor: a point raised_height above the plane with kappa\n"
          "above raised_kappa needs rho >= raised_rho_min).\n" +
              tools::filterModesHelp() +
              "\nNext: pcl_greenseg_curvature (use -keep_organized to chain the stages).",
          options, 2};
}

int run(int argc, char** argv) {
  gs::NormalConsistencyFilter<pcl::PointXYZL> filter;
  return tools::runFilterTool(spec(), argc, argv, tools::PlaneUse::kRequired, filter,
                              [&filter](const tools::StageInput& input) {
                                filter.setGroundPlane(input.plane.value_or(gs::GroundPlane()));
                                filter.setRhoMin(static_cast<float>(input.parameters.rho_min));
                                filter.setRaisedRule(gs::RaisedRule::of(input.parameters));
                              });
}

}  // namespace

int main(int argc, char** argv) { return tools::runTool(kTool, argc, argv, run); }
