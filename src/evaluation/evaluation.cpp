#include "pcl_greenseg/evaluation/evaluation.h"

#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>

namespace pcl_greenseg {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double ratio(std::uint64_t numerator, std::uint64_t denominator) {
  return denominator == 0 ? kNaN
                          : static_cast<double>(numerator) / static_cast<double>(denominator);
}

constexpr std::array<Label, kNumLabels> kAllLabelsInOrder = {
    Label::kUnknown, Label::kGround, Label::kObstacle, Label::kAbove, Label::kNoise};

bool isEvaluatedClass(Label label) { return label != Label::kUnknown; }

std::size_t index(Label label) {
  const std::uint32_t value = toValue(label);
  // Label is a strong enum, but a cast from an untrusted integer can still reach us.
  if (value >= kNumLabels) throw std::invalid_argument("label value out of range");
  return value;
}

template <typename T>
T loadAs(const std::uint8_t* bytes) {
  T value;
  std::memcpy(&value, bytes, sizeof(T));
  return value;
}

// Integers of any width are accepted as they are if they fit; floats only when they hold
// an exact non-negative integer, so 2.5 or -1 never becomes some other class by truncation.
std::optional<std::uint32_t> toLabelValue(const std::uint8_t* bytes, std::uint8_t datatype) {
  constexpr auto kMax = std::numeric_limits<std::uint32_t>::max();
  const auto fromSigned = [](std::int64_t v) -> std::optional<std::uint32_t> {
    if (v < 0 || static_cast<std::uint64_t>(v) > kMax) return std::nullopt;
    return static_cast<std::uint32_t>(v);
  };
  const auto fromUnsigned = [](std::uint64_t v) -> std::optional<std::uint32_t> {
    if (v > kMax) return std::nullopt;
    return static_cast<std::uint32_t>(v);
  };
  const auto fromFloating = [](double v) -> std::optional<std::uint32_t> {
    if (!std::isfinite(v) || v < 0.0 || v > static_cast<double>(kMax) || std::floor(v) != v)
      return std::nullopt;
    return static_cast<std::uint32_t>(v);
  };
  switch (datatype) {
    case pcl::PCLPointField::BOOL:
    case pcl::PCLPointField::UINT8:
      return fromUnsigned(loadAs<std::uint8_t>(bytes));
    case pcl::PCLPointField::INT8:
      return fromSigned(loadAs<std::int8_t>(bytes));
    case pcl::PCLPointField::UINT16:
      return fromUnsigned(loadAs<std::uint16_t>(bytes));
    case pcl::PCLPointField::INT16:
      return fromSigned(loadAs<std::int16_t>(bytes));
    case pcl::PCLPointField::UINT32:
      return fromUnsigned(loadAs<std::uint32_t>(bytes));
    case pcl::PCLPointField::INT32:
      return fromSigned(loadAs<std::int32_t>(bytes));
    case pcl::PCLPointField::UINT64:
      return fromUnsigned(loadAs<std::uint64_t>(bytes));
    case pcl::PCLPointField::INT64:
      return fromSigned(loadAs<std::int64_t>(bytes));
    case pcl::PCLPointField::FLOAT32:
      return fromFloating(loadAs<float>(bytes));
    case pcl::PCLPointField::FLOAT64:
      return fromFloating(loadAs<double>(bytes));
    default:
      return std::nullopt;
  }
}

std::size_t datatypeSize(std::uint8_t datatype) {
  switch (datatype) {
    case pcl::PCLPointField::BOOL:
    case pcl::PCLPointField::INT8:
    case pcl::PCLPointField::UINT8:
      return 1;
    case pcl::PCLPointField::INT16:
    case pcl::PCLPointField::UINT16:
      return 2;
    case pcl::PCLPointField::INT32:
    case pcl::PCLPointField::UINT32:
    case pcl::PCLPointField::FLOAT32:
      return 4;
    case pcl::PCLPointField::INT64:
    case pcl::PCLPointField::UINT64:
    case pcl::PCLPointField::FLOAT64:
      return 8;
    default:
      return 0;
  }
}

std::string fieldNames(const pcl::PCLPointCloud2& cloud) {
  std::string names;
  for (const auto& field : cloud.fields) names += (names.empty() ? "" : " ") + field.name;
  return names.empty() ? "none" : names;
}

}  // namespace

void ConfusionMatrix::add(Label truth, Label predicted, std::uint64_t count) {
  counts_[index(truth)][index(predicted)] += count;
}

ConfusionMatrix& ConfusionMatrix::operator+=(const ConfusionMatrix& other) {
  for (std::size_t t = 0; t < kNumLabels; ++t)
    for (std::size_t p = 0; p < kNumLabels; ++p) counts_[t][p] += other.counts_[t][p];
  return *this;
}

std::uint64_t ConfusionMatrix::count(Label truth, Label predicted) const {
  return counts_[index(truth)][index(predicted)];
}

std::uint64_t ConfusionMatrix::total() const {
  std::uint64_t sum = 0;
  for (Label t : kEvaluatedClasses)
    for (std::size_t p = 0; p < kNumLabels; ++p) sum += counts_[index(t)][p];
  return sum;
}

std::uint64_t ConfusionMatrix::ignored() const {
  std::uint64_t sum = 0;
  for (std::uint64_t c : counts_[index(Label::kUnknown)]) sum += c;
  return sum;
}

ClassMetrics ConfusionMatrix::metrics(Label k) const {
  if (!isEvaluatedClass(k)) throw std::invalid_argument("metrics: kUnknown is not a class");
  const std::size_t ki = index(k);
  ClassMetrics m;
  m.tp = counts_[ki][ki];
  for (std::size_t p = 0; p < kNumLabels; ++p) m.support += counts_[ki][p];
  m.fn = m.support - m.tp;
  for (Label t : kEvaluatedClasses)
    if (t != k) m.fp += counts_[index(t)][ki];
  m.precision = ratio(m.tp, m.tp + m.fp);
  m.recall = ratio(m.tp, m.tp + m.fn);
  m.f1 = ratio(2 * m.tp, 2 * m.tp + m.fp + m.fn);
  m.iou = ratio(m.tp, m.tp + m.fp + m.fn);
  return m;
}

std::vector<Label> ConfusionMatrix::supportedClasses() const {
  std::vector<Label> supported;
  for (Label k : kEvaluatedClasses)
    if (metrics(k).support > 0) supported.push_back(k);
  return supported;
}

ClassMetrics ConfusionMatrix::mean() const {
  const std::vector<Label> classes = supportedClasses();
  ClassMetrics mean;
  if (classes.empty()) {
    mean.precision = mean.recall = mean.f1 = mean.iou = kNaN;
    return mean;
  }
  for (Label k : classes) {
    const ClassMetrics m = metrics(k);
    mean.tp += m.tp;
    mean.fp += m.fp;
    mean.fn += m.fn;
    mean.support += m.support;
    mean.precision += std::isnan(m.precision) ? 0.0 : m.precision;
    mean.recall += m.recall;
    mean.f1 += m.f1;
    mean.iou += m.iou;
  }
  const auto n = static_cast<double>(classes.size());
  mean.precision /= n;
  mean.recall /= n;
  mean.f1 /= n;
  mean.iou /= n;
  return mean;
}

GroundBinaryMetrics ConfusionMatrix::groundBinary() const {
  auto isNonGround = [](Label label) {
    return label != Label::kUnknown && label != Label::kGround;
  };
  std::uint64_t tp_ground = 0, tp_non = 0, support_ground = 0, support_non = 0;
  std::uint64_t predicted_ground = 0, predicted_non = 0;  // over truth points in D_GT only
  for (Label t : kEvaluatedClasses) {
    for (Label p : kAllLabelsInOrder) {
      const std::uint64_t n = count(t, p);
      const bool truth_ground = t == Label::kGround;
      (truth_ground ? support_ground : support_non) += n;
      if (p == Label::kGround) predicted_ground += n;
      if (isNonGround(p)) predicted_non += n;
      if (truth_ground && p == Label::kGround) tp_ground += n;
      if (!truth_ground && isNonGround(p)) tp_non += n;
    }
  }
  auto scores = [](std::uint64_t tp, std::uint64_t support, std::uint64_t predicted) {
    ClassMetrics m;
    m.tp = tp;
    m.support = support;
    m.fn = support - tp;
    m.fp = predicted - tp;
    m.precision = ratio(m.tp, m.tp + m.fp);
    m.recall = ratio(m.tp, m.tp + m.fn);
    m.f1 = ratio(2 * m.tp, 2 * m.tp + m.fp + m.fn);
    m.iou = ratio(m.tp, m.tp + m.fp + m.fn);
    return m;
  };
  GroundBinaryMetrics binary;
  binary.ground = scores(tp_ground, support_ground, predicted_ground);
  binary.non_ground = scores(tp_non, support_non, predicted_non);
  double iou_sum = 0.0;
  int classes = 0;
  for (const ClassMetrics* m : {&binary.ground, &binary.non_ground}) {
    if (m->support == 0) continue;
    iou_sum += m->iou;
    ++classes;
  }
  binary.mean_iou = classes == 0 ? kNaN : iou_sum / classes;
  binary.accuracy = ratio(tp_ground + tp_non, support_ground + support_non);
  return binary;
}

double ConfusionMatrix::missedObstacleRate() const {
  return ratio(count(Label::kObstacle, Label::kGround), metrics(Label::kObstacle).support);
}

std::optional<TruthMap> truthMapFromString(const std::string& name) {
  if (name == "mosd") {
    return TruthMap([](std::uint32_t value) -> std::optional<Label> {
      if (value >= 1 && value <= 9) return Label::kGround;
      if (value >= 20) return Label::kObstacle;
      return std::nullopt;
    });
  }
  const std::optional<LabelScheme> scheme = labelSchemeFromString(name);
  if (!scheme) return std::nullopt;
  return TruthMap([s = *scheme](std::uint32_t value) -> std::optional<Label> {
    const Label label = decodeLabel(value, s);
    if (label == Label::kUnknown) return std::nullopt;
    return label;
  });
}

namespace {

/// Reads field `name` (COUNT 1, a scalar datatype) of every point in point order through
/// `convert` (bytes, datatype -> optional value); `what` names a rejected value.
template <typename T, typename Convert>
bool readScalarValues(const pcl::PCLPointCloud2& cloud, const std::string& name, const char* what,
                      Convert convert, std::vector<T>& out, std::string& error) {
  const pcl::PCLPointField* field = nullptr;
  for (const auto& f : cloud.fields)
    if (f.name == name) field = &f;
  if (field == nullptr) {
    error = "no field '" + name + "' (fields: " + fieldNames(cloud) + ")";
    return false;
  }
  if (field->count != 1) {
    error = "field '" + name + "' has COUNT " + std::to_string(field->count) + ", need 1";
    return false;
  }
  const std::size_t size = datatypeSize(field->datatype);
  if (size == 0) {
    error = "field '" + name + "' has unsupported datatype " + std::to_string(field->datatype);
    return false;
  }
  if (static_cast<std::uint64_t>(field->offset) + size > cloud.point_step) {
    error = "field '" + name + "' lies outside the point (offset " + std::to_string(field->offset) +
            ", point_step " + std::to_string(cloud.point_step) + ")";
    return false;
  }
  const std::uint64_t width = cloud.width, height = cloud.height;
  // Row r starts at r * row_step and the last row only needs its own width points; the
  // check is written so that no product of hostile header values can overflow.
  const std::uint64_t row_bytes = width * cloud.point_step;
  const std::uint64_t bytes = cloud.data.size();
  if (width > 0 && height > 0 &&
      (row_bytes > bytes || (height > 1 && (cloud.row_step < row_bytes ||
                                            height - 1 > (bytes - row_bytes) / cloud.row_step)))) {
    error = "data holds " + std::to_string(bytes) + " bytes, too few for " + std::to_string(width) +
            " x " + std::to_string(height) + " points";
    return false;
  }
  std::vector<T> values;
  values.reserve(width * height);
  for (std::uint64_t r = 0; r < height; ++r) {
    for (std::uint64_t c = 0; c < width; ++c) {
      const std::uint8_t* at =
          cloud.data.data() + r * cloud.row_step + c * cloud.point_step + field->offset;
      const std::optional<T> value = convert(at, field->datatype);
      if (!value) {
        error = "field '" + name + "' of point " + std::to_string(values.size()) + " is " + what;
        return false;
      }
      values.push_back(*value);
    }
  }
  out = std::move(values);
  return true;
}

std::optional<double> toDouble(const std::uint8_t* bytes, std::uint8_t datatype) {
  switch (datatype) {
    case pcl::PCLPointField::BOOL:
    case pcl::PCLPointField::UINT8:
      return loadAs<std::uint8_t>(bytes);
    case pcl::PCLPointField::INT8:
      return loadAs<std::int8_t>(bytes);
    case pcl::PCLPointField::UINT16:
      return loadAs<std::uint16_t>(bytes);
    case pcl::PCLPointField::INT16:
      return loadAs<std::int16_t>(bytes);
    case pcl::PCLPointField::UINT32:
      return loadAs<std::uint32_t>(bytes);
    case pcl::PCLPointField::INT32:
      return loadAs<std::int32_t>(bytes);
    case pcl::PCLPointField::UINT64:
      return static_cast<double>(loadAs<std::uint64_t>(bytes));
    case pcl::PCLPointField::INT64:
      return static_cast<double>(loadAs<std::int64_t>(bytes));
    case pcl::PCLPointField::FLOAT32:
      return loadAs<float>(bytes);
    case pcl::PCLPointField::FLOAT64:
      return loadAs<double>(bytes);
    default:
      return std::nullopt;
  }
}

}  // namespace

bool readLabelField(const pcl::PCLPointCloud2& cloud, const std::string& name,
                    std::vector<std::uint32_t>& labels, std::string& error) {
  return readScalarValues(cloud, name, "no label value (negative, fractional, NaN or too large)",
                          toLabelValue, labels, error);
}

bool readScalarField(const pcl::PCLPointCloud2& cloud, const std::string& name,
                     std::vector<double>& values, std::string& error) {
  return readScalarValues(cloud, name, "unreadable", toDouble, values, error);
}

bool evaluateLabels(const std::vector<std::uint32_t>& truth,
                    const std::vector<std::uint32_t>& predicted, const TruthMap& truth_map,
                    LabelScheme predicted_scheme, ConfusionMatrix& matrix, std::string& error) {
  if (truth.size() != predicted.size()) {
    error = "truth has " + std::to_string(truth.size()) + " points, prediction " +
            std::to_string(predicted.size());
    return false;
  }
  ConfusionMatrix result;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const Label t = truth_map(truth[i]).value_or(Label::kUnknown);
    result.add(t, decodeLabel(predicted[i], predicted_scheme));
  }
  matrix = result;
  return true;
}

bool evaluateClouds(const pcl::PCLPointCloud2& truth, const std::string& truth_field,
                    const TruthMap& truth_map, const pcl::PCLPointCloud2& predicted,
                    const std::string& predicted_field, LabelScheme predicted_scheme,
                    ConfusionMatrix& matrix, std::string& error) {
  std::vector<std::uint32_t> truth_labels, predicted_labels;
  std::string why;
  if (!readLabelField(truth, truth_field, truth_labels, why)) {
    error = "truth cloud: " + why;
    return false;
  }
  if (!readLabelField(predicted, predicted_field, predicted_labels, why)) {
    error = "predicted cloud: " + why;
    return false;
  }
  return evaluateLabels(truth_labels, predicted_labels, truth_map, predicted_scheme, matrix, error);
}

}  // namespace pcl_greenseg
