#pragma once

// Depth inputs of the tools: one depth image with its intrinsics, or the depth frames of a
// RealSense .bag, turned into organized clouds in the camera's optical frame.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "pcl_greenseg/io/camera_intrinsics.h"
#include "pcl_greenseg/io/realsense_bag.h"
#include "pcl_greenseg/io/realsense_depth_adapter.h"
#include "tool_common.h"

namespace pcl_greenseg::tools {

/// -depth, -intrinsics, -rgb, -bag, -depth_scale, -stride, -depth_range.
std::vector<OptionSpec> depthInputOptions();

/// True when the command line names a depth input (-depth or -bag).
bool hasDepthInput(const Arguments& arguments);

/// One converted depth frame.
struct DepthCloud {
  std::string name;  ///< output file name: the image's stem, or frame_NNNNNN for a bag
  pcl::PointCloud<pcl::PointXYZRGB>::Ptr cloud =
      pcl::make_shared<pcl::PointCloud<pcl::PointXYZRGB>>();
  bool has_color = false;
};

/// Yields the frames of the depth input one at a time, reusing the adapter's rays and
/// buffers between frames.
class DepthSource {
 public:
  /// Reads the options and opens the input; prints what it opened on stderr.
  bool open(const Arguments& arguments, std::string& error);
  /// A single image (one output file) or a recording (an output folder).
  bool isSequence() const { return bag_ != nullptr; }
  /// Emit clouds in base_link (Eq. 1) instead of the optical frame.
  void setExtrinsics(const Eigen::Isometry3f& camera_to_base) {
    adapter_.setExtrinsics(camera_to_base);
  }
  /// Intrinsics of the produced clouds (after the stride).
  CameraIntrinsics cloudIntrinsics() const { return adapter_.decimatedIntrinsics(); }
  /// Frames the input holds: 1 for an image, the bag index's count (0 when unknown).
  std::size_t frameCount() const;
  /// The next frame; false at the end (`error` empty) or on an error (`error` set; for a
  /// damaged bag after the frames before the damage).
  bool next(DepthCloud& frame, std::string& error);
  /// After next() failed with an error: true when only that frame was bad (a bag message
  /// that is not a usable depth image, or a frame that cannot be converted) and next() goes
  /// on with the following frame; `frame.name` then names the bad one. False when nothing
  /// more can be read: a damaged chunk or record (the bag reader cannot resynchronise past
  /// it), or a single image.
  bool canContinue() const { return can_continue_; }

 private:
  RealSenseDepthAdapter adapter_;
  std::unique_ptr<RealSenseBag> bag_;
  std::string depth_path_;
  std::optional<ColorImage> color_;
  bool image_done_ = false;
  bool can_continue_ = false;
  std::size_t position_ = 0;  ///< bag frames read so far, bad ones included: stable names
  DepthImage image_;
  DepthFrame bag_frame_;
};

}  // namespace pcl_greenseg::tools
