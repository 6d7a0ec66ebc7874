// Google Benchmark harness for GreenSeg (issue 4): the organized fast path, the kd-tree
// reference path, the Base stage, PCL's integral-image normals (anchor for the normals
// stage) and the naive PCL composition, on a real organized Kinect frame (mOSD learn0,
// 640x480) and on that frame resampled as a pinhole depth image to other sensor sizes
// (tools/frame_resampler.h: no point is repeated). Single-threaded. See bench/README.md.
// tools/pcl_greenseg_bench prints the same comparison as one table, with heap per frame.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <pcl/features/integral_image_normal.h>
#include <pcl/features/normal_3d.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/region_growing.h>

#include "pcl_greenseg/common/labels.h"
#include "pcl_greenseg/common/parameters.h"
#include "pcl_greenseg/filters/range_filter.h"
#include "pcl_greenseg/io/extrinsics.h"
#include "pcl_greenseg/io/pcd_io.h"
#include "pcl_greenseg/segmentation/greenseg_pipeline.h"
#include "pcl_greenseg/segmentation/greenseg_result.h"

#include "frame_resampler.h"
#include "naive_pcl_baseline.h"

namespace {

using Cloud = pcl::PointCloud<pcl::PointXYZL>;

constexpr const char* kFrame = "learn0.pcd";

struct Frame {
  Cloud::Ptr camera;                        ///< organized, optical frame
  pcl_greenseg::tools::PinholeDepth depth;  ///< its depth image and fitted intrinsics
  Eigen::Isometry3f mount = Eigen::Isometry3f::Identity();
};

[[noreturn]] void die(const std::string& message) {
  std::fprintf(stderr, "bench_pipeline: %s\n", message.c_str());
  std::exit(1);
}

/// The real frame with its calibrated mount, loaded once.
const Frame& realFrame() {
  static const Frame frame = [] {
    const std::string dir = std::string(PCL_GREENSEG_BENCH_DATA_DIR) + "/mosd/";
    std::string error;
    pcl_greenseg::PCDCloud pcd;
    if (!pcl_greenseg::loadPCD(dir + kFrame, pcd, error)) die(error);
    Frame f;
    f.camera = pcl::make_shared<Cloud>();
    if (!pcl_greenseg::toXYZL(pcd.blob, *f.camera, error)) die(error);
    if (!pcl_greenseg::tools::toPinholeDepth(*f.camera, f.depth, error)) die(error);
    std::map<std::string, pcl_greenseg::Extrinsics> table;
    if (!pcl_greenseg::loadExtrinsicsTable(dir + "extrinsics_calibrated.txt", table, error))
      die(error);
    const auto it = table.find(kFrame);
    if (it == table.end()) die("no extrinsics for learn0.pcd");
    f.mount = it->second.cast<float>();
    return f;
  }();
  return frame;
}

/// The real frame at width x height: its depth image resized nearest-neighbour over the same
/// field of view and back-projected with the scaled intrinsics (frame_resampler.h), so every
/// size is a consistent pinhole image without repeated points. The real size is the real
/// cloud itself.
Cloud::Ptr resampled(int width, int height) {
  static std::map<std::pair<int, int>, Cloud::Ptr> cache;
  static std::mutex cache_mutex;  // the batch cases ask from several threads at once
  const std::lock_guard<std::mutex> lock(cache_mutex);
  auto& slot = cache[std::make_pair(width, height)];
  if (slot) return slot;
  const Frame& real = realFrame();
  if (width == real.depth.width && height == real.depth.height) {
    slot = real.camera;
  } else {
    slot = pcl::make_shared<Cloud>();
    pcl_greenseg::tools::backProject(pcl_greenseg::tools::resizeNearest(real.depth, width, height),
                                     *slot);
  }
  return slot;
}

void setPoints(benchmark::State& state, const Cloud& cloud) {
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(cloud.size()));
  state.counters["points"] = static_cast<double>(cloud.size());
}

void runPipeline(benchmark::State& state, pcl_greenseg::Method method,
                 pcl_greenseg::SearchMethod search, int frame_threads = 1) {
  const Cloud::Ptr cloud =
      resampled(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  pcl_greenseg::GreenSegParameters parameters;
  parameters.search = search;
  parameters.frame_threads = frame_threads;
  pcl_greenseg::GreenSegPipeline pipeline(parameters, method);
  pipeline.setExtrinsics(realFrame().mount);
  pcl_greenseg::GreenSegResult result;
  // One untimed frame first: the pipeline and the result keep their buffers between frames,
  // so the iterations measure the steady state of a frame sequence.
  if (search == pcl_greenseg::SearchMethod::kOrganized) pipeline.compute(*cloud, result);
  std::map<std::string, double> stage_ms;
  for (auto _ : state) {
    pipeline.compute(*cloud, result);
    benchmark::DoNotOptimize(result.label_counts);
    for (const auto& t : result.timings) stage_ms[t.stage] += t.ms;
  }
  setPoints(state, *cloud);
  // Per-stage cost as GreenSegPipeline measures it (steady_clock laps), ms per frame.
  for (const auto& [stage, ms] : stage_ms)
    state.counters[stage + "_ms"] = benchmark::Counter(ms, benchmark::Counter::kAvgIterations);
  state.counters["valid"] = static_cast<double>(result.valid_points);
  state.counters["base_ground"] = static_cast<double>(result.base_ground_points);
  if (method == pcl_greenseg::Method::kGreenSeg && !result.search.empty() &&
      result.search != pcl_greenseg::toString(search))
    state.SkipWithError(("the pipeline took the " + result.search + " path").c_str());
  if (search == pcl_greenseg::SearchMethod::kOrganized)
    state.counters["exact_points"] = static_cast<double>(result.exact_points);
}

void BM_GreenSegOrganized(benchmark::State& state) {
  runPipeline(state, pcl_greenseg::Method::kGreenSeg, pcl_greenseg::SearchMethod::kOrganized);
}

// One frame's organized local surface over state.range(2) threads (frame_threads): the
// latency of a frame when frames come one at a time.
void BM_GreenSegOrganizedFrameThreads(benchmark::State& state) {
  runPipeline(state, pcl_greenseg::Method::kGreenSeg, pcl_greenseg::SearchMethod::kOrganized,
              static_cast<int>(state.range(2)));
}

// Batch throughput: every benchmark thread runs its own pipeline over the same frame, as
// one pipeline per core would over a recorded sequence. items_per_second is summed over the
// threads: frames per second times points per frame.
void BM_GreenSegOrganizedBatch(benchmark::State& state) {
  const Cloud::Ptr cloud =
      resampled(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  pcl_greenseg::GreenSegPipeline pipeline(pcl_greenseg::GreenSegParameters(),
                                          pcl_greenseg::Method::kGreenSeg);
  pipeline.setExtrinsics(realFrame().mount);
  pcl_greenseg::GreenSegResult result;
  pipeline.compute(*cloud, result);  // untimed: the steady state of a frame sequence
  for (auto _ : state) {
    pipeline.compute(*cloud, result);
    benchmark::DoNotOptimize(result.label_counts);
  }
  setPoints(state, *cloud);
  state.counters["frames_per_second"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_GreenSegReference(benchmark::State& state) {
  runPipeline(state, pcl_greenseg::Method::kGreenSeg, pcl_greenseg::SearchMethod::kKdTree);
}

void BM_Base(benchmark::State& state) {
  runPipeline(state, pcl_greenseg::Method::kBase, pcl_greenseg::SearchMethod::kAuto);
}

using IntegralNormals = pcl::IntegralImageNormalEstimation<pcl::PointXYZL, pcl::Normal>;

void integralImageNormals(benchmark::State& state, IntegralNormals::NormalEstimationMethod method) {
  const Cloud::Ptr cloud =
      resampled(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  IntegralNormals ne;
  ne.setNormalEstimationMethod(method);
  ne.setMaxDepthChangeFactor(0.02F);  // PCL's tutorial values
  ne.setNormalSmoothingSize(10.0F);
  pcl::PointCloud<pcl::Normal> normals;
  for (auto _ : state) {
    ne.setInputCloud(cloud);  // re-initialises the integral images, as a new frame would
    ne.compute(normals);
    benchmark::DoNotOptimize(normals.data());
  }
  setPoints(state, *cloud);
}

void BM_IntegralNormalsCovariance(benchmark::State& state) {
  integralImageNormals(state, IntegralNormals::COVARIANCE_MATRIX);
}

void BM_IntegralNormalsAverage3DGradient(benchmark::State& state) {
  integralImageNormals(state, IntegralNormals::AVERAGE_3D_GRADIENT);
}

/// The naive PCL route on the real frame: pcl::NormalEstimation with radius r on a kd-tree
/// over the base ground points, then pcl::RegionGrowing (k = n_neighbors, smoothness
/// acos(rho_min), curvature kappa_max). The base ground (Eqs. 1-8, BM_Base) is extracted
/// once outside the timed loop; kd-tree construction is timed.
void BM_NaivePclComposition(benchmark::State& state) {
  const pcl_greenseg::GreenSegParameters p;
  const Cloud::Ptr frame = resampled(640, 480);
  pcl_greenseg::GreenSegPipeline base(p, pcl_greenseg::Method::kBase);
  base.setExtrinsics(realFrame().mount);
  pcl_greenseg::GreenSegResult result;
  base.compute(*frame, result);
  auto ground = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  for (const auto& q : *result.cloud)
    if (q.label == pcl_greenseg::toValue(pcl_greenseg::Label::kGround))
      ground->push_back(pcl::PointXYZ(q.x, q.y, q.z));
  pcl::PointCloud<pcl::Normal> normals;
  std::vector<pcl::PointIndices> clusters;
  std::size_t largest = 0;
  for (auto _ : state) {
    auto tree = pcl::make_shared<pcl::search::KdTree<pcl::PointXYZ>>();
    pcl_greenseg::tools::naiveNormals(ground, tree, p, normals);
    auto normals_ptr = pcl::make_shared<pcl::PointCloud<pcl::Normal>>(normals);
    pcl_greenseg::tools::naiveRegionGrowing(ground, normals_ptr, tree, p, clusters);
    largest = 0;
    for (const auto& c : clusters) largest = std::max(largest, c.indices.size());
    benchmark::DoNotOptimize(largest);
  }
  setPoints(state, *frame);
  state.counters["base_ground"] = static_cast<double>(ground->size());
  state.counters["clusters"] = static_cast<double>(clusters.size());
  state.counters["largest_cluster"] = static_cast<double>(largest);
}

/// Eq. 2 and the depth limits alone (RangeFilter into indices) on the frame in base_link:
/// the pass every path starts with.
void BM_RangeFilter(benchmark::State& state) {
  const Cloud::Ptr camera =
      resampled(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  const Eigen::Isometry3f mount = realFrame().mount;
  auto cloud = pcl::make_shared<Cloud>(*camera);
  for (auto& q : *cloud) q.getVector3fMap() = mount * q.getVector3fMap();
  pcl_greenseg::RangeFilter<pcl::PointXYZL> filter;
  filter.setParameters(pcl_greenseg::GreenSegParameters());
  filter.setCameraPose(mount);
  filter.setInputCloud(cloud);
  pcl::Indices kept;
  filter.filter(kept);  // the indices' room, as a stream keeps it
  for (auto _ : state) {
    filter.filter(kept);
    benchmark::DoNotOptimize(kept.data());
  }
  setPoints(state, *cloud);
  state.counters["kept"] = static_cast<double>(kept.size());
}

void sensorResolutions(benchmark::internal::Benchmark* b) {
  b->ArgNames({"w", "h"});
  b->Args({424, 240});
  b->Args({640, 480});  // the real frame
  b->Args({848, 480});
  b->Args({1280, 720});
}

}  // namespace

BENCHMARK(BM_GreenSegOrganized)
    ->Apply(sensorResolutions)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_GreenSegOrganizedBatch)
    ->ArgNames({"w", "h"})
    ->Args({640, 480})
    ->Args({848, 480})
    ->ThreadRange(1, 2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_GreenSegOrganizedFrameThreads)
    ->ArgNames({"w", "h", "frame_threads"})
    ->ArgsProduct({{640}, {480}, {1, 2}})
    ->ArgsProduct({{848}, {480}, {1, 2}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_RangeFilter)->Apply(sensorResolutions)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Base)->Apply(sensorResolutions)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_IntegralNormalsCovariance)
    ->Apply(sensorResolutions)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_IntegralNormalsAverage3DGradient)
    ->Apply(sensorResolutions)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
// Seconds per frame: one iteration each.
BENCHMARK(BM_GreenSegReference)
    ->Apply(sensorResolutions)
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_NaivePclComposition)->Iterations(1)->Unit(benchmark::kMillisecond)->UseRealTime();

BENCHMARK_MAIN();
