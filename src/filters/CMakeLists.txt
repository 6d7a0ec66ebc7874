# filters: the range filter (Eq. 2) and the two point predicates of the verification stage,
# normal consistency (Eqs. 13-14) and curvature (Eq. 16).
target_sources(pcl_greenseg PRIVATE
  curvature_filter.cpp
  normal_consistency_filter.cpp
  range_filter.cpp
)
