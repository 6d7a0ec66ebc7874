#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "pcl_greenseg/evaluation/evaluation.h"

namespace pcl_greenseg {

/// One evaluated (prediction, truth) pair; `name` identifies it in per-frame output.
struct FrameEvaluation {
  std::string name;
  ConfusionMatrix matrix;
};

/// One method's scores over a labelled set, for the comparison tables.
struct MethodEvaluation {
  std::string name;
  ConfusionMatrix total;                ///< micro-average: the frames' matrices summed
  std::vector<FrameEvaluation> frames;  ///< per frame, in the order evaluated
  double median_ms = 0.0;               ///< median time per frame; NaN when not measured
};

/// (ours - base) / base, the paper's "Improvement" row (a relative change, not points).
/// NaN when base is zero or either value is undefined.
double relativeImprovement(double base, double ours);

/// The layout of the paper's Tables 3-6 in Markdown: one row per class with truth support,
/// P, R, F1 and IoU side by side for `base` and `ours` (three decimals, the better one in
/// bold), the Mean row (ConfusionMatrix::mean()) and the Improvement row
/// (relativeImprovement of the means, in percent). Classes without truth support are named
/// below the table rather than shown as rows of undefined recall.
std::string formatPaperTable(const MethodEvaluation& base, const MethodEvaluation& ours);

/// One Markdown row per method: ground P/R/IoU, obstacle P/R/IoU, mean F1 and IoU (the
/// classes with truth support), the binary ground / non-ground IoUs and accuracy, the
/// missed-obstacle rate and the median ms per frame.
std::string formatMethodTable(const std::vector<MethodEvaluation>& methods);

/// formatCsv of every method, with a leading `method` column and one header line.
std::string formatComparisonCsv(const std::vector<MethodEvaluation>& methods);

/// Points of D_GT (truth not kUnknown) whose predicted class is their truth class: the sum
/// of the confusion matrix's diagonal over the four classes of K. A truth point predicted
/// kUnknown disagrees.
std::uint64_t agreeingPoints(const ConfusionMatrix& matrix);

/// Overall label agreement (accuracy): agreeingPoints() / total(). NaN when nothing was
/// evaluated. With a second labelling as "truth" (truth map greenseg) it is the share of
/// that labelling's processed points on which the two agree.
double labelAgreement(const ConfusionMatrix& matrix);

/// Human-readable report: per-class P/R/F1/IoU and support, the mean row (naming the
/// classes it averages), the confusion matrix (rows truth, columns predicted; the
/// "unknown" truth row holds the ignored points), the missed-obstacle rate and the
/// overall label agreement.
std::string formatTable(const ConfusionMatrix& matrix, std::size_t frames);

/// One JSON object:
/// {"classes": {"ground": {"tp","fp","fn","support","precision","recall","f1","iou"}, ...},
///  "mean": {same keys, plus "classes": [names averaged]},
///  "confusion_matrix": {"labels": [5 names], "rows": 5 x 5 counts, truth x predicted},
///  "missed_obstacle_rate", "points" (in D_GT), "ignored", "frames",
///  "agreement" (labelAgreement), "agreeing_points"}.
/// Undefined (NaN) scores are written as null, since JSON has no NaN.
std::string formatJson(const ConfusionMatrix& matrix, std::size_t frames, int indent = 2);

/// CSV with header `frame,class,tp,fp,fn,precision,recall,f1,iou,agreement`: for each frame
/// one row per class of K and a "mean" row, then the same block for the micro-averaged
/// `total` under frame name "all". `agreement` is the frame's labelAgreement(), the same on
/// every row of its block (a per-frame figure in a per-class table; last column, so readers
/// that pick columns by name are unaffected). Undefined scores are written as "nan" (what
/// pandas and R read).
std::string formatCsv(const std::vector<FrameEvaluation>& frames, const ConfusionMatrix& total);

}  // namespace pcl_greenseg
