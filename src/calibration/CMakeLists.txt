# calibration: the camera mount (extrinsics) estimated from the floor in view.
target_sources(pcl_greenseg PRIVATE
  mount_calibration.cpp
)
