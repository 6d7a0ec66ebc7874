#include "pcl_greenseg/io/intrinsics_io.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <exception>
#include <map>
#include <set>
#include <sstream>
#include <vector>

#include "pcl_greenseg/io/parameters_io.h"
#include "pcl_greenseg/io/pcd_io.h"
#include "yaml_document.h"

namespace pcl_greenseg {

namespace {

constexpr double kMaxDimension = 65535.0;  // as CameraIntrinsics::validate()

/// What an intrinsics file yields before the image size is settled.
struct Parsed {
  CameraIntrinsics intrinsics;
  bool has_size = false;
};

// ---- YAML / JSON (forms a and b) ----------------------------------------------------

/// A key of a mapping with its node, so that every message can name the key and its line.
struct Entry {
  std::string key;
  YAML::Node value;
  int line = 0;

  std::string where() const {
    return "'" + printable(key) + "' (line " + std::to_string(line) + ")";
  }
};

/// The mapping's entries by key. Repeated keys (yaml-cpp keeps the first silently) and keys
/// outside `allowed` are errors: a misspelt key must not be a silently ignored one.
bool mappingEntries(const YAML::Node& map, const std::set<std::string>& allowed,
                    const std::string& context, std::map<std::string, Entry>& entries,
                    std::string& error) {
  for (const auto& item : map) {
    Entry entry;
    entry.line = item.first.Mark().line + 1;
    if (!item.first.IsScalar()) {
      error = "line " + std::to_string(entry.line) + ": keys must be plain names";
      return false;
    }
    entry.key = item.first.Scalar();
    entry.value = item.second;
    if (allowed.count(entry.key) == 0) {
      std::string list;
      for (const std::string& key : allowed) list += (list.empty() ? "" : ", ") + key;
      error = "unknown key " + entry.where() + context + " (expected " + list + ")";
      return false;
    }
    const auto inserted = entries.emplace(entry.key, entry);
    if (!inserted.second) {
      error = entry.where() + ": repeated (first on line " +
              std::to_string(inserted.first->second.line) + ")";
      return false;
    }
  }
  return true;
}

const Entry* find(const std::map<std::string, Entry>& entries, const std::string& key) {
  const auto it = entries.find(key);
  return it == entries.end() ? nullptr : &it->second;
}

std::string describe(const YAML::Node& node) {
  if (node.IsNull()) return "nothing";
  if (node.IsSequence()) return "a list";
  if (node.IsMap()) return "a mapping";
  if (node.Tag() != "?") return "the string '" + printable(node.Scalar()) + "'";
  return "'" + printable(node.Scalar()) + "'";
}

/// A plain (unquoted) scalar that parseNumber accepts: "390.431" and 390.431 in JSON alike,
/// never the string "390.431" nor yaml-cpp's lenient conversions.
bool numberOf(const YAML::Node& node, double& out) {
  return node.IsScalar() && node.Tag() == "?" && parseNumber(node.Scalar(), out);
}

bool readNumber(const Entry& entry, double& out, std::string& error) {
  if (numberOf(entry.value, out)) return true;
  error = entry.where() + ": expected a number, got " + describe(entry.value);
  return false;
}

bool readPositive(const Entry& entry, double& out, std::string& error) {
  if (!readNumber(entry, out, error)) return false;
  if (out > 0.0) return true;
  error = entry.where() + ": expected a positive number, got '" + formatNumber(out) + "'";
  return false;
}

bool readDimension(const Entry& entry, std::uint32_t& out, std::string& error) {
  double value = 0.0;
  if (!numberOf(entry.value, value) || value != std::floor(value) || value < 1.0 ||
      value > kMaxDimension) {
    error = entry.where() + ": expected an integer in [1, 65535], got " + describe(entry.value);
    return false;
  }
  out = static_cast<std::uint32_t>(value);
  return true;
}

bool readString(const Entry& entry, std::string& out, std::string& error) {
  if (entry.value.IsNull()) {
    out.clear();  // "distortion_model:" with nothing, as some writers leave it
    return true;
  }
  if (entry.value.IsScalar()) {
    out = entry.value.Scalar();
    return true;
  }
  error = entry.where() + ": expected a name, got " + describe(entry.value);
  return false;
}

/// A list of numbers; `count` of them unless `count` is 0.
bool readNumbers(const Entry& entry, std::size_t count, std::vector<double>& out,
                 std::string& error) {
  const YAML::Node& node = entry.value;
  if (!node.IsSequence()) {
    error = entry.where() + ": expected a list of numbers, got " + describe(node);
    return false;
  }
  if (count != 0 && node.size() != count) {
    error = entry.where() + ": expected " + std::to_string(count) + " numbers, got " +
            std::to_string(node.size());
    return false;
  }
  out.resize(node.size());
  for (std::size_t i = 0; i < node.size(); ++i) {
    if (!numberOf(node[i], out[i])) {
      error = entry.where() + ": item " + std::to_string(i + 1) + " is not a number, got " +
              describe(node[i]);
      return false;
    }
  }
  return true;
}

bool readModel(const Entry& entry, DistortionModel& model, std::string& error) {
  std::string name;
  if (!readString(entry, name, error)) return false;
  if (fromString(name, model)) return true;
  error = entry.where() + ": unsupported distortion model '" + printable(name) +
          "' (expected none, plumb_bob, brown_conrady, inverse_brown_conrady or "
          "modified_brown_conrady)";
  return false;
}

/// A {rows, cols, data} matrix of camera_info; rows x cols must be `rows` x `cols` when given.
bool readMatrix(const Entry& entry, std::size_t rows, std::size_t cols, std::vector<double>& data,
                std::string& error) {
  if (!entry.value.IsMap()) {
    error = entry.where() + ": expected a mapping {rows, cols, data}, got " + describe(entry.value);
    return false;
  }
  std::map<std::string, Entry> fields;
  if (!mappingEntries(entry.value, {"rows", "cols", "data"}, " in " + entry.where(), fields, error))
    return false;
  const Entry* data_entry = find(fields, "data");
  if (data_entry == nullptr) {
    error = entry.where() + ": missing key 'data'";
    return false;
  }
  for (const auto& [key, expected] : {std::pair<const char*, std::size_t>{"rows", rows},
                                      std::pair<const char*, std::size_t>{"cols", cols}}) {
    const Entry* field = find(fields, key);
    double value = 0.0;
    if (field != nullptr && (!numberOf(field->value, value) || value != expected)) {
      error = field->where() + ": expected " + std::to_string(expected) + ", got " +
              describe(field->value);
      return false;
    }
  }
  return readNumbers(*data_entry, rows * cols, data, error);
}

bool requireKey(const std::map<std::string, Entry>& entries, const std::string& key,
                const Entry*& out, std::string& error) {
  out = find(entries, key);
  if (out != nullptr) return true;
  error = "missing key '" + key + "'";
  return false;
}

/// Coefficients with model none contradict each other; which one is meant is unknowable.
bool contradictory(const CameraIntrinsics& k) {
  if (k.model != DistortionModel::kNone) return false;
  for (double c : k.coeffs) {
    if (c != 0.0) return true;
  }
  return false;
}

const char* const kContradictory = "non-zero distortion coefficients with distortion model none";

/// K = [fx s cx; 0 fy cy; 0 0 1], row-major, into `k`; a skew or a non-calibration matrix
/// cannot be represented.
bool fromCameraMatrix(const std::vector<double>& m, CameraIntrinsics& k, std::string& problem) {
  if (m[1] != 0.0 || m[3] != 0.0 || m[6] != 0.0 || m[7] != 0.0 || m[8] != 1.0) {
    problem = "expected [fx, 0, cx, 0, fy, cy, 0, 0, 1] (no skew)";
    return false;
  }
  if (!(m[0] > 0.0) || !(m[4] > 0.0)) {
    problem = "the focal lengths fx = " + formatNumber(m[0]) + ", fy = " + formatNumber(m[4]) +
              " must be positive";
    return false;
  }
  k.fx = m[0];
  k.cx = m[2];
  k.fy = m[4];
  k.cy = m[5];
  return true;
}

bool readSize(const std::map<std::string, Entry>& entries, const char* width_key,
              const char* height_key, CameraIntrinsics& k, std::string& error) {
  const Entry* entry = nullptr;
  return requireKey(entries, width_key, entry, error) && readDimension(*entry, k.width, error) &&
         requireKey(entries, height_key, entry, error) && readDimension(*entry, k.height, error);
}

/// The optional keys both YAML forms share: the model, the five coefficients (a plain list,
/// or camera_info's {rows, cols, data}) and the depth scale.
bool readLens(const std::map<std::string, Entry>& entries, const char* model_key,
              const char* coefficients_key, bool coefficients_matrix, CameraIntrinsics& k,
              std::string& error) {
  k.model = DistortionModel::kNone;
  if (const Entry* model = find(entries, model_key)) {
    if (!readModel(*model, k.model, error)) return false;
  }
  if (const Entry* coefficients = find(entries, coefficients_key)) {
    const YAML::Node& node = coefficients->value;
    std::vector<double> values;
    if (coefficients_matrix && node.IsMap() && node["data"].IsSequence() &&
        node["data"].size() == 0 && k.model == DistortionModel::kNone) {
      values.assign(5, 0.0);  // "none" with D = [], as ROS writes it for rectified images
    } else if (coefficients_matrix ? !readMatrix(*coefficients, 1, 5, values, error)
                                   : !readNumbers(*coefficients, 5, values, error)) {
      return false;
    }
    std::copy(values.begin(), values.end(), k.coeffs.begin());
    if (contradictory(k)) {
      error = coefficients->where() + ": " + kContradictory;
      return false;
    }
  }
  if (const Entry* scale = find(entries, "depth_scale")) {
    if (!readPositive(*scale, k.depth_scale, error)) return false;
  }
  return true;
}

bool parseCameraInfo(const std::map<std::string, Entry>& entries, Parsed& parsed,
                     std::string& error) {
  CameraIntrinsics& k = parsed.intrinsics;
  if (!readSize(entries, "image_width", "image_height", k, error)) return false;
  if (const Entry* name = find(entries, "camera_name")) {
    std::string ignored;
    if (!readString(*name, ignored, error)) return false;
  }
  const Entry* entry = nullptr;
  std::vector<double> matrix;
  if (!requireKey(entries, "camera_matrix", entry, error) ||
      !readMatrix(*entry, 3, 3, matrix, error))
    return false;
  std::string problem;
  if (!fromCameraMatrix(matrix, k, problem)) {
    error = entry->where() + ": " + problem;
    return false;
  }
  parsed.has_size = true;
  return readLens(entries, "distortion_model", "distortion_coefficients", true, k, error);
}

bool parseSmallJson(const std::map<std::string, Entry>& entries, Parsed& parsed,
                    std::string& error) {
  CameraIntrinsics& k = parsed.intrinsics;
  if (!readSize(entries, "width", "height", k, error)) return false;
  const Entry* entry = nullptr;
  if (!requireKey(entries, "fx", entry, error) || !readPositive(*entry, k.fx, error)) return false;
  if (!requireKey(entries, "fy", entry, error) || !readPositive(*entry, k.fy, error)) return false;
  if (!requireKey(entries, "cx", entry, error) || !readNumber(*entry, k.cx, error)) return false;
  if (!requireKey(entries, "cy", entry, error) || !readNumber(*entry, k.cy, error)) return false;
  parsed.has_size = true;
  return readLens(entries, "model", "coeffs", false, k, error);
}

bool parseYaml(const std::string& text, Parsed& parsed, std::string& error) {
  YAML::Node document;
  if (!detail::loadYamlDocument(text, document, error)) return false;
  // Non-const operator[] would add the keys it looks up.
  const YAML::Node& root = document;
  if (!root.IsMap()) {
    error = "expected one mapping of intrinsics keys (camera_info YAML or JSON)";
    return false;
  }
  static const std::set<std::string> camera_info_keys = {
      "image_width",          "image_height",      "camera_name",
      "camera_matrix",        "distortion_model",  "distortion_coefficients",
      "rectification_matrix", "projection_matrix", "depth_scale"};
  static const std::set<std::string> json_keys = {"width", "height", "fx",     "fy",         "cx",
                                                  "cy",    "model",  "coeffs", "depth_scale"};
  bool camera_info = false;
  for (const char* key : {"image_width", "image_height", "camera_matrix", "distortion_model"})
    camera_info = camera_info || root[key].IsDefined();
  std::map<std::string, Entry> entries;
  if (camera_info) {
    return mappingEntries(root, camera_info_keys, " in a camera_info file", entries, error) &&
           parseCameraInfo(entries, parsed, error);
  }
  return mappingEntries(root, json_keys, "", entries, error) &&
         parseSmallJson(entries, parsed, error);
}

// ---- XML (form c): a reader for the two shapes above, nothing more ---------------------

/// The content of the first element `name` in `xml`; false when there is none.
bool xmlElement(const std::string& xml, const std::string& name, std::string& content) {
  const std::string open = "<" + name;
  for (std::size_t at = xml.find(open); at != std::string::npos; at = xml.find(open, at + 1)) {
    const std::size_t after = at + open.size();
    if (after >= xml.size()) return false;
    const char next = xml[after];
    if (next != '>' && next != '/' && !std::isspace(static_cast<unsigned char>(next))) continue;
    const std::size_t tag_end = xml.find('>', after);
    if (tag_end == std::string::npos) return false;
    if (xml[tag_end - 1] == '/') {  // <name/>
      content.clear();
      return true;
    }
    const std::size_t close = xml.find("</" + name + ">", tag_end);
    if (close == std::string::npos) return false;
    content = xml.substr(tag_end + 1, close - tag_end - 1);
    return true;
  }
  return false;
}

std::string withoutComments(const std::string& xml) {
  std::string out;
  std::size_t at = 0;
  for (std::size_t start = xml.find("<!--"); start != std::string::npos;
       start = xml.find("<!--", at)) {
    out += xml.substr(at, start - at);
    const std::size_t end = xml.find("-->", start + 4);
    if (end == std::string::npos) return out;
    at = end + 3;
  }
  return out + xml.substr(at);
}

bool xmlNumbers(const std::string& text, std::vector<double>& out) {
  out.clear();
  std::istringstream words(text);
  for (std::string word; words >> word;) {
    double value = 0.0;
    // OpenCV writes "0." for zero; parseNumber wants a digit after the point.
    if (!word.empty() && word.back() == '.') word += '0';
    if (!parseNumber(word, value)) return false;
    out.push_back(value);
  }
  return true;
}

bool xmlNumber(const std::string& xml, const std::string& name, double& out, bool& found,
               std::string& error) {
  std::string content;
  found = xmlElement(xml, name, content);
  if (!found) return true;
  std::vector<double> values;
  if (!xmlNumbers(content, values) || values.size() != 1) {
    error = "<" + name + ">: expected one number, got '" + printable(content) + "'";
    return false;
  }
  out = values.front();
  return true;
}

/// An OpenCV matrix element: <rows>, <cols>, <dt>, <data>; rows x cols numbers.
bool openCvMatrix(const std::string& xml, const std::string& name, std::size_t count,
                  std::vector<double>& data, std::string& error) {
  std::string element, text;
  if (!xmlElement(xml, name, element)) {
    error = "missing element <" + name + ">";
    return false;
  }
  double rows = 0.0, cols = 0.0;
  bool has_rows = false, has_cols = false;
  if (!xmlNumber(element, "rows", rows, has_rows, error) ||
      !xmlNumber(element, "cols", cols, has_cols, error)) {
    error = "<" + name + ">: " + error;
    return false;
  }
  if (!xmlElement(element, "data", text) || !xmlNumbers(text, data)) {
    error = "<" + name + ">: expected <data> with numbers";
    return false;
  }
  if (data.size() != count || (has_rows && has_cols && rows * cols != data.size())) {
    error = "<" + name + ">: expected " + std::to_string(count) + " numbers, got " +
            std::to_string(data.size());
    return false;
  }
  return true;
}

bool parseOpenCvStorage(const std::string& xml, Parsed& parsed, std::string& error) {
  CameraIntrinsics& k = parsed.intrinsics;
  // CAPE stores both cameras; its depth image is the IR camera's.
  std::string content;
  const bool cape = xmlElement(xml, "IR_intrinsic_params", content);
  const std::string matrix_name = cape ? "IR_intrinsic_params" : "camera_matrix";
  const std::string distortion_name =
      cape ? "IR_distortion_coefficients" : "distortion_coefficients";
  std::vector<double> matrix, coefficients;
  if (!openCvMatrix(xml, matrix_name, 9, matrix, error)) return false;
  if (!fromCameraMatrix(matrix, k, error)) {
    error = "<" + matrix_name + ">: " + error;
    return false;
  }
  k.model = DistortionModel::kNone;
  if (xmlElement(xml, distortion_name, content)) {
    if (!openCvMatrix(xml, distortion_name, 5, coefficients, error)) return false;
    for (std::size_t i = 0; i < 5; ++i) k.coeffs[i] = coefficients[i];
    k.model = DistortionModel::kBrownConrady;  // OpenCV's model distorts undistorted points
  }
  double width = 0.0, height = 0.0;
  bool has_width = false, has_height = false;
  if (!xmlNumber(xml, "image_width", width, has_width, error) ||
      !xmlNumber(xml, "image_height", height, has_height, error))
    return false;
  if (has_width != has_height) {
    error =
        has_width ? "<image_width> without <image_height>" : "<image_height> without <image_width>";
    return false;
  }
  if (has_width) {
    if (width != std::floor(width) || height != std::floor(height) || width < 1.0 || height < 1.0 ||
        width > kMaxDimension || height > kMaxDimension) {
      error = "<image_width>, <image_height>: expected integers in [1, 65535]";
      return false;
    }
    k.width = static_cast<std::uint32_t>(width);
    k.height = static_cast<std::uint32_t>(height);
    parsed.has_size = true;
  }
  return true;
}

bool parsePclIntrinsicsXml(const std::string& xml, Parsed& parsed, std::string& error) {
  CameraIntrinsics& k = parsed.intrinsics;
  std::string depth;
  xmlElement(xml, "depth", depth);
  const std::pair<const char*, double*> fields[] = {{"focal_length_x", &k.fx},
                                                    {"focal_length_y", &k.fy},
                                                    {"principal_point_x", &k.cx},
                                                    {"principal_point_y", &k.cy}};
  for (const auto& [name, target] : fields) {
    bool found = false;
    if (!xmlNumber(depth, name, *target, found, error)) {
      error = "<depth>: " + error;
      return false;
    }
    if (!found) {
      error = "<depth>: missing <" + std::string(name) + ">";
      return false;
    }
  }
  if (!(k.fx > 0.0) || !(k.fy > 0.0)) {
    error = "<depth>: focal lengths must be positive";
    return false;
  }
  bool found = false;
  if (!xmlNumber(depth, "z_multiplication_factor", k.depth_scale, found, error)) {
    error = "<depth>: " + error;
    return false;
  }
  if (found && !(k.depth_scale > 0.0)) {
    error = "<depth>: <z_multiplication_factor> must be positive";
    return false;
  }
  k.model = DistortionModel::kNone;
  return true;
}

bool parseXml(const std::string& text, Parsed& parsed, std::string& error) {
  const std::string xml = withoutComments(text);
  std::string content;
  if (xmlElement(xml, "opencv_storage", content)) return parseOpenCvStorage(content, parsed, error);
  if (xmlElement(xml, "depth", content)) return parsePclIntrinsicsXml(xml, parsed, error);
  error =
      "unrecognised XML intrinsics (expected <opencv_storage> or PCL's intrinsics.xml with "
      "<depth>)";
  return false;
}

bool parse(const std::string& path, Parsed& parsed, std::string& error) {
  std::string text;
  if (!readTextFile(path, text, error)) return false;
  std::string message;
  bool ok = false;
  try {
    const std::size_t first = text.find_first_not_of(" \t\r\n\xef\xbb\xbf");
    if (first == std::string::npos) {
      message = "empty file";
    } else if (text.find('\0') != std::string::npos) {
      message = "a binary file, not intrinsics (camera_info YAML, JSON or XML)";
    } else if (text[first] == '<') {
      ok = parseXml(text, parsed, message);
    } else {
      ok = parseYaml(text, parsed, message);
    }
  } catch (const YAML::Exception& e) {
    message = e.mark.is_null() ? e.msg : "line " + std::to_string(e.mark.line + 1) + ": " + e.msg;
  } catch (const std::exception& e) {
    message = std::string("cannot parse: ") + e.what();
  }
  if (!ok) error = path + ": " + message;
  return ok;
}

bool finish(const std::string& path, Parsed& parsed, std::uint32_t width, std::uint32_t height,
            CameraIntrinsics& out, std::string& error) {
  CameraIntrinsics& k = parsed.intrinsics;
  const bool given = width != 0 || height != 0;
  if (parsed.has_size && given && (k.width != width || k.height != height)) {
    error = path + ": intrinsics for " + std::to_string(k.width) + "x" + std::to_string(k.height) +
            ", the image is " + std::to_string(width) + "x" + std::to_string(height);
    return false;
  }
  if (!parsed.has_size) {
    if (!given) {
      error = path + ": the file does not record the image size (give it with the image)";
      return false;
    }
    k.width = width;
    k.height = height;
  }
  const std::string invalid = k.validate();
  if (!invalid.empty()) {
    error = path + ": " + invalid;
    return false;
  }
  out = k;
  return true;
}

}  // namespace

bool loadIntrinsics(const std::string& path, CameraIntrinsics& out, std::string& error) {
  return loadIntrinsics(path, 0, 0, out, error);
}

bool loadIntrinsics(const std::string& path, std::uint32_t width, std::uint32_t height,
                    CameraIntrinsics& out, std::string& error) {
  Parsed parsed;
  return parse(path, parsed, error) && finish(path, parsed, width, height, out, error);
}

std::string toJson(const CameraIntrinsics& k) {
  std::string text = "{\n  \"width\": " + std::to_string(k.width) +
                     ",\n  \"height\": " + std::to_string(k.height) +
                     ",\n  \"fx\": " + formatNumber(k.fx) + ",\n  \"fy\": " + formatNumber(k.fy) +
                     ",\n  \"cx\": " + formatNumber(k.cx) + ",\n  \"cy\": " + formatNumber(k.cy) +
                     ",\n  \"model\": \"" + toString(k.model) + "\",\n  \"coeffs\": [";
  for (std::size_t i = 0; i < k.coeffs.size(); ++i)
    text += (i == 0 ? "" : ", ") + formatNumber(k.coeffs[i]);
  return text + "],\n  \"depth_scale\": " + formatNumber(k.depth_scale) + "\n}\n";
}

bool saveIntrinsicsJson(const std::string& path, const CameraIntrinsics& intrinsics,
                        std::string& error) {
  const std::string invalid = intrinsics.validate();
  if (!invalid.empty()) {
    error = path + ": " + invalid;
    return false;
  }
  if (contradictory(intrinsics)) {
    error = path + ": " + kContradictory;
    return false;
  }
  return writeTextFileAtomic(path, toJson(intrinsics), error);
}

}  // namespace pcl_greenseg
