# evaluation: per-class precision, recall, F1 and IoU (Eqs. 22-25), reports, depth bands,
# the temporal-consistency ground truth (Sec. 4.4.1) and occupancy-grid scores.
target_sources(pcl_greenseg PRIVATE
  depth_band_evaluation.cpp
  disagreement.cpp
  evaluation.cpp
  evaluation_report.cpp
  grid_evaluation.cpp
  temporal_ground_truth.cpp
)
