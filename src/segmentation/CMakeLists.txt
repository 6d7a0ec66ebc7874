# segmentation: the ground plane (Eqs. 3-8), seeded region growing (Eqs. 17-19), the label
# fuser (Eqs. 20-21), the pipeline that composes them, and the comparison methods.
target_sources(pcl_greenseg PRIVATE
  column_scan_segmentation.cpp
  greenseg_pipeline.cpp
  greenseg_result.cpp
  ground_plane.cpp
  ground_plane_fitter.cpp
  ground_set_labels.cpp
  label_fuser.cpp
  label_upsampler.cpp
  organized_multi_plane_ground_segmentation.cpp
  organized_seeded_region_growing.cpp
  sac_plane_ground_segmentation.cpp
  seeded_region_growing.cpp
  voxel_seeded_region_growing.cpp
)
