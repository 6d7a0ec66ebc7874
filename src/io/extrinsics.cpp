#include "pcl_greenseg/io/extrinsics.h"

#include <cmath>
#include <exception>
#include <sstream>

#include "pcl_greenseg/io/parameters_io.h"
#include "pcl_greenseg/io/pcd_io.h"

namespace pcl_greenseg {

namespace {

constexpr std::size_t kMatrixNumbers = 12;
constexpr double kDegreesToRadians = 3.14159265358979323846 / 180.0;

/// Row-major [R|t], as every file format of this module writes it.
bool fromRowMajor(const std::vector<double>& values, Extrinsics& out, std::string& error) {
  Eigen::Matrix3d rotation;
  Eigen::Vector3d translation;
  for (int row = 0; row < 3; ++row) {
    for (int column = 0; column < 3; ++column) rotation(row, column) = values[row * 4 + column];
    translation(row) = values[row * 4 + 3];
  }
  error = validateRotation(rotation);
  if (!error.empty()) return false;
  out.setIdentity();
  out.linear() = rotation;
  out.translation() = translation;
  return true;
}

bool parseNumberList(const std::string& text, std::size_t count, const char* what,
                     std::vector<double>& values, std::string& error) {
  std::vector<std::string> items;
  std::istringstream stream(text);
  for (std::string item; std::getline(stream, item, ',');) items.push_back(item);
  if (!text.empty() && text.back() == ',') items.emplace_back();
  if (items.size() != count) {
    error = "expected " + std::to_string(count) + " comma-separated numbers (" + what + "), got " +
            std::to_string(items.size());
    return false;
  }
  values.resize(count);
  for (std::size_t i = 0; i < count; ++i) {
    const std::size_t first = items[i].find_first_not_of(" \t");
    const std::size_t last = items[i].find_last_not_of(" \t");
    const std::string trimmed =
        first == std::string::npos ? std::string() : items[i].substr(first, last - first + 1);
    if (!parseNumber(trimmed, values[i])) {
      error = "item " + std::to_string(i + 1) + " ('" + trimmed + "') is not a finite number";
      return false;
    }
  }
  return true;
}

}  // namespace

std::string validateRotation(const Eigen::Matrix3d& rotation, double tolerance) {
  if (!rotation.allFinite()) return "the rotation has non-finite elements";
  const double deviation =
      (rotation.transpose() * rotation - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  std::ostringstream message;
  if (!(deviation <= tolerance)) {
    message << "the rotation is not orthonormal: max |R^T R - I| = " << deviation << " > "
            << tolerance;
  } else if (rotation.determinant() < 0.0) {
    // Orthonormal with det -1: a mirror, typically a sign error in one axis.
    message << "the rotation has determinant " << rotation.determinant()
            << " (a reflection, not a rotation)";
  }
  return message.str();
}

bool parseTransform(const std::string& text, Extrinsics& out, std::string& error) {
  std::vector<double> values;
  return parseNumberList(text, kMatrixNumbers, "row-major [R|t]", values, error) &&
         fromRowMajor(values, out, error);
}

bool parseXyzRpy(const std::string& text, Extrinsics& out, std::string& error) {
  std::vector<double> v;
  if (!parseNumberList(text, 6, "x,y,z,roll,pitch,yaw", v, error)) return false;
  out = fromXyzRpy(v[0], v[1], v[2], v[3], v[4], v[5]);
  return true;
}

Extrinsics fromXyzRpy(double x, double y, double z, double roll_deg, double pitch_deg,
                      double yaw_deg) {
  // Optical (x right, y down, z forward) to camera body (x forward, y left, z up).
  Eigen::Matrix3d optical_to_body;
  optical_to_body << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  Extrinsics out = Extrinsics::Identity();
  out.linear() = (Eigen::AngleAxisd(yaw_deg * kDegreesToRadians, Eigen::Vector3d::UnitZ()) *
                  Eigen::AngleAxisd(pitch_deg * kDegreesToRadians, Eigen::Vector3d::UnitY()) *
                  Eigen::AngleAxisd(roll_deg * kDegreesToRadians, Eigen::Vector3d::UnitX()))
                     .toRotationMatrix() *
                 optical_to_body;
  out.translation() = Eigen::Vector3d(x, y, z);
  return out;
}

bool loadExtrinsicsFile(const std::string& path, Extrinsics& out, std::string& error) {
  try {
    std::string text;
    if (!readTextFile(path, text, error)) return false;
    std::vector<YamlEntry> entries;
    if (!parseFlatYaml(text, entries, error)) {
      error = path + ": " + error;
      return false;
    }
    const char* const pose_keys[6] = {"x", "y", "z", "roll", "pitch", "yaw"};
    const YamlEntry* matrix = nullptr;
    const YamlEntry* pose[6] = {};
    bool any_pose = false;
    for (const YamlEntry& entry : entries) {
      bool known = entry.key == "matrix";
      if (known) matrix = &entry;
      for (int i = 0; i < 6; ++i) {
        if (entry.key == pose_keys[i]) {
          pose[i] = &entry;
          known = any_pose = true;
        }
      }
      if (!known) {
        error = path + ": unknown key " + entry.where() +
                " (expected 'matrix' or x, y, z, roll, pitch, yaw)";
        return false;
      }
    }
    if (matrix != nullptr && any_pose) {
      error = path + ": give either 'matrix' or x, y, z, roll, pitch, yaw, not both";
      return false;
    }
    std::vector<double> values;
    if (matrix != nullptr) {
      if (!yamlNumbers(*matrix, kMatrixNumbers, values, error) ||
          !fromRowMajor(values, out, error)) {
        error = path + ": " + error;
        return false;
      }
      return true;
    }
    if (!any_pose) {
      error = path + ": no extrinsics (expected 'matrix' or x, y, z, roll, pitch, yaw)";
      return false;
    }
    double v[6];
    for (int i = 0; i < 6; ++i) {
      if (pose[i] == nullptr) {
        error = path + ": missing '" + pose_keys[i] + "' (x, y, z, roll, pitch, yaw go together)";
        return false;
      }
      if (!yamlNumbers(*pose[i], 0, values, error)) {
        error = path + ": " + error;
        return false;
      }
      v[i] = values.front();
    }
    out = fromXyzRpy(v[0], v[1], v[2], v[3], v[4], v[5]);
    return true;
  } catch (const std::exception& e) {
    error = path + ": cannot read extrinsics: " + e.what();
    return false;
  }
}

bool saveExtrinsicsFile(const std::string& path, const Extrinsics& extrinsics, std::string& error) {
  // Refuse now rather than write a file that loadExtrinsicsFile would reject.
  const std::string invalid = validateRotation(extrinsics.linear());
  if (!invalid.empty() || !extrinsics.translation().allFinite()) {
    error = path + ": " + (invalid.empty() ? "the translation is not finite" : invalid);
    return false;
  }
  std::string text =
      "# camera optical frame -> base_link: p_base = R p_cam + t, row-major [R|t]\nmatrix: [";
  for (int row = 0; row < 3; ++row) {
    for (int column = 0; column < 4; ++column) {
      text += formatNumber(extrinsics.matrix()(row, column));
      text += column < 3 ? ", " : row < 2 ? ",\n         " : "]\n";
    }
  }
  return writeTextFileAtomic(path, text, error);
}

bool loadExtrinsicsTable(const std::string& path, std::map<std::string, Extrinsics>& out,
                         std::string& error) {
  try {
    std::string text;
    if (!readTextFile(path, text, error)) return false;
    std::map<std::string, Extrinsics> table;
    std::map<std::string, int> first_line;
    std::istringstream lines(text);
    int number = 0;
    for (std::string line; std::getline(lines, line);) {
      ++number;
      const std::string where = path + ": line " + std::to_string(number) + ": ";
      std::istringstream words(line.substr(0, line.find('#')));
      std::vector<std::string> fields;
      for (std::string word; words >> word;) fields.push_back(word);
      if (fields.empty()) continue;
      if (fields.size() != 1 + kMatrixNumbers) {
        error = where + "expected a name and 12 numbers (r00 r01 r02 tx ... tz), got " +
                std::to_string(fields.size()) + " fields";
        return false;
      }
      std::vector<double> values(kMatrixNumbers);
      for (std::size_t i = 0; i < kMatrixNumbers; ++i) {
        if (!parseNumber(fields[i + 1], values[i])) {
          error = where + "value " + std::to_string(i + 1) + " ('" + fields[i + 1] +
                  "') is not a finite number";
          return false;
        }
      }
      const auto inserted = first_line.emplace(fields.front(), number);
      if (!inserted.second) {
        error = where + "'" + fields.front() + "' repeated (first on line " +
                std::to_string(inserted.first->second) + ")";
        return false;
      }
      Extrinsics extrinsics;
      if (!fromRowMajor(values, extrinsics, error)) {
        error = where + fields.front() + ": " + error;
        return false;
      }
      table.emplace(fields.front(), extrinsics);
    }
    if (table.empty()) {
      error = path + ": the table has no entries";
      return false;
    }
    out = std::move(table);
    return true;
  } catch (const std::exception& e) {
    error = path + ": cannot read the extrinsics table: " + e.what();
    return false;
  }
}

}  // namespace pcl_greenseg
