# io: PCD clouds, 16-bit depth images, camera intrinsics and extrinsics files, parameter
# YAML, ROS bag 2.0 and RealSense recordings, the depth-to-cloud adapter (Eqs. 1-2) and TUM
# trajectories. The bag record parsing and the YAML walker are private to it.
target_sources(pcl_greenseg PRIVATE
  bag_chunk_codec.cpp
  bag_file.cpp
  bag_record_header.cpp
  camera_intrinsics.cpp
  depth_image_io.cpp
  extrinsics.cpp
  intrinsics_io.cpp
  parameters_io.cpp
  pcd_io.cpp
  realsense_bag.cpp
  realsense_depth_adapter.cpp
  ros_bag_reader.cpp
  ros_messages.cpp
  tum_trajectory.cpp
)
