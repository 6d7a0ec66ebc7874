#pragma once

#include <string>

#include "pcl_greenseg/io/camera_intrinsics.h"
#include "pcl_greenseg/io/extrinsics.h"
#include "pcl_greenseg/sim/scene_description.h"

namespace pcl_greenseg::sim {

/// The simulated Intel RealSense D435 depth stream.
/// - 848x480: fx = fy = 426.0, cx = 424.7, cy = 238.7 (a real D435 depth stream at 848x480
///   reports 421-430 px, principal point within a few pixels of the centre);
/// - 640x480: the same unit scaled as the firmware does (640x480 is 1280x800 cropped to
///   1067x800 and scaled by 0.6, 848x480 is 1280x720 scaled by 0.6625: factor 0.6 / 0.6625),
///   principal point offsets scaled likewise: fx = fy = 385.8, cx = 320.59, cy = 238.78;
/// - 424x240: 848x480 halved (the D435's lowest depth mode, up to 90 fps): fx = fy = 213.0,
///   cx = 211.85, cy = 119.1.
/// Pinhole (a D435's depth stream is rectified; librealsense reports zero distortion).
class D435Model {
 public:
  enum class Resolution { k848x480, k640x480, k424x240 };

  /// "848x480", "640x480" or "424x240".
  static bool parseResolution(const std::string& text, Resolution& out);
  static std::string toString(Resolution resolution);
  static CameraIntrinsics intrinsics(Resolution resolution);

  /// RMS depth error of a stereo camera, sigma(z) = z^2 subpixel / (f baseline): Intel,
  /// "Tuning depth cameras for best performance" (Grunnet-Jepsen et al.), with subpixel
  /// 0.08 px and baseline 50 mm for the D435 (3.8 mm at 1 m, 34 mm at 3 m with f = 426).
  static double depthSigma(double z, double focal_px, double subpixel_px, double baseline_m);

  /// Camera optical frame -> base_link of the scene's mount (fromXyzRpy of `mount`); the
  /// paper's: (0.4, 0, 0.5) m, 30 degrees down.
  static Extrinsics mount(const SceneDescription& scene);
};

}  // namespace pcl_greenseg::sim
