#include "pcl_greenseg/sim/simulation.h"

#include <future>
#include <stdexcept>

#include "pcl_greenseg/sim/greenhouse_builder.h"
#include "pcl_greenseg/sim/simulation_writer.h"

namespace pcl_greenseg::sim {

namespace {
SolarScenario scenarioOrThrow(int hour) {
  const auto scenario = SolarScenario::fromHour(hour);
  if (!scenario)
    throw std::invalid_argument("solar hour " + std::to_string(hour) + " is not 8, 10, 12 or 14");
  return *scenario;
}
}  // namespace

Simulation::Simulation(const SceneDescription& scene, const SimulationOptions& options)
    : scene_(scene),
      options_(options),
      world_(buildWorld(scene)),
      trajectory_(scene, world_.terrain(), options.trajectory, options.seed),
      mount_(D435Model::mount(scene)),
      solar_(scenarioOrThrow(options.solar_hour)),
      renderer_(scene, D435Model::intrinsics(options.resolution)) {}

void Simulation::renderFrame(std::size_t index, pcl::PointCloud<pcl::PointXYZL>& cloud,
                             FrameStats* stats) const {
  const Eigen::Isometry3d camera = cameraPose(index);
  const ArtefactStrength strength = solar_.strength(camera.linear().col(2));
  renderer_.render(world_, camera, strength, options_.seed, index, cloud, stats);
}

bool Simulation::run(const std::string& folder, std::string& error,
                     const std::function<void(std::size_t, const FrameStats&)>& progress) const {
  SimulationWriter writer;
  if (!writer.open(folder, scene_, intrinsics(), mount_, error)) return false;
  // Frame i is written on a second thread while frame i + 1 renders (two clouds in turn);
  // rendering itself stays single-threaded, and one write at a time keeps the order.
  pcl::PointCloud<pcl::PointXYZL> clouds[2];
  std::future<bool> pending;
  std::string write_error;
  for (std::size_t i = 0; i < options_.frames; ++i) {
    FrameStats stats;
    pcl::PointCloud<pcl::PointXYZL>& cloud = clouds[i % 2];
    renderFrame(i, cloud, &stats);
    if (pending.valid() && !pending.get()) {
      error = write_error;
      return false;
    }
    pending = std::async(std::launch::async, [this, &writer, &cloud, &write_error, i] {
      return writer.writeFrame(i, time(i), cloud, cameraPose(i), basePose(i), write_error);
    });
    if (progress) progress(i, stats);
  }
  if (pending.valid() && !pending.get()) {
    error = write_error;
    return false;
  }
  return writer.finish(error);
}

}  // namespace pcl_greenseg::sim
