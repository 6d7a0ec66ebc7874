#include "pcl_greenseg/evaluation/evaluation_report.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <utility>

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

// ---- comparison tables ----------------------------------------------------------------

std::string three(double value) {
  if (std::isnan(value)) return "-";
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.3f", value);
  return buffer;
}

std::string percent(double value, int decimals) {
  if (std::isnan(value)) return "-";
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%+.*f %%", decimals, 100.0 * value);
  return buffer;
}

std::string plainPercent(double value) {
  if (std::isnan(value)) return "-";
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.1f %%", 100.0 * value);
  return buffer;
}

std::string milliseconds(double value) {
  if (std::isnan(value)) return "-";
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer),
                value < 10.0    ? "%.2f"
                : value < 100.0 ? "%.1f"
                                : "%.0f",
                value);
  return buffer;
}

/// "base | ours" cells with the higher score (at three decimals) in bold, as the paper does.
std::string pairCells(double base, double ours) {
  std::string b = three(base), o = three(ours);
  if (!std::isnan(base) && !std::isnan(ours) && b != o) {
    std::string& better = base > ours ? b : o;
    better = "**" + better + "**";
  }
  return " " + b + " | " + o + " |";
}

void paperRow(std::ostringstream& out, const std::string& name, const ClassMetrics& base,
              const ClassMetrics& ours) {
  out << "| " << name << " |" << pairCells(base.precision, ours.precision)
      << pairCells(base.recall, ours.recall) << pairCells(base.f1, ours.f1)
      << pairCells(base.iou, ours.iou) << '\n';
}

}  // namespace

double relativeImprovement(double base, double ours) {
  if (std::isnan(base) || std::isnan(ours) || base == 0.0)
    return std::numeric_limits<double>::quiet_NaN();
  return (ours - base) / base;
}

std::string formatPaperTable(const MethodEvaluation& base, const MethodEvaluation& ours) {
  std::ostringstream out;
  out << "| class k | P " << base.name << " | P " << ours.name << " | R " << base.name << " | R "
      << ours.name << " | F1 " << base.name << " | F1 " << ours.name << " | IoU " << base.name
      << " | IoU " << ours.name << " |\n";
  out << "|---|---|---|---|---|---|---|---|---|\n";
  std::vector<Label> unsupported;
  for (Label k : kEvaluatedClasses) {
    if (base.total.metrics(k).support == 0 && ours.total.metrics(k).support == 0) {
      unsupported.push_back(k);
      continue;
    }
    paperRow(out, "*" + toString(k) + "*", base.total.metrics(k), ours.total.metrics(k));
  }
  const ClassMetrics mb = base.total.mean(), mo = ours.total.mean();
  paperRow(out, "**Mean**", mb, mo);
  // Markdown has no column spans: the paper's merged cell goes under "ours".
  out << "| **Improvement** |";
  for (const auto& [b, o] : {std::pair{mb.precision, mo.precision}, std::pair{mb.recall, mo.recall},
                             std::pair{mb.f1, mo.f1}, std::pair{mb.iou, mo.iou}})
    out << " | " << percent(relativeImprovement(b, o), 2) << " |";
  out << '\n';
  if (!unsupported.empty())
    out << "\n(no truth points of " << joinClassNames(unsupported)
        << ": those classes have no recall and stay out of the mean)\n";
  return out.str();
}

std::string formatMethodTable(const std::vector<MethodEvaluation>& methods) {
  std::ostringstream out;
  out << "| method | ground P | ground R | ground IoU | obstacle P | obstacle R | obstacle IoU "
         "| mean F1 | mean IoU | binary non-ground IoU | binary mean IoU | binary accuracy "
         "| missed obstacles | median ms |\n"
      << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const MethodEvaluation& method : methods) {
    const ClassMetrics g = method.total.metrics(Label::kGround);
    const ClassMetrics o = method.total.metrics(Label::kObstacle);
    const ClassMetrics mean = method.total.mean();
    const GroundBinaryMetrics binary = method.total.groundBinary();
    out << "| " << method.name << " | " << three(g.precision) << " | " << three(g.recall) << " | "
        << three(g.iou) << " | " << three(o.precision) << " | " << three(o.recall) << " | "
        << three(o.iou) << " | " << three(mean.f1) << " | " << three(mean.iou) << " | "
        << three(binary.non_ground.iou) << " | " << three(binary.mean_iou) << " | "
        << three(binary.accuracy) << " | " << plainPercent(method.total.missedObstacleRate())
        << " | " << milliseconds(method.median_ms) << " |\n";
  }
  return out.str();
}

std::string formatComparisonCsv(const std::vector<MethodEvaluation>& methods) {
  std::ostringstream out;
  out << "method,frame,class,tp,fp,fn,precision,recall,f1,iou,agreement\n";
  for (const MethodEvaluation& method : methods) {
    const std::string block = formatCsv(method.frames, method.total);
    std::istringstream lines(block);
    std::string line;
    std::getline(lines, line);  // formatCsv's own header
    while (std::getline(lines, line)) out << csvField(method.name) << ',' << line << '\n';
  }
  return out.str();
}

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
