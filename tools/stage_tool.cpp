#include "stage_tool.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iterator>
#include <limits>
#include <set>
#include <sstream>

#include <pcl/common/io.h>
#include <pcl/conversions.h>

#include "pcl_greenseg/io/parameters_io.h"
#include "pcl_greenseg/io/pcd_io.h"
#include "tool_outputs.h"

namespace pcl_greenseg::tools {

namespace {

std::string fieldList(const pcl::PCLPointCloud2& blob) {
  std::string names;
  for (const auto& field : blob.fields) names += (names.empty() ? "" : " ") + field.name;
  return names.empty() ? "none" : names;
}

/// Checks the PointGreenSeg fields of `blob` and returns the names of those present.
bool checkStageFields(const std::string& path, const pcl::PCLPointCloud2& blob,
                      const std::vector<std::string>& required, std::set<std::string>& present,
                      std::string& error) {
  const std::vector<pcl::PCLPointField> expected = pcl::getFields<PointGreenSeg>();
  for (const auto& field : blob.fields) {
    const auto spec =
        std::find_if(expected.begin(), expected.end(),
                     [&](const pcl::PCLPointField& e) { return e.name == field.name; });
    if (spec == expected.end()) continue;  // other fields (rgba, ...) are not read
    if (field.datatype != spec->datatype || field.count != 1) {
      error = path + ": field '" + field.name + "' is not a single " +
              (spec->datatype == pcl::PCLPointField::FLOAT32 ? "float32" : "uint32") +
              " as a PointGreenSeg cloud has it";
      return false;
    }
    present.insert(field.name);
  }
  std::vector<std::string> needed = {"x", "y", "z", "label"};
  needed.insert(needed.end(), required.begin(), required.end());
  for (const std::string& name : needed) {
    if (present.count(name) == 0) {
      error = path + ": no field '" + name + "' (fields: " + fieldList(blob) +
              "): not an intermediate of the pcl_greenseg stage tools";
      return false;
    }
  }
  return true;
}

}  // namespace

bool loadStageCloud(const std::string& path, const std::vector<std::string>& required,
                    GreenSegResult& stage, std::string& error, bool verbose) {
  const auto start = std::chrono::steady_clock::now();
  PCDCloud pcd;
  std::set<std::string> present;
  if (!loadPCD(path, pcd, error) || !checkStageFields(path, pcd.blob, required, present, error))
    return false;
  pcl::PointCloud<PointGreenSeg> cloud;
  fromBlob(pcd.blob, cloud);
  constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
  const auto absent = [&](const char* name) { return present.count(name) == 0; };

  stage = GreenSegResult();
  const std::size_t n = cloud.size();
  stage.cloud->resize(n);
  stage.normals->resize(n);
  stage.rho.assign(n, kNaN);
  stage.neighbours.assign(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const PointGreenSeg& in = cloud[i];
    if (in.label >= kNumLabels) {
      error = path + ": point " + std::to_string(i) + " has label " + std::to_string(in.label) +
              ", not one of the greenseg scheme's 0..4 (intermediates use -label_scheme greenseg)";
      return false;
    }
    auto& point = (*stage.cloud)[i];
    point.getVector3fMap() = in.getVector3fMap();
    point.label = in.label;
    auto& normal = (*stage.normals)[i];
    normal.normal_x = absent("normal_x") ? kNaN : in.normal_x;
    normal.normal_y = absent("normal_y") ? kNaN : in.normal_y;
    normal.normal_z = absent("normal_z") ? kNaN : in.normal_z;
    normal.curvature = absent("kappa") ? kNaN : in.kappa;
    if (!absent("rho")) stage.rho[i] = in.rho;
    if (!absent("neighbours")) stage.neighbours[i] = in.neighbours;
  }
  for (auto* part : {&stage.cloud->header, &stage.normals->header}) *part = pcd.blob.header;
  stage.cloud->width = stage.normals->width = cloud.width;
  stage.cloud->height = stage.normals->height = cloud.height;
  stage.cloud->is_dense = cloud.is_dense;
  stage.cloud->sensor_origin_ = pcd.sensor_origin;
  stage.cloud->sensor_orientation_ = pcd.sensor_orientation;
  if (verbose) {
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    std::fprintf(stderr, "Loading %s [done, %.0f ms : %zu points]\n", path.c_str(), ms, n);
  }
  return true;
}

pcl::IndicesPtr finitePointsWithLabel(const pcl::PointCloud<pcl::PointXYZL>& cloud, Label label) {
  auto indices = pcl::make_shared<pcl::Indices>();
  for (std::size_t i = 0; i < cloud.size(); ++i)
    if (cloud[i].label == toValue(label) && cloud[i].getVector3fMap().allFinite())
      indices->push_back(static_cast<pcl::index_t>(i));
  return indices;
}

pcl::IndicesPtr labelledPoints(const pcl::PointCloud<pcl::PointXYZL>& cloud) {
  auto indices = pcl::make_shared<pcl::Indices>();
  for (std::size_t i = 0; i < cloud.size(); ++i)
    if (cloud[i].label != toValue(Label::kUnknown) && cloud[i].getVector3fMap().allFinite())
      indices->push_back(static_cast<pcl::index_t>(i));
  return indices;
}

OptionSpec planeOption(const std::string& default_text) {
  return {"-plane", "a,b,c,d",
          "ground plane a x + b y + c z + d = 0 (Eq. 3), as a stage printed it", default_text};
}

bool resolvePlane(const Arguments& arguments, const pcl::PointCloud<pcl::PointXYZL>& cloud,
                  const pcl::Indices& ground, std::optional<GroundPlane>& plane,
                  std::string& error) {
  plane.reset();
  const auto text = arguments.value("-plane");
  if (!text) {
    GroundPlane fitted;
    if (fitPlaneLeastSquares(cloud, ground, fitted)) plane = fitted;  // Eq. 7
    return true;
  }
  std::vector<float> values;
  std::stringstream stream(*text);
  for (std::string token; std::getline(stream, token, ',');) {
    double value = 0.0;
    if (!parseNumber(token, value) || !std::isfinite(static_cast<float>(value))) {
      values.clear();
      break;
    }
    values.push_back(static_cast<float>(value));
  }
  Eigen::Vector3f normal = Eigen::Vector3f::Zero();
  if (values.size() == 4) normal = Eigen::Vector3f(values[0], values[1], values[2]);
  const float norm = normal.norm();
  if (values.size() != 4 || !(norm > 0.0F) || !std::isfinite(norm) || text->back() == ',') {
    error = "-plane '" + *text + "' is not 4 finite numbers a,b,c,d with (a,b,c) != 0";
    return false;
  }
  GroundPlane given;
  given.normal = normal;
  given.d = values[3];
  // A unit normal as printed by the stage tools is taken bit for bit; others are normalised.
  if (std::abs(norm - 1.0F) > 1e-6F) {
    given.normal /= norm;
    given.d /= norm;
  }
  if (given.normal.z() < 0.0F) {
    given.normal = -given.normal;
    given.d = -given.d;
  }
  plane = given;
  return true;
}

std::string formatPlane(const GroundPlane& plane) {
  char text[128];
  std::snprintf(text, sizeof(text), "%.9g,%.9g,%.9g,%.9g", plane.normal.x(), plane.normal.y(),
                plane.normal.z(), plane.d);
  return text;
}

std::vector<OptionSpec> filterOutputOptions(bool with_negative) {
  std::vector<OptionSpec> options;
  if (with_negative) {
    options.push_back({"-negative", "",
                       "write the tested points that fail instead of those that pass (points "
                       "without a local surface fail both ways)",
                       ""});
  }
  options.push_back({"-keep_organized", "",
                     "write every point in its slot, removed ones with NaN x y z and their other "
                     "fields kept; untested points stay unchanged (else only kept points)",
                     ""});
  options.push_back(outputFormatOption());
  return options;
}

std::string filterModesHelp() {
  return "Like pcl::PassThrough with setIndices, only the label-1 points with finite x y z are\n"
         "tested; points without a local surface (NaN) never pass, nor fail under -negative.\n"
         "Output: the passing points with all their fields; with -keep_organized every slot,\n"
         "tested points that fail get NaN x y z, untested points (label != 1) stay as they are.";
}

pcl::PointCloud<PointGreenSeg> filterOutput(const pcl::PointCloud<PointGreenSeg>& cloud,
                                            const pcl::Indices& kept, const pcl::Indices& removed,
                                            bool keep_organized) {
  pcl::PointCloud<PointGreenSeg> output;
  if (!keep_organized) {
    output.is_dense = true;
    pcl::copyPointCloud(cloud, kept, output);
    return output;
  }
  // As pcl::FilterIndices: only x y z of the removed points are overwritten.
  output = cloud;
  constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
  for (const auto i : removed) output[i].x = output[i].y = output[i].z = kNaN;
  output.is_dense = false;
  return output;
}

std::size_t countWithSurface(const GreenSegResult& stage, const pcl::Indices& indices) {
  std::size_t count = 0;
  for (const auto i : indices) {
    const pcl::Normal& m = (*stage.normals)[static_cast<std::size_t>(i)];
    count += std::isfinite(m.normal_x) && std::isfinite(m.normal_y) && std::isfinite(m.normal_z) &&
                     std::isfinite(m.curvature)
                 ? 1
                 : 0;
  }
  return count;
}

std::string missingSurfaceHint(std::size_t tested, std::size_t with_surface) {
  if (tested == 0 || with_surface > 0) return "";
  return "; none of them has a local surface: run pcl_greenseg_local_surface first";
}

pcl::Indices complementOf(const pcl::Indices& all, const pcl::Indices& subset) {
  pcl::Indices rest;
  std::set_difference(all.begin(), all.end(), subset.begin(), subset.end(),
                      std::back_inserter(rest));
  return rest;
}

std::optional<int> readStageInput(const ToolSpec& spec, int argc, char** argv,
                                  const std::vector<std::string>& required, PlaneUse plane_use,
                                  StageInput& input) {
  if (const auto status = parseCommandLine(spec, argc, argv, input.files)) return status;
  input.arguments = Arguments(argc, argv);
  std::string error;
  if (!parseParameterOptions(input.arguments, input.parameters, error) ||
      !parseOutputFormat(input.arguments, input.encoding, error) ||
      !loadStageCloud(input.files[0], required, input.stage, error))
    return fail(spec.name, error);
  input.ground = finitePointsWithLabel(*input.stage.cloud, Label::kGround);
  if (plane_use == PlaneUse::kNone) return std::nullopt;
  if (!resolvePlane(input.arguments, *input.stage.cloud, *input.ground, input.plane, error))
    return fail(spec.name, error);
  if (plane_use == PlaneUse::kRequired && !input.plane && !input.ground->empty())
    return fail(spec.name, "the label-1 points have no unique plane: give -plane a,b,c,d");
  return std::nullopt;
}

int runFilterTool(const ToolSpec& spec, int argc, char** argv, PlaneUse plane_use,
                  NormalPredicateFilter<pcl::PointXYZL>& filter,
                  const std::function<void(const StageInput&)>& setup) {
  StageInput input;
  if (const auto status = readStageInput(
          spec, argc, argv, {"normal_x", "normal_y", "normal_z", "kappa"}, plane_use, input))
    return *status;
  setup(input);
  const bool negative = input.arguments.has("-negative");
  filter.setInputCloud(input.stage.cloud);
  filter.setIndices(input.ground);
  filter.setInputNormals(input.stage.normals);
  filter.setNegative(negative);
  pcl::Indices kept;
  filter.filter(kept);
  const pcl::Indices removed = complementOf(*input.ground, kept);
  const auto output = filterOutput(input.stage.toGreenSegCloud(), kept, removed,
                                   input.arguments.has("-keep_organized"));
  std::string error;
  if (!saveCloud(input.files[1], output, error, input.encoding)) return fail(spec.name, error);
  if (input.plane) std::cout << "plane: -plane " << formatPlane(*input.plane) << std::endl;
  std::cout << baseName(input.files[0]) << ": " << input.ground->size() << " tested (label 1), "
            << kept.size() << (negative ? " failed" : " passed") << ", " << removed.size()
            << " removed; wrote " << output.size() << " points"
            << missingSurfaceHint(input.ground->size(),
                                  countWithSurface(input.stage, *input.ground))
            << std::endl;
  return 0;
}

}  // namespace pcl_greenseg::tools
