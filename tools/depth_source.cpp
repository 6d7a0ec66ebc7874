#include "depth_source.h"

#include <cstdio>
#include <filesystem>

#include "pcl_greenseg/io/depth_image_io.h"
#include "pcl_greenseg/io/extrinsics.h"
#include "pcl_greenseg/io/intrinsics_io.h"
#include "pcl_greenseg/io/parameters_io.h"

namespace pcl_greenseg::tools {

std::vector<OptionSpec> depthInputOptions() {
  return {
      {"-depth", "F.png|F.tif", "a 16-bit depth image instead of a .pcd (with -intrinsics)", ""},
      {"-intrinsics", "F", "its intrinsics: ROS camera_info YAML, JSON, OpenCV or PCL XML", ""},
      {"-rgb", "F.png", "colour registered to the depth image, same size (no re-projection)", ""},
      {"-bag", "F.bag", "the depth frames of a RealSense .bag recording (with -output_dir)", ""},
      {"-depth_scale", "m", "metres per depth unit (default: the intrinsics' or the bag's)", ""},
      {"-stride", "n", "keep every n-th pixel in rows and columns (organized)", "1"},
      {"-depth_range", "min,max", "camera depth kept while converting (m)", "all"},
  };
}

bool hasDepthInput(const Arguments& arguments) {
  return arguments.has("-depth") || arguments.has("-bag");
}

namespace {

bool parsePositiveInt(const std::string& text, int& out) {
  double value = 0.0;
  if (!parseNumber(text, value) || value < 1.0 || value > 64.0 || value != static_cast<int>(value))
    return false;
  out = static_cast<int>(value);
  return true;
}

}  // namespace

bool DepthSource::open(const Arguments& arguments, std::string& error) {
  const auto depth = arguments.value("-depth");
  const auto bag = arguments.value("-bag");
  if (depth && bag) {
    error = "give either -depth or -bag";
    return false;
  }
  if (const auto stride = arguments.value("-stride")) {
    int value = 1;
    if (!parsePositiveInt(*stride, value)) {
      error = "-stride '" + *stride + "' is not a whole number from 1 to 64";
      return false;
    }
    adapter_.setStride(value);
  }
  if (const auto range = arguments.value("-depth_range")) {
    const auto comma = range->find(',');
    double lo = 0.0, hi = 0.0;
    if (comma == std::string::npos || !parseNumber(range->substr(0, comma), lo) ||
        !parseNumber(range->substr(comma + 1), hi) || lo < 0.0 || hi <= lo) {
      error = "-depth_range '" + *range + "' is not min,max with 0 <= min < max";
      return false;
    }
    adapter_.setDepthRange(lo, hi);
  }
  CameraIntrinsics intrinsics;
  if (bag) {
    if (arguments.has("-intrinsics") || arguments.has("-rgb")) {
      error = "-bag brings its own intrinsics; -intrinsics and -rgb go with -depth";
      return false;
    }
    bag_ = std::make_unique<RealSenseBag>();
    if (!bag_->open(*bag, error)) return false;
    for (const auto& warning : bag_->warnings()) std::fprintf(stderr, "%s\n", warning.c_str());
    intrinsics = bag_->intrinsics();
    std::fprintf(
        stderr, "Loading %s [stream %s, %ux%u, fx %.3f fy %.3f cx %.3f cy %.3f, %g m/unit]\n",
        bag->c_str(), bag_->depthStream().name.c_str(), intrinsics.width, intrinsics.height,
        intrinsics.fx, intrinsics.fy, intrinsics.cx, intrinsics.cy, intrinsics.depth_scale);
  } else if (depth) {
    const auto intrinsics_path = arguments.value("-intrinsics");
    if (!intrinsics_path) {
      error = "-depth needs -intrinsics F";
      return false;
    }
    if (!loadDepthImage(*depth, image_, error)) return false;
    if (!loadIntrinsics(*intrinsics_path, image_.width, image_.height, intrinsics, error))
      return false;
    depth_path_ = *depth;
    if (const auto rgb = arguments.value("-rgb")) {
      ColorImage color;
      if (!loadColorImage(*rgb, color, error)) return false;
      color_ = std::move(color);
    }
  } else {
    error = "no depth input (-depth or -bag)";
    return false;
  }
  if (const auto scale = arguments.value("-depth_scale")) {
    double value = 0.0;
    if (!parseNumber(*scale, value) || !(value > 0.0)) {
      error = "-depth_scale '" + *scale + "' is not a positive number";
      return false;
    }
    adapter_.setDepthScale(value);
  }
  adapter_.setIntrinsics(intrinsics);
  return true;
}

std::size_t DepthSource::frameCount() const {
  return bag_ ? static_cast<std::size_t>(bag_->depthStream().frame_count) : 1;
}

bool DepthSource::next(DepthCloud& frame, std::string& error) {
  error.clear();
  can_continue_ = false;
  if (bag_) {
    char name[32];
    std::snprintf(name, sizeof(name), "frame_%06zu.pcd", position_);
    frame.name = name;
    frame.has_color = false;
    if (!bag_->next(bag_frame_, error)) {
      // RealSenseBag names the frame in errors about one message's contents, and has then
      // moved past it; the reader's damage (a chunk or record) is sticky and names only the
      // file offset.
      can_continue_ = !error.empty() && error.rfind(bag_->path() + ": depth frame ", 0) == 0;
      if (can_continue_) ++position_;
      return false;
    }
    ++position_;
    image_.width = bag_frame_.width;
    image_.height = bag_frame_.height;
    image_.data.swap(bag_frame_.depth);
    can_continue_ = true;  // a frame the adapter refuses is that frame's problem
    if (!adapter_.convert(image_, *frame.cloud, error)) return false;
    can_continue_ = false;
    return true;
  }
  if (image_done_) return false;
  image_done_ = true;
  frame.name = std::filesystem::path(depth_path_).stem().string() + ".pcd";
  frame.has_color = color_.has_value();
  if (color_) return adapter_.convert(image_, *color_, *frame.cloud, error);
  return adapter_.convert(image_, *frame.cloud, error);
}

}  // namespace pcl_greenseg::tools
