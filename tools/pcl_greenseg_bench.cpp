// pcl_greenseg_bench: what one frame costs at sensor resolutions, single-threaded — per stage
// and in total (median ms per frame), points per second and heap per frame, for the organized
// fast path, the kd-tree reference path, the naive PCL composition, PCL's integral-image
// normals (anchor for the normals stage) and a floor (read each depth pixel once, write one
// label once). The sizes are one real frame resampled as a pinhole image (frame_resampler.h).

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <functional>
#include <iostream>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <pcl/features/integral_image_normal.h>
#include <pcl/features/normal_3d.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/region_growing.h>
#include <nlohmann/json.hpp>

#include "bench_memory.h"
#include "frame_resampler.h"
#include "naive_pcl_baseline.h"
#include "pcl_greenseg/evaluation/disagreement.h"
#include "pcl_greenseg/io/parameters_io.h"
#include "pcl_greenseg/sim/simulation.h"
#include "tool_common.h"

namespace gs = pcl_greenseg;
namespace tools = pcl_greenseg::tools;

namespace {

constexpr const char* kTool = "pcl_greenseg_bench";
constexpr const char* kDefaultInput = PCL_GREENSEG_DATA_DIR "/mosd/learn0.pcd";
constexpr const char* kDefaultExtrinsics = PCL_GREENSEG_DATA_DIR "/mosd/extrinsics_calibrated.txt";
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

using Cloud = pcl::PointCloud<pcl::PointXYZL>;
using Clock = std::chrono::steady_clock;

/// GreenSegResult::timings stage names, in pipeline order: the table's columns.
constexpr std::array<const char*, 10> kStages = {
    "transform",     "range_filter", "decimation",     "ground_plane", "projection",
    "local_surface", "filters",      "region_growing", "fusion",       "upsampling"};
using Laps = std::array<double, kStages.size()>;  ///< ms per stage of one frame, NaN = not run

std::size_t stageIndex(const std::string& stage) {
  for (std::size_t k = 0; k < kStages.size(); ++k)
    if (stage == kStages[k]) return k;
  throw std::logic_error("unknown stage " + stage);
}

double& lap(Laps& laps, const std::string& stage) { return laps[stageIndex(stage)]; }

double msSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

/// CPU time of this thread: beside the wall clock, it tells on a shared machine how much of a
/// frame's wall time was spent waiting for a core.
double threadCpuMs() {
  timespec now{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &now);
  return static_cast<double>(now.tv_sec) * 1e3 + static_cast<double>(now.tv_nsec) * 1e-6;
}

void copyLaps(const gs::GreenSegResult& result, Laps& laps) {
  for (const auto& timing : result.timings) lap(laps, timing.stage) = timing.ms;
}

struct Size {
  int width = 0, height = 0;
  std::string text() const { return std::to_string(width) + "x" + std::to_string(height); }
};

/// One row of the table: medians over the timed frames, heap figures of the worst one.
struct Row {
  std::string size, path;
  int frames = 0;
  Laps stage_ms;
  double other_ms = kNaN;  ///< wall time outside the stage laps (median)
  double total_ms = 0.0;   ///< wall time per frame (median)
  double cpu_ms = 0.0;     ///< thread CPU time per frame (median)
  double points_per_second = 0.0;
  std::int64_t peak_bytes = 0;  ///< highest heap level above the level before the frame
  std::uint64_t allocations = 0;
  std::int64_t held_bytes = 0;  ///< heap the row's objects keep after the warm-up frame
};

double median(std::vector<double> values) {
  if (values.empty()) return kNaN;
  std::sort(values.begin(), values.end());
  const std::size_t m = values.size() / 2;
  return values.size() % 2 == 1 ? values[m] : 0.5 * (values[m - 1] + values[m]);
}

/// Runs `frame` `frames` times after the row's warm-up, each inside its own HeapProbe, and
/// reduces the samples (recorded outside the probes: the bookkeeping allocates).
Row timeFrames(const std::string& path, int frames, std::size_t valid_points,
               const std::function<void(Laps&)>& frame) {
  std::vector<Laps> laps(static_cast<std::size_t>(frames));
  std::vector<double> totals(static_cast<std::size_t>(frames));
  std::vector<double> cpu(static_cast<std::size_t>(frames));
  Row row;
  row.path = path;
  row.frames = frames;
  for (int k = 0; k < frames; ++k) {
    Laps& lk = laps[static_cast<std::size_t>(k)];
    lk.fill(kNaN);
    const tools::HeapProbe probe;
    const double cpu_start = threadCpuMs();
    const auto start = Clock::now();
    frame(lk);
    totals[static_cast<std::size_t>(k)] = msSince(start);
    cpu[static_cast<std::size_t>(k)] = threadCpuMs() - cpu_start;
    row.peak_bytes = std::max(row.peak_bytes, probe.peakAbove());
    row.allocations = std::max(row.allocations, probe.allocations());
  }
  std::vector<double> others;
  for (std::size_t s = 0; s < kStages.size(); ++s) {
    std::vector<double> values;
    for (const Laps& lk : laps)
      if (!std::isnan(lk[s])) values.push_back(lk[s]);
    row.stage_ms[s] = median(values);
  }
  for (std::size_t k = 0; k < laps.size(); ++k) {
    double sum = 0.0;
    bool any = false;
    for (const double ms : laps[k])
      if (!std::isnan(ms)) sum += ms, any = true;
    if (any) others.push_back(totals[k] - sum);
  }
  row.other_ms = median(others);
  row.total_ms = median(totals);
  row.cpu_ms = median(cpu);
  row.points_per_second = static_cast<double>(valid_points) / (row.total_ms * 1e-3);
  return row;
}

/// Everything the rows of one size work on.
struct SizedFrame {
  Size size;
  tools::PinholeDepth depth;                      ///< the depth image at this size
  Cloud::Ptr camera = pcl::make_shared<Cloud>();  ///< its organized cloud, optical frame
  bool real = false;                              ///< the input frame itself, not resampled
};

struct Settings {
  std::string input;
  Size input_size;
  gs::GreenSegParameters parameters;
  std::optional<Eigen::Isometry3f> mount;  ///< camera -> base_link (Eq. 1)
  std::vector<Size> sizes;
  int repeat = 15;
  int reference_repeat = 1;
  bool skip_slow = false;
  bool greenhouse = false;  ///< -greenhouse: rows on a simulated frame of each trajectory
  bool json = false;
  int frame_threads = 1;  ///< -frame_threads: an extra organized row with that many threads
};

/// What the frames table reports per size, beside the rows.
struct FrameFacts {
  SizedFrame* frame = nullptr;
  std::size_t valid = 0, base_ground = 0, exact = 0;
  std::optional<std::size_t> labels_differing;  ///< organized vs kd-tree reference
  std::size_t lattice_differing = 0;            ///< lattice vs organized
  std::size_t box_differing = 0;                ///< box vs organized
  std::size_t decimated_differing = 0;          ///< box, decimation 2 vs organized
  std::size_t realtime_differing = 0;           ///< realtime vs organized
};

/// Long runs say what they are doing, on stderr (stdout holds the tables or the JSON).
void progress(const Size& size, const std::string& what, int frames) {
  std::cerr << kTool << ": " << size.text() << ' ' << what << " (" << frames
            << (frames == 1 ? " frame)" : " frames)") << std::endl;
}

gs::GreenSegPipeline makePipeline(const Settings& settings, gs::SearchMethod search,
                                  gs::Method method) {
  gs::GreenSegParameters p = settings.parameters;
  p.search = search;
  gs::GreenSegPipeline pipeline(p, method);
  if (settings.mount) pipeline.setExtrinsics(*settings.mount);
  return pipeline;
}

/// The whole pipeline. The warm-up frame runs `warmup_method` on the same objects, so the
/// timed frames find the result's and the workspace's buffers in place (steady state); the
/// kd-tree path warms up with the Base method because one of its frames takes seconds.
Row pipelineRow(const Settings& settings, const SizedFrame& frame, gs::SearchMethod search,
                gs::Method warmup_method, int frames, gs::GreenSegResult& result,
                int frame_threads = 1, int decimation = 1) {
  const tools::HeapProbe setup;
  Settings row_settings = settings;
  row_settings.parameters.frame_threads = frame_threads;
  row_settings.parameters.decimation = decimation;
  gs::GreenSegPipeline pipeline = makePipeline(row_settings, search, warmup_method);
  pipeline.compute(*frame.camera, result);
  pipeline.setMethod(gs::Method::kGreenSeg);
  const std::int64_t held = setup.heldAbove();
  std::string name =
      search == gs::SearchMethod::kKdTree ? "kdtree reference" : gs::toString(search);
  if (frame_threads != 1) name += ", frame_threads " + std::to_string(frame_threads);
  if (decimation != 1) name += ", decimation " + std::to_string(decimation);
  Row row = timeFrames(name, frames, result.valid_points, [&](Laps& laps) {
    pipeline.compute(*frame.camera, result);
    copyLaps(result, laps);
  });
  const std::string expected = gs::toString(search);
  if (result.search != expected && result.base_ground_points > 0)
    throw std::runtime_error(frame.size.text() + ": the pipeline took the " + result.search +
                             " path, not " + expected);
  row.held_bytes = held;
  return row;
}

/// The real-time path: gs::realTimeParameters on top of the flags' parameters.
Row realTimeRow(const Settings& settings, const SizedFrame& frame, int frames,
                gs::GreenSegResult& result) {
  Settings real_time = settings;
  real_time.parameters = gs::realTimeParameters(settings.parameters);
  Row row = pipelineRow(real_time, frame, real_time.parameters.search, gs::Method::kGreenSeg,
                        frames, result, 1, real_time.parameters.decimation);
  row.path = "realtime";
  return row;
}

/// Points labelled differently by two runs on the same frame.
std::size_t labelsDiffering(const gs::GreenSegResult& a, const gs::GreenSegResult& b) {
  std::size_t differing = 0;
  for (std::size_t i = 0; i < a.cloud->size(); ++i)
    differing += (*a.cloud)[i].label != (*b.cloud)[i].label ? 1 : 0;
  return differing;
}

/// The paper's scenes: the simulated D435 frame 5 s into each trajectory (848x480, noon,
/// seed 1, docs/simulator.md) on its own mount, organized, lattice, box and box with
/// decimation 2 rows, labelled "848x480 greenhouse <trajectory>".

void greenhouseRows(const Settings& settings, std::vector<Row>& rows) {
  namespace sim = pcl_greenseg::sim;
  using Kind = sim::Trajectory::Kind;
  for (const Kind kind : {Kind::kCorridor, Kind::kRows, Kind::kTurn, Kind::kChange}) {
    sim::SimulationOptions options;
    options.trajectory = kind;
    options.frames = 51;
    const sim::Simulation simulation(sim::SceneDescription(), options);
    SizedFrame frame;
    frame.size = Size{848, 480};
    simulation.renderFrame(50, *frame.camera);
    Settings scene_settings = settings;
    scene_settings.mount = simulation.mount().cast<float>();
    const std::string label = "848x480 greenhouse " + sim::Trajectory::toString(kind);
    gs::GreenSegResult organized, lattice, box, decimated;
    for (const gs::SearchMethod search :
         {gs::SearchMethod::kOrganized, gs::SearchMethod::kLattice, gs::SearchMethod::kBox}) {
      std::cerr << kTool << ": " << label << ' ' << gs::toString(search) << std::endl;
      gs::GreenSegResult& result = search == gs::SearchMethod::kLattice ? lattice
                                   : search == gs::SearchMethod::kBox   ? box
                                                                        : organized;
      Row row = pipelineRow(scene_settings, frame, search, gs::Method::kGreenSeg, settings.repeat,
                            result);
      row.size = label;
      rows.push_back(std::move(row));
    }
    std::cerr << kTool << ": " << label << " box, decimation 2" << std::endl;
    Row row = pipelineRow(scene_settings, frame, gs::SearchMethod::kBox, gs::Method::kGreenSeg,
                          settings.repeat, decimated, 1, 2);
    row.size = label;
    rows.push_back(std::move(row));
    std::cerr << kTool << ": " << label << " realtime" << std::endl;
    gs::GreenSegResult real_time;
    row = realTimeRow(scene_settings, frame, settings.repeat, real_time);
    row.size = label;
    rows.push_back(std::move(row));
    const std::pair<const char*, const gs::GreenSegResult*> others[] = {
        {"lattice", &lattice},
        {"box", &box},
        {"box, decimation 2", &decimated},
        {"realtime", &real_time}};
    // The simulator's labels are the truth: where a path differs from the exact one, which
    // of the two is right.
    std::vector<std::uint32_t> truth(frame.camera->size()), exact(truth.size()),
        theirs(truth.size());
    for (std::size_t i = 0; i < truth.size(); ++i) {
      truth[i] = (*frame.camera)[i].label;
      exact[i] = (*organized.cloud)[i].label;
    }
    const auto truth_map = *gs::truthMapFromString("greenseg");
    for (const auto& [name, other] : others) {
      for (std::size_t i = 0; i < truth.size(); ++i) theirs[i] = (*other->cloud)[i].label;
      gs::Disagreement d;
      std::string error;
      if (!gs::compareLabellings(truth, theirs, exact, truth_map, gs::LabelScheme::kGreenSeg, d,
                                 error))
        std::cerr << kTool << ": " << label << ": " << error << std::endl;
      std::cerr << kTool << ": " << label << ": " << labelsDiffering(*other, organized) << " of "
                << organized.valid_points << " valid points labelled differently by the " << name
                << " path; the truth sides with it at " << d.firstRight()
                << ", with the organized path at " << d.secondRight() << std::endl;
    }
  }
}

/// The naive PCL route: Base (Eqs. 1-8, this library), then pcl::NormalEstimation radius r
/// on a pcl::search::KdTree over the base ground points and pcl::RegionGrowing (k =
/// n_neighbors, smoothness acos(rho_min), curvature kappa_max). Columns: the Base stages as
/// the pipeline laps them; local_surface = ground extraction + kd-tree build + normals;
/// region_growing = pcl::RegionGrowing.
Row naiveRow(const Settings& settings, const SizedFrame& frame, std::size_t valid) {
  const auto& p = settings.parameters;
  const tools::HeapProbe setup;
  gs::GreenSegPipeline base = makePipeline(settings, gs::SearchMethod::kKdTree, gs::Method::kBase);
  gs::GreenSegResult result;
  base.compute(*frame.camera, result);
  auto ground = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  auto normals = pcl::make_shared<pcl::PointCloud<pcl::Normal>>();
  std::vector<pcl::PointIndices> clusters;
  const std::int64_t held = setup.heldAbove();
  Row row = timeFrames("naive PCL", 1, valid, [&](Laps& laps) {
    base.compute(*frame.camera, result);
    copyLaps(result, laps);
    auto start = Clock::now();
    ground->clear();
    for (const auto& q : *result.cloud)
      if (q.label == gs::toValue(gs::Label::kGround))
        ground->push_back(pcl::PointXYZ(q.x, q.y, q.z));
    auto tree = pcl::make_shared<pcl::search::KdTree<pcl::PointXYZ>>();
    gs::tools::naiveNormals(ground, tree, p, *normals);
    lap(laps, "local_surface") = msSince(start);
    start = Clock::now();
    gs::tools::naiveRegionGrowing(ground, normals, tree, p, clusters);
    lap(laps, "region_growing") = msSince(start);
  });
  row.held_bytes = held;
  return row;
}

using IntegralNormals = pcl::IntegralImageNormalEstimation<pcl::PointXYZL, pcl::Normal>;

/// pcl::IntegralImageNormalEstimation on the whole organized frame (optical frame), PCL's
/// tutorial settings; setInputCloud every frame rebuilds the integral images, as a new frame
/// would. Its time goes in the local_surface column it is the anchor for.
Row integralRow(const SizedFrame& frame, IntegralNormals::NormalEstimationMethod method,
                const std::string& name, int frames, std::size_t valid) {
  const tools::HeapProbe setup;
  IntegralNormals ne;
  ne.setNormalEstimationMethod(method);
  ne.setMaxDepthChangeFactor(0.02F);
  ne.setNormalSmoothingSize(10.0F);
  pcl::PointCloud<pcl::Normal> normals;
  ne.setInputCloud(frame.camera);
  ne.compute(normals);
  const std::int64_t held = setup.heldAbove();
  Row row = timeFrames(name, frames, valid, [&](Laps& laps) {
    const auto start = Clock::now();
    ne.setInputCloud(frame.camera);
    ne.compute(normals);
    lap(laps, "local_surface") = msSince(start);
  });
  row.other_ms = kNaN;  // nothing outside the one stage
  row.held_bytes = held;
  return row;
}

/// The lower bound of any per-pixel labelling: each depth pixel read once, turned into its
/// base_link point (Eq. 1), one label written (unknown without depth or inside d_min,
/// else ground or obstacle by height). Ray factors per column are precomputed, as a depth
/// adapter keeps its ray table.
Row floorRow(const Settings& settings, const SizedFrame& frame, int frames, std::size_t valid) {
  const auto& depth = frame.depth;
  const Eigen::Isometry3f mount = settings.mount.value_or(Eigen::Isometry3f::Identity());
  const Eigen::Matrix3f r = mount.linear();
  const Eigen::Vector3f t = mount.translation();
  const auto h = static_cast<float>(settings.parameters.max_surface_height);
  const auto d2 = static_cast<float>(settings.parameters.radial_min_distance *
                                     settings.parameters.radial_min_distance);
  const tools::HeapProbe setup;
  std::vector<float> ray_x(static_cast<std::size_t>(depth.width));
  for (int u = 0; u < depth.width; ++u)
    ray_x[static_cast<std::size_t>(u)] = (static_cast<float>(u) - depth.cx) / depth.fx;
  std::vector<std::uint8_t> labels(depth.z.size());
  const std::int64_t held = setup.heldAbove();
  const auto run = [&] {
    for (int v = 0; v < depth.height; ++v) {
      const float ry = (static_cast<float>(v) - depth.cy) / depth.fy;
      const std::size_t row_start = static_cast<std::size_t>(v) * depth.width;
      for (int u = 0; u < depth.width; ++u) {
        const float z = depth.z[row_start + u];
        std::uint8_t label = gs::toValue(gs::Label::kUnknown);
        if (z > 0.0F) {
          const Eigen::Vector3f q = r * Eigen::Vector3f(ray_x[u] * z, ry * z, z) + t;
          if (q.x() * q.x() + q.y() * q.y() >= d2)
            label = gs::toValue(q.z() <= h ? gs::Label::kGround : gs::Label::kObstacle);
        }
        labels[row_start + u] = label;
      }
    }
  };
  run();  // warm-up: pages touched once
  Row row = timeFrames("floor (read depth, write label)", frames, valid, [&](Laps&) { run(); });
  // Keep the labels observable, or the loop could be optimised away.
  volatile std::size_t ground = static_cast<std::size_t>(
      std::count(labels.begin(), labels.end(), gs::toValue(gs::Label::kGround)));
  (void)ground;
  row.held_bytes = held;
  return row;
}

// ---- output ---------------------------------------------------------------------------

std::string number(double value) {
  if (std::isnan(value)) return "-";
  char text[32];
  const double a = std::abs(value);
  std::snprintf(text, sizeof(text),
                a < 1.0     ? "%.3f"
                : a < 10.0  ? "%.2f"
                : a < 100.0 ? "%.1f"
                            : "%.0f",
                value);
  return text;
}

std::string bytes(std::int64_t value) {
  if (!tools::heapCountingActive()) return "n/a";
  char text[32];
  const double a = std::abs(static_cast<double>(value));
  if (a < 1024.0)
    std::snprintf(text, sizeof(text), "%lld B", static_cast<long long>(value));
  else if (a < 1024.0 * 1024.0)
    std::snprintf(text, sizeof(text), "%.1f KiB", static_cast<double>(value) / 1024.0);
  else
    std::snprintf(text, sizeof(text), "%.1f MiB", static_cast<double>(value) / (1024.0 * 1024.0));
  return text;
}

std::string times(double ratio) { return std::isnan(ratio) ? "-" : number(ratio) + "x"; }

std::string cpuModel() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      if (colon != std::string::npos) return line.substr(line.find_first_not_of(' ', colon + 1));
    }
  return "unknown CPU";
}

/// The three load averages of /proc/loadavg: how shared the machine was during the run.
std::string loadAverage() {
  std::ifstream in("/proc/loadavg");
  std::string one, five, fifteen;
  if (!(in >> one >> five >> fifteen)) return "unknown";
  return one + " " + five + " " + fifteen;
}

const Row* findRow(const std::vector<Row>& rows, const std::string& size, const std::string& path) {
  for (const Row& row : rows)
    if (row.size == size && row.path == path) return &row;
  return nullptr;
}

/// The comparisons of one size; NaN where a row was not run.
struct Ratios {
  std::string size;
  double reference = kNaN;   ///< kd-tree reference total / organized total
  double naive = kNaN;       ///< naive PCL total / organized total
  double covariance = kNaN;  ///< organized local_surface / IntegralImage COVARIANCE_MATRIX
  double gradient = kNaN;    ///< organized local_surface / IntegralImage AVERAGE_3D_GRADIENT
  double floor = kNaN;       ///< organized total / floor
  double lattice = kNaN;     ///< organized total / lattice total
  double box = kNaN;         ///< organized total / box total
  double decimated = kNaN;   ///< organized total / box, decimation 2 total
  double realtime = kNaN;    ///< organized total / realtime total
  double voxel = kNaN;       ///< kd-tree reference total / voxel total
};

Ratios ratiosOf(const std::vector<Row>& rows, const std::string& size) {
  const auto total = [&](const std::string& path) {
    const Row* row = findRow(rows, size, path);
    return row ? row->total_ms : kNaN;
  };
  const auto over = [](double a, double b) { return b > 0.0 ? a / b : kNaN; };
  const Row* organized = findRow(rows, size, "organized");
  const double local = organized ? organized->stage_ms[stageIndex("local_surface")] : kNaN;
  Ratios r;
  r.size = size;
  r.reference = over(total("kdtree reference"), total("organized"));
  r.naive = over(total("naive PCL"), total("organized"));
  r.covariance = over(local, total("IntegralImage COVARIANCE_MATRIX"));
  r.gradient = over(local, total("IntegralImage AVERAGE_3D_GRADIENT"));
  r.floor = over(total("organized"), total("floor (read depth, write label)"));
  r.lattice = over(total("organized"), total("lattice"));
  r.box = over(total("organized"), total("box"));
  r.decimated = over(total("organized"), total("box, decimation 2"));
  r.realtime = over(total("organized"), total("realtime"));
  r.voxel = over(total("kdtree reference"), total("voxel"));
  return r;
}

void printTables(std::ostream& out, const Settings& settings, const std::vector<FrameFacts>& facts,
                 const std::vector<Row>& rows) {
  out << "input: " << settings.input << " (real frame " << settings.input_size.text()
      << ", resampled as a pinhole depth image)\n"
      << "machine: " << cpuModel() << ", " << std::thread::hardware_concurrency()
      << " logical cores, load average " << loadAverage()
      << " at the end; single-threaded unless a row names its frame_threads\n"
      << "median over " << settings.repeat << " frames (kdtree reference "
      << settings.reference_repeat << ", naive PCL 1) after one warm-up frame: stages and total "
      << "in wall ms, cpu = thread CPU ms, Mpts/s = valid points / total, other = wall time "
      << "outside the stage laps; heap per frame (worst timed frame): peak above the level "
      << "before the frame and allocations; heap held = buffers kept after the warm-up\n\n";

  out << "| size | points | valid | base ground | exact pass | labels organized != kdtree | "
         "labels lattice != organized | labels box != organized | labels box, decimation 2 != "
         "organized | labels realtime != organized | fx | fy | cx | cy |\n"
         "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const FrameFacts& f : facts) {
    const auto& d = f.frame->depth;
    out << "| " << f.frame->size.text() << (f.frame->real ? " (real)" : "") << " | "
        << f.frame->camera->size() << " | " << f.valid << " | " << f.base_ground << " | " << f.exact
        << " | " << (f.labels_differing ? std::to_string(*f.labels_differing) : std::string("-"))
        << " | " << f.lattice_differing << " | " << f.box_differing << " | "
        << f.decimated_differing << " | " << f.realtime_differing << " | " << number(d.fx) << " | "
        << number(d.fy) << " | " << number(d.cx) << " | " << number(d.cy) << " |\n";
  }

  out << "\n| size | path | frames |";
  for (const char* stage : kStages) out << ' ' << stage << " |";
  out << " other | total ms | cpu ms | Mpts/s | peak heap/frame | allocs/frame | heap held "
         "|\n|---|---|---|";
  for (std::size_t k = 0; k < kStages.size() + 7; ++k) out << "---|";
  out << '\n';
  for (const Row& row : rows) {
    out << "| " << row.size << " | " << row.path << " | " << row.frames << " |";
    for (const double ms : row.stage_ms) out << ' ' << number(ms) << " |";
    out << ' ' << number(row.other_ms) << " | " << number(row.total_ms) << " | "
        << number(row.cpu_ms) << " | " << number(row.points_per_second * 1e-6) << " | "
        << bytes(row.peak_bytes) << " | "
        << (tools::heapCountingActive() ? std::to_string(row.allocations) : "n/a") << " | "
        << bytes(row.held_bytes) << " |\n";
  }

  out << "\n| size | kdtree reference / organized | naive PCL / organized | organized "
         "local_surface / IntegralImage COVARIANCE_MATRIX | organized local_surface / "
         "IntegralImage AVERAGE_3D_GRADIENT | organized / floor | organized / lattice | "
         "organized / box | organized / box, decimation 2 | organized / realtime | kdtree "
         "reference / voxel |\n|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const FrameFacts& f : facts) {
    const Ratios r = ratiosOf(rows, f.frame->size.text());
    out << "| " << r.size << " | " << times(r.reference) << " | " << times(r.naive) << " | "
        << times(r.covariance) << " | " << times(r.gradient) << " | " << times(r.floor) << " | "
        << times(r.lattice) << " | " << times(r.box) << " | " << times(r.decimated) << " | "
        << times(r.realtime) << " | " << times(r.voxel) << " |\n";
  }
}

nlohmann::ordered_json finite(double value) {
  return std::isnan(value) ? nlohmann::ordered_json() : nlohmann::ordered_json(value);
}

void printJson(std::ostream& out, const Settings& settings, const std::vector<FrameFacts>& facts,
               const std::vector<Row>& rows) {
  nlohmann::ordered_json json;
  json["input"] = settings.input;
  json["input_size"] = settings.input_size.text();
  json["cpu"] = cpuModel();
  json["logical_cores"] = std::thread::hardware_concurrency();
  json["load_average"] = loadAverage();
  json["threads"] = 1;
  json["repeat"] = settings.repeat;
  json["reference_repeat"] = settings.reference_repeat;
  json["heap_counting"] = tools::heapCountingActive();
  json["frames"] = nlohmann::ordered_json::array();
  for (const FrameFacts& f : facts) {
    const auto& d = f.frame->depth;
    json["frames"].push_back(
        {{"size", f.frame->size.text()},
         {"real", f.frame->real},
         {"points", f.frame->camera->size()},
         {"valid_points", f.valid},
         {"base_ground_points", f.base_ground},
         {"exact_points", f.exact},
         {"labels_differing", f.labels_differing ? nlohmann::ordered_json(*f.labels_differing)
                                                 : nlohmann::ordered_json()},
         {"lattice_labels_differing", f.lattice_differing},
         {"box_labels_differing", f.box_differing},
         {"box_decimation_2_labels_differing", f.decimated_differing},
         {"realtime_labels_differing", f.realtime_differing},
         {"intrinsics", {{"fx", d.fx}, {"fy", d.fy}, {"cx", d.cx}, {"cy", d.cy}}}});
  }
  json["rows"] = nlohmann::ordered_json::array();
  for (const Row& row : rows) {
    nlohmann::ordered_json stages = nlohmann::ordered_json::object();
    for (std::size_t k = 0; k < kStages.size(); ++k)
      if (!std::isnan(row.stage_ms[k])) stages[kStages[k]] = row.stage_ms[k];
    json["rows"].push_back({{"size", row.size},
                            {"path", row.path},
                            {"frames", row.frames},
                            {"median_stage_ms", stages},
                            {"median_other_ms", finite(row.other_ms)},
                            {"median_total_ms", row.total_ms},
                            {"median_cpu_ms", row.cpu_ms},
                            {"points_per_second", row.points_per_second},
                            {"peak_heap_bytes_per_frame", row.peak_bytes},
                            {"allocations_per_frame", row.allocations},
                            {"heap_held_bytes", row.held_bytes}});
  }
  json["ratios"] = nlohmann::ordered_json::array();
  for (const FrameFacts& f : facts) {
    const Ratios r = ratiosOf(rows, f.frame->size.text());
    json["ratios"].push_back(
        {{"size", r.size},
         {"kdtree_reference_over_organized", finite(r.reference)},
         {"naive_pcl_over_organized", finite(r.naive)},
         {"local_surface_over_integral_covariance", finite(r.covariance)},
         {"local_surface_over_integral_average_3d_gradient", finite(r.gradient)},
         {"organized_over_floor", finite(r.floor)},
         {"organized_over_lattice", finite(r.lattice)},
         {"organized_over_box", finite(r.box)},
         {"organized_over_box_decimation_2", finite(r.decimated)},
         {"organized_over_realtime", finite(r.realtime)},
         {"kdtree_reference_over_voxel", finite(r.voxel)}});
  }
  out << json.dump(2) << std::endl;
}

// ---- command line ---------------------------------------------------------------------

std::vector<tools::OptionSpec> options() {
  std::vector<tools::OptionSpec> list = {
      {"-h", "", "print this help", ""},
      {"-input", "F.pcd", "organized frame in the camera's optical frame", "data/mosd/learn0.pcd"},
      {"-sizes", "WxH,...", "resolutions to resample the frame to",
       "424x240,640x480,848x480,1280x720"},
      {"-repeat", "N", "timed frames per row (organized, integral images, floor)", "15"},
      {"-reference_repeat", "N", "timed frames of the kd-tree reference row (seconds each)", "1"},
      {"-skip_slow", "", "skip the kd-tree reference and naive PCL rows", ""},
      {"-greenhouse", "",
       "add organized, lattice, box and box with decimation 2 rows on a simulated 848x480 "
       "greenhouse frame of each trajectory",
       ""},
      {"-json", "", "print the measurements as one JSON object instead of the tables", ""},
  };
  list = tools::join(list, tools::extrinsicsOptions());
  // -search is what the rows vary, so it is not an option here.
  for (const auto& option : tools::parameterOptions())
    if (option.name != "-search") list.push_back(option);
  return list;
}

bool parseSizes(const std::string& text, std::vector<Size>& sizes, std::string& error) {
  sizes.clear();
  std::stringstream list(text);
  std::string item;
  while (std::getline(list, item, ',')) {
    const auto x = item.find('x');
    double w = 0.0, h = 0.0;
    if (x == std::string::npos || !gs::parseNumber(item.substr(0, x), w) ||
        !gs::parseNumber(item.substr(x + 1), h) || w != std::floor(w) || h != std::floor(h) ||
        w < 16.0 || h < 16.0 || w > 8192.0 || h > 8192.0) {
      error = "-sizes: '" + item + "' is not WxH with whole sides from 16 to 8192";
      return false;
    }
    sizes.push_back({static_cast<int>(w), static_cast<int>(h)});
  }
  if (sizes.empty() || text.back() == ',') {
    error = "-sizes: '" + text + "' is not a list WxH,WxH,...";
    return false;
  }
  return true;
}

/// The input in the camera frame and its mount: from the extrinsics options; for the
/// bundled frame without them, its calibrated line; for a cloud this project wrote (base_link,
/// camera pose in the VIEWPOINT), back into the camera frame.
bool loadInput(const tools::Arguments& arguments, Settings& settings, Cloud& camera,
               std::string& error) {
  tools::ExtrinsicsSource source;
  if (!tools::parseExtrinsicsOptions(arguments, source, error)) return false;
  const bool given = source.fixed || source.use_table;
  if (!arguments.has("-input") && !given) {
    if (!gs::loadExtrinsicsTable(kDefaultExtrinsics, source.table, error)) return false;
    source.use_table = true;
  }
  tools::Frame frame;
  if (!tools::loadFrame(settings.input, frame, error, false)) return false;
  std::optional<gs::Extrinsics> extrinsics;
  if (!source.lookup(settings.input, extrinsics, error)) return false;
  camera = *frame.cloud;
  if (extrinsics) {
    settings.mount = extrinsics->cast<float>();
  } else if (const auto pose = tools::viewpointPose(frame.pcd)) {
    const Eigen::Isometry3f to_camera = pose->inverse();
    for (auto& p : camera) p.getVector3fMap() = to_camera * p.getVector3fMap();
    settings.mount = *pose;
  } else {
    std::cerr << kTool << ": no extrinsics: the camera frame is taken as base_link" << std::endl;
  }
  return true;
}

int run(int argc, char** argv) {
  const auto option_list = options();
  const tools::Arguments arguments(argc, argv);
  if (arguments.has("-h")) {
    tools::printHelp(std::cout, kTool, "[options]",
                     "Benchmarks GreenSeg on one real organized frame resampled to sensor\n"
                     "resolutions: per stage and total median ms per frame, points per second\n"
                     "and heap per frame, single-threaded, for the organized path, the kd-tree\n"
                     "reference, the naive PCL composition, PCL's integral-image normals and\n"
                     "a floor (one depth read and one label write per pixel); -frame_threads N\n"
                     "adds an organized row with N threads a frame (its labels checked equal).",
                     option_list);
    return 0;
  }
  std::vector<std::string> positional;
  std::string error;
  if (!tools::checkArguments(argc, argv, option_list, positional, error))
    return tools::fail(kTool, error);
  if (!positional.empty())
    return tools::fail(kTool, "unexpected argument " + positional.front() + " (see -h)");

  Settings settings;
  settings.input = arguments.value("-input").value_or(kDefaultInput);
  settings.skip_slow = arguments.has("-skip_slow");
  settings.greenhouse = arguments.has("-greenhouse");
  settings.json = arguments.has("-json");
  if (!parseSizes(arguments.value("-sizes").value_or("424x240,640x480,848x480,1280x720"),
                  settings.sizes, error) ||
      !tools::parseCount(arguments, "-repeat", 1, 100000, settings.repeat, error) ||
      !tools::parseCount(arguments, "-reference_repeat", 1, 100000, settings.reference_repeat,
                         error) ||
      !tools::parseParameterOptions(arguments, settings.parameters, error))
    return tools::fail(kTool, error);
  // Every row single-threaded; -frame_threads adds one organized row with that many.
  settings.frame_threads = settings.parameters.frame_threads;
  settings.parameters.frame_threads = 1;

  Cloud real;
  tools::PinholeDepth real_depth;
  if (!loadInput(arguments, settings, real, error)) return tools::fail(kTool, error);
  if (!tools::toPinholeDepth(real, real_depth, error))
    return tools::fail(kTool, settings.input + ": " + error);
  settings.input_size = {real_depth.width, real_depth.height};

  std::vector<SizedFrame> frames(settings.sizes.size());
  for (std::size_t k = 0; k < frames.size(); ++k) {
    SizedFrame& f = frames[k];
    f.size = settings.sizes[k];
    f.real = f.size.width == real_depth.width && f.size.height == real_depth.height;
    // The input's own size keeps the real points, not their pinhole re-projection.
    f.depth = f.real ? real_depth : tools::resizeNearest(real_depth, f.size.width, f.size.height);
    if (f.real)
      *f.camera = real;
    else
      tools::backProject(f.depth, *f.camera);
  }

  std::vector<FrameFacts> facts;
  std::vector<Row> rows;
  for (SizedFrame& frame : frames) {
    const Size& size = frame.size;
    FrameFacts fact;
    fact.frame = &frame;
    gs::GreenSegResult organized;
    progress(size, "organized", settings.repeat);
    Row row = pipelineRow(settings, frame, gs::SearchMethod::kOrganized, gs::Method::kGreenSeg,
                          settings.repeat, organized);
    fact.valid = organized.valid_points;
    fact.base_ground = organized.base_ground_points;
    fact.exact = organized.exact_points;
    std::vector<Row> size_rows;
    size_rows.push_back(floorRow(settings, frame, settings.repeat, fact.valid));
    size_rows.push_back(row);
    if (settings.frame_threads != 1) {
      progress(size, "organized, frame_threads " + std::to_string(settings.frame_threads),
               settings.repeat);
      gs::GreenSegResult threaded;
      size_rows.push_back(pipelineRow(settings, frame, gs::SearchMethod::kOrganized,
                                      gs::Method::kGreenSeg, settings.repeat, threaded,
                                      settings.frame_threads));
      if (labelsDiffering(threaded, organized) != 0)
        throw std::runtime_error(size.text() + ": frame_threads " +
                                 std::to_string(settings.frame_threads) +
                                 " labelled a point differently");
    }
    progress(size, "lattice", settings.repeat);
    gs::GreenSegResult lattice;
    size_rows.push_back(pipelineRow(settings, frame, gs::SearchMethod::kLattice,
                                    gs::Method::kGreenSeg, settings.repeat, lattice));
    fact.lattice_differing = labelsDiffering(lattice, organized);
    progress(size, "box", settings.repeat);
    gs::GreenSegResult box;
    size_rows.push_back(pipelineRow(settings, frame, gs::SearchMethod::kBox, gs::Method::kGreenSeg,
                                    settings.repeat, box));
    fact.box_differing = labelsDiffering(box, organized);
    progress(size, "box, decimation 2", settings.repeat);
    gs::GreenSegResult decimated;
    size_rows.push_back(pipelineRow(settings, frame, gs::SearchMethod::kBox, gs::Method::kGreenSeg,
                                    settings.repeat, decimated, 1, 2));
    fact.decimated_differing = labelsDiffering(decimated, organized);
    progress(size, "realtime", settings.repeat);
    gs::GreenSegResult real_time;
    size_rows.push_back(realTimeRow(settings, frame, settings.repeat, real_time));
    fact.realtime_differing = labelsDiffering(real_time, organized);
    progress(size, "voxel", settings.repeat);
    gs::GreenSegResult voxel;
    size_rows.push_back(pipelineRow(settings, frame, gs::SearchMethod::kVoxel,
                                    gs::Method::kGreenSeg, settings.repeat, voxel));
    progress(size, "IntegralImageNormalEstimation", settings.repeat);
    size_rows.push_back(integralRow(frame, IntegralNormals::COVARIANCE_MATRIX,
                                    "IntegralImage COVARIANCE_MATRIX", settings.repeat,
                                    fact.valid));
    size_rows.push_back(integralRow(frame, IntegralNormals::AVERAGE_3D_GRADIENT,
                                    "IntegralImage AVERAGE_3D_GRADIENT", settings.repeat,
                                    fact.valid));
    if (!settings.skip_slow) {
      progress(size, "kdtree reference", settings.reference_repeat);
      gs::GreenSegResult reference;
      size_rows.push_back(pipelineRow(settings, frame, gs::SearchMethod::kKdTree, gs::Method::kBase,
                                      settings.reference_repeat, reference));
      fact.labels_differing = labelsDiffering(reference, organized);
      progress(size, "naive PCL composition", 1);
      size_rows.push_back(naiveRow(settings, frame, fact.valid));
    }
    for (Row& r : size_rows) {
      r.size = size.text();
      rows.push_back(std::move(r));
    }
    facts.push_back(fact);
  }
  if (settings.greenhouse) greenhouseRows(settings, rows);
  if (settings.json)
    printJson(std::cout, settings, facts, rows);
  else
    printTables(std::cout, settings, facts, rows);
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return tools::runTool(kTool, argc, argv, run); }
