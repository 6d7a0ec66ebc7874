#include "pcl_greenseg/evaluation_report.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

// Header-only and only used here, so it stays out of the public interface and the
// exported package does not need to find it.
#include <nlohmann/json.hpp>

namespace pcl_greenseg {

namespace {

constexpr std::array<Label, kNumLabels> kAllLabels = {
    Label::kUnknown, Label::kGround, Label::kObstacle, Label::kAbove, Label::kNoise};

std::string joinClassNames(const std::vector<Label>& classes) {
  std::string names;
  for (Label k : classes) names += (names.empty() ? "" : ", ") + toString(k);
  return names;
}

// ---- table ---------------------------------------------------------------------------

std::string fixed(double value) {
  if (std::isnan(value)) return "n/a";
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.4f", value);
  return buffer;
}

std::string fixedPrecise(double value) {
  if (std::isnan(value)) return "n/a";
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.6f", value);
  return buffer;
}

std::string padRight(const std::string& text, std::size_t width) {
  return text.size() >= width ? text + " " : text + std::string(width - text.size(), ' ');
}

std::string padLeft(const std::string& text, std::size_t width) {
  return text.size() >= width ? " " + text : std::string(width - text.size(), ' ') + text;
}

void tableRow(std::ostringstream& out, const std::string& name, const ClassMetrics& m) {
  out << padRight(name, 10) << padLeft(fixed(m.precision), 10) << padLeft(fixed(m.recall), 10)
      << padLeft(fixed(m.f1), 10) << padLeft(fixed(m.iou), 10)
      << padLeft(std::to_string(m.support), 12) << '\n';
}

// ---- json ----------------------------------------------------------------------------

nlohmann::ordered_json score(double value) {
  return std::isnan(value) ? nlohmann::ordered_json() : nlohmann::ordered_json(value);
}

nlohmann::ordered_json toJson(const ClassMetrics& m) {
  return {{"tp", m.tp},
          {"fp", m.fp},
          {"fn", m.fn},
          {"support", m.support},
          {"precision", score(m.precision)},
          {"recall", score(m.recall)},
          {"f1", score(m.f1)},
          {"iou", score(m.iou)}};
}

// ---- csv -----------------------------------------------------------------------------

std::string csvField(const std::string& text) {
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

std::string csvScore(double value) {
  if (std::isnan(value)) return "nan";
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.10g", value);
  return buffer;
}

void csvRow(std::ostringstream& out, const std::string& frame, const std::string& name,
            const ClassMetrics& m, double agreement) {
  out << csvField(frame) << ',' << name << ',' << m.tp << ',' << m.fp << ',' << m.fn << ','
      << csvScore(m.precision) << ',' << csvScore(m.recall) << ',' << csvScore(m.f1) << ','
      << csvScore(m.iou) << ',' << csvScore(agreement) << '\n';
}

void csvBlock(std::ostringstream& out, const std::string& frame, const ConfusionMatrix& matrix) {
  const double agreement = labelAgreement(matrix);
  for (Label k : kEvaluatedClasses) csvRow(out, frame, toString(k), matrix.metrics(k), agreement);
  csvRow(out, frame, "mean", matrix.mean(), agreement);
}

}  // namespace

std::uint64_t agreeingPoints(const ConfusionMatrix& matrix) {
  std::uint64_t agreeing = 0;
  for (Label k : kEvaluatedClasses) agreeing += matrix.count(k, k);
  return agreeing;
}

double labelAgreement(const ConfusionMatrix& matrix) {
  const std::uint64_t total = matrix.total();
  if (total == 0) return std::numeric_limits<double>::quiet_NaN();
  return static_cast<double>(agreeingPoints(matrix)) / static_cast<double>(total);
}

std::string formatTable(const ConfusionMatrix& matrix, std::size_t frames) {
  std::ostringstream out;
  out << padRight("class", 10) << padLeft("precision", 10) << padLeft("recall", 10)
      << padLeft("f1", 10) << padLeft("iou", 10) << padLeft("support", 12) << '\n';
  for (Label k : kEvaluatedClasses) tableRow(out, toString(k), matrix.metrics(k));
  tableRow(out, "mean", matrix.mean());
  const std::vector<Label> supported = matrix.supportedClasses();
  out << "(mean over the " << supported.size() << " classes with truth support"
      << (supported.empty() ? "" : ": " + joinClassNames(supported)) << ")\n\n";

  out << "confusion matrix (rows truth, columns predicted; truth unknown = ignored):\n"
      << padRight("", 10);
  for (Label p : kAllLabels) out << padLeft(toString(p), 12);
  out << '\n';
  for (Label t : kAllLabels) {
    out << padRight(toString(t), 10);
    for (Label p : kAllLabels) out << padLeft(std::to_string(matrix.count(t, p)), 12);
    out << '\n';
  }

  out << "\nmissed obstacle rate: " << fixed(matrix.missedObstacleRate()) << " ("
      << matrix.count(Label::kObstacle, Label::kGround) << " of "
      << matrix.metrics(Label::kObstacle).support << " obstacle points predicted ground)\n"
      << "points: " << matrix.total() << " evaluated, " << matrix.ignored() << " ignored, "
      << frames << (frames == 1 ? " frame" : " frames") << '\n';
  // Six decimals: two labellings of one frame (organized vs kd-tree path) can differ in a
  // handful of 300,000 points, which four decimals would round to 1.0000.
  out << "agreement: " << fixedPrecise(labelAgreement(matrix)) << " (" << agreeingPoints(matrix)
      << " of " << matrix.total() << " evaluated points in the same class)\n";
  return out.str();
}

std::string formatJson(const ConfusionMatrix& matrix, std::size_t frames, int indent) {
  nlohmann::ordered_json classes = nlohmann::ordered_json::object();
  for (Label k : kEvaluatedClasses) classes[toString(k)] = toJson(matrix.metrics(k));

  nlohmann::ordered_json mean = toJson(matrix.mean());
  mean["classes"] = nlohmann::ordered_json::array();
  for (Label k : matrix.supportedClasses()) mean["classes"].push_back(toString(k));

  nlohmann::ordered_json labels = nlohmann::ordered_json::array();
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  for (Label t : kAllLabels) {
    labels.push_back(toString(t));
    nlohmann::ordered_json row = nlohmann::ordered_json::array();
    for (Label p : kAllLabels) row.push_back(matrix.count(t, p));
    rows.push_back(row);
  }

  const nlohmann::ordered_json report = {
      {"classes", classes},
      {"mean", mean},
      {"confusion_matrix", {{"labels", labels}, {"rows", rows}}},
      {"missed_obstacle_rate", score(matrix.missedObstacleRate())},
      {"points", matrix.total()},
      {"ignored", matrix.ignored()},
      {"frames", frames},
      {"agreement", score(labelAgreement(matrix))},
      {"agreeing_points", agreeingPoints(matrix)}};
  return report.dump(indent);
}

std::string formatCsv(const std::vector<FrameEvaluation>& frames, const ConfusionMatrix& total) {
  std::ostringstream out;
  out << "frame,class,tp,fp,fn,precision,recall,f1,iou,agreement\n";
  for (const FrameEvaluation& frame : frames) csvBlock(out, frame.name, frame.matrix);
  csvBlock(out, "all", total);
  return out.str();
}

}  // namespace pcl_greenseg
