# common: the labels, the point types, the parameters (Table 2) and the thread team every
# other module uses.
target_sources(pcl_greenseg PRIVATE
  labels.cpp
  parameters.cpp
  process_heap.cpp
  thread_team.cpp
)
