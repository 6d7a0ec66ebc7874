// pcl_greenseg_fuse: the final labels (Eqs. 20-21) from the base labels and the verified
// ground of the region growing stage.

#include <array>
#include <filesystem>
#include <iostream>

#include "pcl_greenseg/segmentation/label_fuser.h"
#include "tool_common.h"

namespace gs = pcl_greenseg;
namespace tools = pcl_greenseg::tools;

namespace {

constexpr const char* kTool = "pcl_greenseg_fuse";

tools::ToolSpec spec() {
  std::vector<tools::OptionSpec> options = {
      {"-h", "", "print this help", ""},
      {"-obstacles", "F.pcd", "also write the obstacle cloud P_obs^RG (Eq. 21)", ""},
      tools::labelSchemeOption(),
      tools::outputFormatOption(),
  };
  options = tools::join(options, tools::stageParameterOptions({"kappa_noise"}));
  return {kTool, "base.pcd region.pcd output.pcd [options]",
          "Stage 6 of GreenSeg (Eqs. 20-21). base.pcd: a pcl_greenseg_local_surface output\n"
          "(base labels, normals, kappa); region.pcd: a pcl_greenseg_region_growing output\n"
          "written with -keep_organized (same points; its finite label-1 points are the\n"
          "verified ground). Base ground outside the region becomes noise (no local surface\n"
          "or kappa > kappa_noise) or obstacle; other labels stay. Writes the fused cloud with\n"
          "rho, kappa and normals, as pcl_greenseg writes it.",
          options, 3};
}

/// The verified ground: finite label-1 points of region.pcd, which must be base.pcd's points.
bool verifiedGround(const gs::GreenSegResult& base, const gs::GreenSegResult& region,
                    const std::string& region_path, pcl::PointIndices& verified,
                    std::string& error) {
  if (region.cloud->size() != base.cloud->size()) {
    error = region_path + ": " + std::to_string(region.cloud->size()) + " points, base has " +
            std::to_string(base.cloud->size()) +
            " (write the region_growing output with -keep_organized)";
    return false;
  }
  verified.indices = *tools::finitePointsWithLabel(*region.cloud, gs::Label::kGround);
  for (const auto i : verified.indices) {
    const auto k = static_cast<std::size_t>(i);
    if ((*region.cloud)[k].getVector3fMap() != (*base.cloud)[k].getVector3fMap()) {
      error = region_path + ": point " + std::to_string(i) +
              " differs from the base cloud's: not grown from it";
      return false;
    }
  }
  return true;
}

int run(int argc, char** argv) {
  std::vector<std::string> files;
  if (const auto status = tools::parseCommandLine(spec(), argc, argv, files)) return *status;
  const tools::Arguments arguments(argc, argv);
  gs::GreenSegParameters parameters;
  gs::LabelScheme scheme = gs::LabelScheme::kGreenSeg;
  gs::PCDEncoding encoding = gs::PCDEncoding::kBinaryCompressed;
  gs::GreenSegResult base, region;
  pcl::PointIndices verified;
  std::string error;
  if (!tools::parseParameterOptions(arguments, parameters, error) ||
      !tools::parseLabelScheme(arguments, scheme, error) ||
      !tools::parseOutputFormat(arguments, encoding, error) ||
      !tools::loadStageCloud(files[0], {"normal_x", "normal_y", "normal_z", "kappa"}, base,
                             error) ||
      !tools::loadStageCloud(files[1], {}, region, error) ||
      !verifiedGround(base, region, files[1], verified, error))
    return tools::fail(kTool, error);

  gs::LabelFuser<pcl::PointXYZL> fuser;
  fuser.setParameters(parameters);
  fuser.setInputCloud(base.cloud);
  fuser.setIndices(tools::labelledPoints(*base.cloud));  // P_valid
  fuser.setVerifiedGround(verified);
  fuser.setInputNormals(base.normals);
  fuser.filter(*base.cloud);
  base.obstacle_indices = fuser.getObstacleIndices();

  if (!tools::saveCloud(files[2], base.toGreenSegCloud(scheme), error, encoding))
    return tools::fail(kTool, error);
  if (const auto obstacles = arguments.value("-obstacles")) {
    auto obstacle_cloud = base.obstacleCloud();
    for (auto& point : obstacle_cloud)
      point.label = gs::encodeLabel(gs::labelFromValue(point.label), scheme);
    if (!tools::saveCloud(*obstacles, obstacle_cloud, error, encoding)) {
      std::filesystem::remove(files[2]);  // no half of the output left behind
      return tools::fail(kTool, error);
    }
  }
  std::cout << tools::baseName(files[2]) << ": " << base.cloud->size() << " points, "
            << verified.indices.size() << " verified ground:";
  std::array<std::size_t, gs::kNumLabels> counts{};
  for (const auto& point : *base.cloud) ++counts[point.label];
  for (const gs::Label label : {gs::Label::kGround, gs::Label::kObstacle, gs::Label::kAbove,
                                gs::Label::kNoise, gs::Label::kUnknown})
    std::cout << ' ' << gs::toString(label) << ' ' << counts[gs::toValue(label)];
  std::cout << " | obstacles " << base.obstacle_indices.size() << std::endl;
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return tools::runTool(kTool, argc, argv, run); }
