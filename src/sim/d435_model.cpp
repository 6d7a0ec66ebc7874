#include "pcl_greenseg/sim/d435_model.h"

namespace pcl_greenseg::sim {

bool D435Model::parseResolution(const std::string& text, Resolution& out) {
  if (text == "848x480")
    out = Resolution::k848x480;
  else if (text == "640x480")
    out = Resolution::k640x480;
  else if (text == "424x240")
    out = Resolution::k424x240;
  else
    return false;
  return true;
}

std::string D435Model::toString(Resolution resolution) {
  switch (resolution) {
    case Resolution::k848x480:
      return "848x480";
    case Resolution::k640x480:
      return "640x480";
    case Resolution::k424x240:
      return "424x240";
  }
  return "640x480";
}

CameraIntrinsics D435Model::intrinsics(Resolution resolution) {
  CameraIntrinsics k;
  k.height = 480;
  if (resolution == Resolution::k848x480) {
    k.width = 848;
    k.fx = k.fy = 426.0;
    k.cx = 424.7;
    k.cy = 238.7;
  } else if (resolution == Resolution::k424x240) {
    // 1280x720 scaled by 0.33125, half of 848x480's: pixel centres map as (c + 0.5) / 2 - 0.5.
    k.width = 424;
    k.height = 240;
    k.fx = k.fy = 213.0;
    k.cx = (424.7 + 0.5) / 2.0 - 0.5;
    k.cy = (238.7 + 0.5) / 2.0 - 0.5;
  } else {
    constexpr double kScale = 0.6 / 0.6625;
    k.width = 640;
    k.fx = k.fy = 385.8;  // 426.0 * kScale, rounded as a calibration would report it
    k.cx = 319.5 + (424.7 - 423.5) * kScale;
    k.cy = 239.5 + (238.7 - 239.5) * kScale;
  }
  k.model = DistortionModel::kNone;
  k.depth_scale = 0.001;
  return k;
}

double D435Model::depthSigma(double z, double focal_px, double subpixel_px, double baseline_m) {
  return z * z * subpixel_px / (focal_px * baseline_m);
}

Extrinsics D435Model::mount(const SceneDescription& scene) {
  const auto& m = scene.mount;
  return fromXyzRpy(m[0], m[1], m[2], m[3], m[4], m[5]);
}

}  // namespace pcl_greenseg::sim
