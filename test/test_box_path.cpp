// The box path (-search box, issue 18) on ray-cast depth images: depth-gated box sums
// instead of spheres. Its contract is agreement with the exact organized path and with
// the truth, measured here on built scenes and in docs/box.md on every real frame.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <stdexcept>

#include <pcl/common/transforms.h>
#include <pcl/point_types.h>
#include <Eigen/Eigenvalues>

#include "pcl_greenseg/common/labels.h"
#include "pcl_greenseg/features/box_local_surface_estimation.h"
#include "pcl_greenseg/features/organized_projection.h"
#include "pcl_greenseg/filters/curvature_filter.h"
#include "pcl_greenseg/filters/normal_consistency_filter.h"
#include "pcl_greenseg/io/extrinsics.h"
#include "pcl_greenseg/segmentation/greenseg_pipeline.h"
#include "ray_cast_scene.h"
#include "two_box_scene.h"

namespace pcl_greenseg::test {
namespace {

using namespace two_box;  // NOLINT(google-build-using-namespace): the shared scene

struct Estimate {
  pcl::PointCloud<pcl::Normal> normals;
  std::vector<std::uint32_t> counts;
  pcl::IndicesPtr valid = pcl::make_shared<pcl::Indices>();
  pcl::PointCloud<pcl::PointXYZL>::Ptr cloud = pcl::make_shared<Cloud>();
};

/// The box estimator on the base_link cloud of `camera` (into e), the plane z = 0, not run.
void prepare(const Cloud& camera, Estimate& e, BoxLocalSurfaceEstimation<pcl::PointXYZL>& box) {
  pcl::transformPointCloud(camera, *e.cloud, kMount);
  for (std::size_t i = 0; i < e.cloud->size(); ++i)
    if (std::isfinite((*e.cloud)[i].z)) e.valid->push_back(static_cast<pcl::index_t>(i));
  OrganizedProjection projection;
  EXPECT_TRUE(projection.fit(*e.cloud, *e.valid, kMount));
  box.setInputCloud(e.cloud);
  box.setIndices(e.valid);
  box.setSurfaceIndices(e.valid);
  box.setRadiusSearch(0.05);
  box.setProjection(projection);
  box.setGroundPlane(GroundPlane());
}

/// The box estimator alone on the base_link cloud of `camera`, the plane z = 0 (or z =
/// plane_z). A gate so tight that every point lies beyond it and no boxes below the plane:
/// every point takes its sphere.
Estimate estimate(const Cloud& camera, int sphere_step = 2, int sphere_samples = 12,
                  unsigned int threads = 1, float raised_height = 0.0F, float gate = 0.0F,
                  bool below_boxes = true, float plane_z = 0.0F) {
  Estimate e;
  BoxLocalSurfaceEstimation<pcl::PointXYZL> box;
  prepare(camera, e, box);
  GroundPlane plane;
  plane.d = -plane_z;
  box.setGroundPlane(plane);
  box.setBelowPlaneBoxes(below_boxes);
  box.setSphereStep(sphere_step);
  box.setSphereSamples(sphere_samples);
  box.setNumberOfThreads(threads);
  box.setRaisedHeight(raised_height);
  box.setDepthGate(gate);
  box.computeAligned(e.normals, &e.counts);
  return e;
}

TEST(BoxLocalSurfaceEstimation, AFloorGetsItsNormalAndTheDisksCount) {
  // A bare floor without noise: the normal is the floor's, kappa 0 and |N_i| the disk's
  // points, pi r^2 times the floor's sample density, whatever the box's shape.
  const Cloud camera = renderFloor();
  const Estimate e = estimate(camera);
  ASSERT_EQ(e.normals.size(), e.cloud->size());
  EXPECT_EQ(e.normals.width, e.cloud->width);
  EXPECT_EQ(e.normals.height, e.cloud->height);
  std::size_t checked = 0, close = 0;
  for (const auto i : *e.valid) {
    const pcl::PointXYZL& p = (*e.cloud)[i];
    const float ground_range = std::hypot(p.x, p.y);
    const int u = i % kWidth, v = i / kWidth;
    if (ground_range < 0.6F || ground_range > 2.5F || u < 30 || u >= kWidth - 30 || v < 20 ||
        v >= kHeight - 20)
      continue;  // boxes inside the image, not grazing
    ASSERT_TRUE(std::isfinite(e.normals[i].normal_z)) << i;
    EXPECT_GT(e.normals[i].normal_z, 0.9999F) << i;
    EXPECT_LT(e.normals[i].curvature, 1e-4F) << i;
    const Eigen::Vector3f c = kMount.inverse() * p.getVector3fMap();
    const float pixel = c.z() / kF;
    const float cos_incidence = std::abs(c.normalized().dot(kMount.linear().transpose().col(2)));
    const float disk = 3.14159265F * 0.05F * 0.05F * cos_incidence / (pixel * pixel);
    EXPECT_NEAR(static_cast<float>(e.counts[i]), disk, 0.25F * disk) << i;
    close += std::abs(static_cast<float>(e.counts[i]) - disk) <= 0.1F * disk ? 1 : 0;
    ++checked;
  }
  EXPECT_GT(checked, 15000U);
  EXPECT_GT(close, checked * 85 / 100);  // the rest: boxes quantized to 2 x 2 pixel cells
}

TEST(BoxLocalSurfaceEstimation, ANoisyFloorHasTheSpheresKappa) {
  // Depth noise: kappa of a box is rescaled to the disk's spread, so it is the exact
  // sphere's kappa (here the covariance of the points within r, computed directly) within
  // the sampling's own scatter.
  const Cloud camera =
      renderDepth(PinholeImage{kWidth, kHeight, kF, kCx, kCy}, kMount, {}, {}, 0.004F);
  const Estimate e = estimate(camera);
  double ratio_sum = 0.0;
  int samples = 0;
  for (int v = 60; v < kHeight - 40; v += 20) {
    for (int u = 60; u < kWidth - 60; u += 20) {
      const std::size_t i = static_cast<std::size_t>(v) * kWidth + u;
      const Eigen::Vector3f p = (*e.cloud)[i].getVector3fMap();
      if (!p.allFinite()) continue;
      Eigen::Vector3d mean = Eigen::Vector3d::Zero();
      Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
      int n = 0;
      for (const auto j : *e.valid) {
        const Eigen::Vector3f q = (*e.cloud)[j].getVector3fMap();
        if ((q - p).squaredNorm() > 0.05F * 0.05F) continue;
        mean += q.cast<double>();
        second += q.cast<double>() * q.cast<double>().transpose();
        ++n;
      }
      mean /= n;
      const Eigen::Matrix3d covariance = second / n - mean * mean.transpose();
      const Eigen::Vector3d eigen =
          Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(covariance).eigenvalues();
      const double kappa = eigen(0) / eigen.sum();
      ASSERT_TRUE(std::isfinite(e.normals[i].curvature)) << u << ' ' << v;
      ratio_sum += e.normals[i].curvature / kappa;
      ++samples;
    }
  }
  ASSERT_GT(samples, 30);
  EXPECT_NEAR(ratio_sum / samples, 1.0, 0.15);
}

TEST(BoxLocalSurfaceEstimation, TheSameOutputOnAnyNumberOfThreads) {
  // Runs of whole cell rows: every cell's box is that of its first pixel either way.
  const Cloud camera = renderBoxes(0.002F);
  const Estimate one = estimate(camera);
  for (const unsigned int threads : {2U, 3U, 7U}) {
    const Estimate many = estimate(camera, 2, 12, threads);
    ASSERT_EQ(many.counts, one.counts) << threads;
    std::size_t differing = 0, finite = 0;
    for (std::size_t i = 0; i < one.normals.size(); ++i) {
      finite += std::isfinite(one.normals[i].curvature);
      differing += std::memcmp(&one.normals[i], &many.normals[i], sizeof(pcl::Normal)) != 0;
    }
    EXPECT_GT(finite, 10000U);
    EXPECT_EQ(differing, 0U) << threads;
  }
}

TEST(BoxLocalSurfaceEstimation, APointBeyondTheGateTakesItsSphere) {
  // The tall box's face from 6 to 12 cm up: beyond the gate along its rays (the camera
  // looks 45 degrees down). With a sphere step of 1 its |N_i|, normal and kappa are those of
  // Eq. 10's sphere computed directly; with the default step of 2, |N_i| within 15 %. With
  // at most 2 samples from the centre to the window's edge (half widths of 5-6 pixels
  // here: rows at step 3, columns at 2), the count is a multiple of twice the step and still
  // within 35 %.
  const Cloud camera = renderBoxes(0.0F);
  const Estimate every = estimate(camera, 1, 0), sampled = estimate(camera, 2);
  const Estimate coarse = estimate(camera, 2, 2);
  OrganizedProjection projection;
  ASSERT_TRUE(projection.fit(*every.cloud, *every.valid, kMount));
  int samples = 0;
  for (const auto i : *every.valid) {
    const Eigen::Vector3f p = (*every.cloud)[i].getVector3fMap();
    if (!(p.x() < 1.001F && std::abs(p.y()) < 0.05F && p.z() > 0.06F && p.z() < 0.12F)) continue;
    if (i % 7 != 0) continue;  // a sample of the face
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
    std::uint32_t n = 0;
    for (const auto j : *every.valid) {
      const Eigen::Vector3f q = (*every.cloud)[j].getVector3fMap();
      if (!((q - p).squaredNorm() < 0.05F * 0.05F)) continue;
      mean += q.cast<double>();
      second += q.cast<double>() * q.cast<double>().transpose();
      ++n;
    }
    mean /= n;
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(second / n -
                                                                mean * mean.transpose());
    const Eigen::Vector3d normal = solver.eigenvectors().col(0);
    ASSERT_EQ(every.counts[i], n);
    EXPECT_NEAR(every.normals[i].curvature, solver.eigenvalues()(0) / solver.eigenvalues().sum(),
                1e-4);
    EXPECT_GT(std::abs(normal.dot(every.normals[i].getNormalVector3fMap().cast<double>())), 0.9999);
    EXPECT_NEAR(static_cast<double>(sampled.counts[i]), n, 0.15 * n);
    int half_u = 0, half_v = 0;
    projection.window(p, 0.05F, half_u, half_v);
    const auto step = static_cast<std::uint32_t>(std::max(2, (std::max(half_u, half_v) + 1) / 2));
    EXPECT_GT(step, 2U);
    EXPECT_EQ(coarse.counts[i] % (2 * step), 0U) << coarse.counts[i] << " at step " << step;
    EXPECT_NEAR(static_cast<double>(coarse.counts[i]), n, 0.35 * n);  // of some 36 samples
    EXPECT_GT(std::abs(normal.dot(coarse.normals[i].getNormalVector3fMap().cast<double>())), 0.99);
    ++samples;
  }
  EXPECT_GT(samples, 20);
}

TEST(BoxLocalSurfaceEstimation, APointAboveTheRaisedHeightTakesItsOwnSphere) {
  // With setRaisedHeight(1 cm), the points more than 1 cm up get what a gate so tight that
  // every point takes its sphere gives them; the others, in 2 x 2 cells without such a
  // point (whose box stays centred where it was), what they got without it.
  const Cloud camera = renderBoxes(0.002F);
  const Estimate plain = estimate(camera), raised = estimate(camera, 2, 12, 1, 0.01F);
  const Estimate spheres = estimate(camera, 2, 12, 1, 0.0F, 1e-6F, false);
  const auto isRaised = [&](std::size_t i) {
    return std::isfinite((*plain.cloud)[i].z) && (*plain.cloud)[i].z > 0.01F;
  };
  const auto cellHasRaised = [&](std::size_t i) {
    const auto width = static_cast<std::size_t>(kWidth), height = static_cast<std::size_t>(kHeight);
    const std::size_t u = i % width / 2 * 2, v = i / width / 2 * 2;
    for (std::size_t dv = 0; dv < 2; ++dv)
      for (std::size_t du = 0; du < 2; ++du)
        if (u + du < width && v + dv < height && isRaised((v + dv) * width + u + du)) return true;
    return false;
  };
  std::size_t above = 0, changed = 0;
  for (const auto i : *plain.valid) {
    const bool is_raised = isRaised(i);
    if (!is_raised && cellHasRaised(i)) continue;
    const Estimate& expected = is_raised ? spheres : plain;
    ASSERT_EQ(raised.counts[i], expected.counts[i]) << "pixel " << i;
    // Bit for bit (NaN included), the normal and kappa only: pcl::Normal's padding is not set.
    const pcl::Normal &a = raised.normals[i], &b = expected.normals[i];
    ASSERT_EQ(std::memcmp(a.normal, b.normal, 3 * sizeof(float)), 0) << "pixel " << i;
    ASSERT_EQ(std::memcmp(&a.curvature, &b.curvature, sizeof(float)), 0) << "pixel " << i;
    above += is_raised ? 1 : 0;
    changed += raised.counts[i] != plain.counts[i] ? 1 : 0;
  }
  EXPECT_GT(above, 1000U);
  EXPECT_GT(changed, 100U);  // the box tops took their cells' boxes without it
}

/// Normal and kappa bit for bit (NaN included); pcl::Normal's padding is not set.
bool sameNormal(const pcl::Normal& a, const pcl::Normal& b) {
  return std::memcmp(a.normal, b.normal, 3 * sizeof(float)) == 0 &&
         std::memcmp(&a.curvature, &b.curvature, sizeof(float)) == 0;
}

TEST(BoxLocalSurfaceEstimation, AFloorBelowThePlaneTakesBoxesAmongItsLike) {
  // The estimator given the plane z = 0.1: the floor lies 10 cm below it, beyond the gate
  // along every ray. With boxes below the plane its points get, bit for bit, what they get
  // when the plane is the floor's own (the same points in the same boxes); without, every
  // point its sampled sphere, as when the floor lies 10 cm above the plane.
  const Cloud camera = renderFloor();
  const Estimate on = estimate(camera), below = estimate(camera, 2, 12, 1, 0.0F, 0.0F, true, 0.1F);
  const Estimate no_boxes = estimate(camera, 2, 12, 1, 0.0F, 0.0F, false, 0.1F);
  const Estimate spheres = estimate(camera, 2, 12, 1, 0.0F, 0.0F, true, -0.1F);
  std::size_t boxes_differ = 0;
  for (const auto i : *on.valid) {
    ASSERT_EQ(below.counts[i], on.counts[i]) << "pixel " << i;
    ASSERT_TRUE(sameNormal(below.normals[i], on.normals[i])) << "pixel " << i;
    ASSERT_EQ(no_boxes.counts[i], spheres.counts[i]) << "pixel " << i;
    ASSERT_TRUE(sameNormal(no_boxes.normals[i], spheres.normals[i])) << "pixel " << i;
    boxes_differ += on.counts[i] != spheres.counts[i] ? 1 : 0;
  }
  EXPECT_GT(on.valid->size(), 20000U);
  EXPECT_GT(boxes_differ, on.valid->size() / 2);  // boxes and spheres count differently
}

TEST(BoxLocalSurfaceEstimation, ABoxBelowThePlaneCountsEveryPointOfTheBox) {
  // Every odd row of the floor pushed 1 cm back along its rays: beyond a 5 mm gate, below
  // the plane. Those points take boxes among their like, and their |N_i| counts every
  // point of the box (the even rows within the gate too): the bare floor's within 10 %,
  // not half of it. Their normal is the floor's.
  Cloud camera = renderFloor();
  for (std::size_t v = 1; v < camera.height; v += 2) {
    for (std::size_t u = 0; u < camera.width; ++u) {
      auto& p = camera[v * camera.width + u];
      if (std::isfinite(p.z)) p.getVector3fMap() *= 1.0F + 0.01F / p.getVector3fMap().norm();
    }
  }
  const Estimate bare = estimate(renderFloor()), split = estimate(camera, 2, 12, 1, 0.0F, 0.005F);
  std::size_t checked = 0;
  for (const auto i : *split.valid) {
    const int u = static_cast<int>(i) % kWidth, v = static_cast<int>(i) / kWidth;
    const float ground_range = std::hypot((*bare.cloud)[i].x, (*bare.cloud)[i].y);
    if (v % 2 == 0 || ground_range < 0.6F || ground_range > 2.5F || u < 30 || u >= kWidth - 30 ||
        v < 20 || v >= kHeight - 20)
      continue;
    ASSERT_LT((*split.cloud)[i].z, -0.003F) << "pixel " << i;  // below, beyond the gate
    const auto expected = static_cast<float>(bare.counts[i]);
    EXPECT_NEAR(static_cast<float>(split.counts[i]), expected, 0.1F * expected) << "pixel " << i;
    EXPECT_GT(split.normals[i].normal_z, 0.999F) << "pixel " << i;
    ++checked;
  }
  EXPECT_GT(checked, 5000U);
}

TEST(BoxLocalSurfaceEstimation, AWideBoxStandsForItsBlock) {
  // With setWideBoxShare(8) (the default) a box at least 8 pixels from its centre to each
  // edge serves its whole 4 x 4 pixel block: every point's answer is, bit for bit, the
  // answer of a pixel of its block without sharing, fewer boxes are computed, and near the
  // camera many points take another pixel's box. With 0 nothing is shared.
  const Cloud camera = renderBoxes(0.002F);
  const auto run = [&](float share, Estimate& e, std::size_t& boxes) {
    BoxLocalSurfaceEstimation<pcl::PointXYZL> box;
    prepare(camera, e, box);
    box.setWideBoxShare(share);
    box.computeAligned(e.normals, &e.counts);
    boxes = box.getBoxCount();
  };
  Estimate shared, own, off;
  std::size_t shared_boxes = 0, own_boxes = 0, off_boxes = 0;
  run(8.0F, shared, shared_boxes);
  run(0.0F, own, own_boxes);
  run(1e9F, off, off_boxes);
  std::size_t moved = 0;
  for (const auto i : *own.valid) {
    ASSERT_EQ(off.counts[i], own.counts[i]) << "pixel " << i;
    ASSERT_TRUE(sameNormal(off.normals[i], own.normals[i])) << "pixel " << i;
    if (shared.counts[i] == own.counts[i] && sameNormal(shared.normals[i], own.normals[i]))
      continue;
    const int u0 = static_cast<int>(i) % kWidth / 4 * 4, v0 = static_cast<int>(i) / kWidth / 4 * 4;
    bool found = false;
    for (int v = v0; v < std::min(v0 + 4, kHeight) && !found; ++v)
      for (int u = u0; u < std::min(u0 + 4, kWidth) && !found; ++u) {
        const std::size_t j = static_cast<std::size_t>(v) * kWidth + u;
        found = shared.counts[i] == own.counts[j] && sameNormal(shared.normals[i], own.normals[j]);
      }
    ASSERT_TRUE(found) << "pixel " << i << ": no pixel of its block has its answer";
    ++moved;
  }
  EXPECT_GT(moved, 1000U);
  EXPECT_LT(shared_boxes, own_boxes * 9 / 10);  // near the camera; far boxes are narrow
  EXPECT_EQ(off_boxes, own_boxes);
}

TEST(BoxLocalSurfaceEstimation, ReusedOutputsHoldNothingOfTheLastFrame) {
  // The pipeline reuses its normals frame after frame: a second compute over every third
  // point leaves the other points with no normal and count 0, and gives the third points
  // what a compute over them into fresh outputs gives.
  Estimate e;
  BoxLocalSurfaceEstimation<pcl::PointXYZL> box;
  prepare(renderBoxes(0.002F), e, box);
  box.computeAligned(e.normals, &e.counts);
  auto thirds = pcl::make_shared<pcl::Indices>();
  for (std::size_t k = 0; k < e.valid->size(); k += 3) thirds->push_back((*e.valid)[k]);
  box.setIndices(thirds);
  box.computeAligned(e.normals, &e.counts);
  pcl::PointCloud<pcl::Normal> fresh;
  std::vector<std::uint32_t> fresh_counts;
  box.computeAligned(fresh, &fresh_counts);
  std::vector<std::uint8_t> is_third(e.cloud->size(), 0);
  for (const auto i : *thirds) is_third[i] = 1;
  std::size_t answered = 0;
  for (std::size_t i = 0; i < e.cloud->size(); ++i) {
    if (is_third[i]) {
      ASSERT_EQ(e.counts[i], fresh_counts[i]) << "pixel " << i;
      ASSERT_TRUE(sameNormal(e.normals[i], fresh[i])) << "pixel " << i;
      answered += std::isfinite(e.normals[i].normal_x) ? 1 : 0;
    } else {
      ASSERT_EQ(e.counts[i], 0U) << "pixel " << i;
      ASSERT_TRUE(std::isnan(e.normals[i].normal_x) && std::isnan(e.normals[i].curvature))
          << "pixel " << i;
    }
  }
  EXPECT_GT(answered, thirds->size() / 2);
}

TEST(BoxLocalSurfaceEstimation, AFaceACoarseSphereRejectsKeepsThatAnswer) {
  // With setDecisiveRejection(0.7, 0.08), a point beyond the gate above the plane (the tall
  // box's face) whose coarse sphere (rows to 2 from the centre: what setSphereSamples(2)
  // gives) has |m . n| < 0.7 or kappa > 0.08 keeps that sphere's answer bit for bit; every
  // other point gets what it gets without.
  const Cloud camera = renderBoxes(0.0F);
  const Estimate plain = estimate(camera), coarse = estimate(camera, 2, 2);
  Estimate e;
  BoxLocalSurfaceEstimation<pcl::PointXYZL> box;
  prepare(camera, e, box);
  box.setDecisiveRejection(0.7F, 0.08F);
  box.computeAligned(e.normals, &e.counts);
  const Eigen::Vector3f camera_centre = kMount.translation();
  std::size_t kept = 0;
  for (const auto i : *e.valid) {
    if (e.counts[i] == plain.counts[i] && sameNormal(e.normals[i], plain.normals[i])) continue;
    ASSERT_EQ(e.counts[i], coarse.counts[i]) << "pixel " << i;
    ASSERT_TRUE(sameNormal(e.normals[i], coarse.normals[i])) << "pixel " << i;
    const pcl::Normal& m = e.normals[i];
    EXPECT_TRUE(std::abs(m.normal_z) < 0.7F || m.curvature > 0.08F) << "pixel " << i;
    // Beyond the gate (5 cm along the ray from z = 0), above the plane.
    const Eigen::Vector3f p = (*e.cloud)[i].getVector3fMap(), ray = p - camera_centre;
    const float along = std::max(0.05F * ray.norm(), std::abs(ray.z()));
    EXPECT_GT(p.z() * ray.norm() / along, 0.05F) << "pixel " << i;
    ++kept;
  }
  EXPECT_GT(kept, 100U);
  EXPECT_GE(box.getDecisiveCount(), kept);
  EXPECT_LT(box.getDecisiveCount(), box.getSphereCount());
}

TEST(BoxLocalSurfaceEstimation, RefinedPointsTakeFinerSpheres) {
  // refineWithSpheres gives each point that took its cell's box what a gate so tight that
  // every point takes its sampled sphere gives it, each point that took a sampled sphere the
  // exact sphere (step 1, every pixel), bit for bit, and leaves every other point alone.
  const Cloud camera = renderBoxes(0.002F);
  const Estimate sampled = estimate(camera, 2, 12, 1, 0.0F, 1e-6F, false);
  const Estimate exact = estimate(camera, 1, 0, 1, 0.0F, 1e-6F, false);
  Estimate e;
  BoxLocalSurfaceEstimation<pcl::PointXYZL> box;
  prepare(camera, e, box);
  box.computeAligned(e.normals, &e.counts);
  const pcl::PointCloud<pcl::Normal> before = e.normals;
  const std::vector<std::uint32_t> counts_before = e.counts;
  const auto same = [](const pcl::Normal& a, const pcl::Normal& b) {
    return std::memcmp(a.normal, b.normal, 3 * sizeof(float)) == 0 &&
           std::memcmp(&a.curvature, &b.curvature, sizeof(float)) == 0;
  };
  pcl::Indices every_second, refined, again;
  for (std::size_t k = 0; k < e.valid->size(); k += 2) every_second.push_back((*e.valid)[k]);
  box.refineWithSpheres(every_second, e.normals, e.counts, refined);
  std::vector<std::uint8_t> is_refined(e.cloud->size(), 0);
  for (const auto i : refined) is_refined[i] = 1;
  std::size_t from_boxes = 0, from_spheres = 0;
  for (const auto i : *e.valid) {
    if (is_refined[i]) {
      // A point that took a sampled sphere has that sphere's answer bit for bit.
      const bool took_sphere =
          same(before[i], sampled.normals[i]) && counts_before[i] == sampled.counts[i];
      const Estimate& finer = took_sphere ? exact : sampled;
      (took_sphere ? from_spheres : from_boxes) += 1;
      ASSERT_EQ(e.counts[i], finer.counts[i]) << "pixel " << i;
      ASSERT_TRUE(same(e.normals[i], finer.normals[i]) ||
                  (std::isnan(e.normals[i].normal_x) && std::isnan(finer.normals[i].normal_x)))
          << "pixel " << i;
    } else {
      ASSERT_EQ(e.counts[i], counts_before[i]) << "pixel " << i;
      ASSERT_EQ(std::memcmp(e.normals[i].normal, before[i].normal, 4 * sizeof(float)), 0);
    }
  }
  EXPECT_GT(from_boxes, every_second.size() / 2);  // most took boxes
  EXPECT_GT(from_spheres, 100U);                   // the walls had sampled spheres
  box.refineWithSpheres(every_second, e.normals, e.counts, again);
  EXPECT_TRUE(again.empty());  // a point is refined once
}

TEST(BoxPipeline, AgreesWithTheExactOrganizedPath) {
  expectAgreementWithExact(SearchMethod::kBox, 0.98);
}

TEST(BoxPipeline, WallsInTheBandAreObstacleAndNoBoxTopIsGround) {
  // The lower 12 cm of the walls are base ground by Eq. 6. A wall point off the surface of
  // its gated box (the floor's) takes its sphere, which holds the wall, and is rejected: the walls
  // are obstacle from 2.5 cm up; of their first 2.5 cm (as far off the floor along their rays as
  // the floor's own noise at 3 m) the corners and the low box's face seen edge-on keep a few
  // points. The low top (8 cm) is flat but its rim's spheres reach its walls: nothing joins it to
  // the floor.
  const Cloud camera = renderBoxes(0.0F);
  const GreenSegResult box = runPipeline(camera, SearchMethod::kBox);
  std::size_t walls = 0, foot = 0, foot_ground = 0, floor = 0, floor_ground = 0;
  for (const pcl::PointXYZL& p : *box.cloud) {
    const Label label = labelFromValue(p.label);
    if (label == Label::kUnknown) continue;
    const bool tall = onTallBox(p), low = onLowBox(p);
    if ((tall || low) && p.z < 0.025F) {
      ++foot;
      foot_ground += label == Label::kGround ? 1 : 0;
    } else if (tall && p.z < 0.1F) {
      ++walls;
      EXPECT_EQ(label, Label::kObstacle) << p.x << ' ' << p.y << ' ' << p.z;
    } else if (low && p.z < 0.075F) {
      // The low box is all foot: its 8 cm walls are counted with the feet.
      ++foot;
      foot_ground += label == Label::kGround ? 1 : 0;
    } else if (tall || low) {
      EXPECT_NE(label, Label::kGround) << p.x << ' ' << p.y << ' ' << p.z;
    } else if (std::abs(p.z) < 0.001F && std::hypot(p.x, p.y) < 2.0F) {
      ++floor;
      floor_ground += label == Label::kGround ? 1 : 0;
    }
  }
  EXPECT_GT(walls, 200U);
  EXPECT_GT(foot, 150U);
  EXPECT_LT(foot_ground * 5, foot) << foot_ground << " of " << foot;
  EXPECT_GT(floor, 20000U);
  EXPECT_GT(floor_ground, floor * 97 / 100);  // the halo: floor within about r of a wall
}

TEST(BoxPipeline, TheGateKeepsTheFloorBesideATallBox) {
  // Without the gate (every point in every box) the floor beside the tall box takes the
  // box's face into its box and is lost; the gate keeps what the sphere keeps.
  const Cloud camera = renderBoxes(0.0F);
  const GreenSegResult exact = runPipeline(camera, SearchMethod::kOrganized);
  auto cloud = pcl::make_shared<Cloud>();
  pcl::transformPointCloud(camera, *cloud, kMount);
  auto valid = pcl::make_shared<pcl::Indices>();
  for (std::size_t i = 0; i < cloud->size(); ++i)
    if (std::isfinite((*cloud)[i].z)) valid->push_back(static_cast<pcl::index_t>(i));
  OrganizedProjection projection;
  ASSERT_TRUE(projection.fit(*cloud, *valid, kMount));
  const auto floorRejected = [&](float gate) {
    BoxLocalSurfaceEstimation<pcl::PointXYZL> box;
    box.setInputCloud(cloud);
    box.setIndices(valid);
    box.setSurfaceIndices(valid);
    box.setRadiusSearch(0.05);
    box.setProjection(projection);
    box.setGroundPlane(GroundPlane());
    box.setDepthGate(gate);
    pcl::PointCloud<pcl::Normal> normals;
    box.computeAligned(normals);
    std::size_t rejected = 0;
    for (const auto i : *valid) {
      const pcl::PointXYZL& p = (*cloud)[i];
      if (std::abs(p.z) > 0.001F || labelFromValue((*exact.cloud)[i].label) != Label::kGround)
        continue;  // the floor the exact sphere keeps
      rejected += !(normals[i].normal_z >= 0.9F && normals[i].curvature <= 0.05F) ? 1 : 0;
    }
    return rejected;
  };
  const std::size_t with_gate = floorRejected(0.0F), without = floorRejected(10.0F);
  EXPECT_LT(with_gate * 3, without) << with_gate << " vs " << without;
  EXPECT_GT(without, 300U);
}

TEST(BoxPipeline, SameLabelsRunAfterRunAndFrameAfterFrame) {
  const Cloud camera = renderBoxes(0.002F);
  GreenSegParameters parameters;
  parameters.search = SearchMethod::kBox;
  GreenSegPipeline pipeline(parameters);
  pipeline.setExtrinsics(kMount);
  GreenSegResult first, second;
  pipeline.compute(camera, first);
  pipeline.compute(camera, second);
  const GreenSegResult fresh = runPipeline(camera, SearchMethod::kBox);
  for (std::size_t i = 0; i < first.cloud->size(); ++i) {
    ASSERT_EQ((*first.cloud)[i].label, (*second.cloud)[i].label) << i;
    ASSERT_EQ((*first.cloud)[i].label, (*fresh.cloud)[i].label) << i;
  }
  EXPECT_EQ(0, std::memcmp(first.rho.data(), second.rho.data(), first.rho.size() * sizeof(float)));
}

TEST(BoxPipeline, ALowRailIsObstacleAsOnTheExactPath) {
  // The greenhouse's rails: 4 cm high, 3 cm wide, 1 to 3 m ahead, seen by a
  // camera 0.6 m up looking 20 degrees down (a D435 on a rover: rays graze the floor). The
  // rail's points lie beyond the depth gate along their rays; a box over all points there is
  // a strip of floor with a slice of rail, a gentle ramp that passes rho and kappa. They
  // take the sphere of Eq. 10 (sampled), which sees the rail's face, as the exact path does.
  const Eigen::Isometry3f mount = fromXyzRpy(0.0, 0.0, 0.6, 0.0, 20.0, 0.0).cast<float>();
  const std::vector<Box> rails = {{{1.0F, -0.43F, 0.0F}, {3.0F, -0.40F, 0.04F}},
                                  {{1.0F, 0.40F, 0.0F}, {3.0F, 0.43F, 0.04F}}};
  const Cloud camera =
      renderDepth(PinholeImage{kWidth, kHeight, kF, kCx, kCy}, mount, rails, {}, 0.0F);
  GreenSegParameters parameters;
  GreenSegResult exact, box;
  for (const SearchMethod search : {SearchMethod::kOrganized, SearchMethod::kBox}) {
    parameters.search = search;
    GreenSegPipeline pipeline(parameters);
    pipeline.setExtrinsics(mount);
    pipeline.compute(camera, search == SearchMethod::kBox ? box : exact);
  }
  std::size_t rail = 0, rail_ground_exact = 0, rail_ground_box = 0, rail_same = 0;
  for (std::size_t i = 0; i < box.cloud->size(); ++i) {
    const pcl::PointXYZL& p = (*box.cloud)[i];
    if (!(p.z > 0.005F) || labelFromValue(p.label) == Label::kUnknown) continue;  // the rails
    ++rail;
    const pcl::PointXYZL& q = (*exact.cloud)[i];
    rail_ground_exact += labelFromValue(q.label) == Label::kGround ? 1 : 0;
    rail_ground_box += labelFromValue(p.label) == Label::kGround ? 1 : 0;
    rail_same += p.label == q.label ? 1 : 0;
  }
  ASSERT_GT(rail, 1000U);
  EXPECT_EQ(rail_ground_exact, 0U);
  // The box over all points (before the sphere) called 1,430 of these 1,824 ground.
  EXPECT_LT(rail_ground_box * 4, rail) << rail_ground_box << " of " << rail;
  EXPECT_GT(rail_same * 5, rail * 4) << rail_same << " of " << rail;
  // Most of the rest: floor beside the rails, which the gated boxes keep (a narrower halo).
  EXPECT_GE(agreementOf(box, exact).same, 0.95);
}

TEST(BoxPipeline, TheBoundaryGivesTheObstaclesFeetBack) {
  // box_boundary: the candidates next to an obstacle take their own spheres, on until no
  // sphere turns another. On this scene the points the exact path rejects and the box path
  // calls ground go from 576 to 251, the agreement with it from 99.12 to 99.53 % (the
  // reverse, ground that only the box path rejects: 98 and 109).
  const Cloud camera = renderBoxes(0.002F);
  const GreenSegResult exact = runPipeline(camera, SearchMethod::kOrganized);
  GreenSegParameters parameters;
  parameters.search = SearchMethod::kBox;
  const auto run = [&](int boundary) {
    parameters.box_boundary = boundary;
    return runPipeline(camera, parameters);
  };
  const GreenSegResult boxes = run(0), boundary = run(1);
  // Points called ground here and not by the exact path (or, with `ground` false, the reverse).
  const auto differing = [&](const GreenSegResult& r, bool ground) {
    std::size_t n = 0;
    for (std::size_t i = 0; i < r.cloud->size(); ++i) {
      const Label here = labelFromValue((*r.cloud)[i].label);
      const Label there = labelFromValue((*exact.cloud)[i].label);
      n += here != Label::kUnknown && (here == Label::kGround) == ground &&
                   (there == Label::kGround) != ground
               ? 1
               : 0;
    }
    return n;
  };
  const std::size_t before = differing(boxes, true), after = differing(boundary, true);
  EXPECT_GT(before, 400U);
  EXPECT_LT(after * 2, before) << after << " vs " << before;
  EXPECT_GT(agreementOf(boundary, exact).same, agreementOf(boxes, exact).same + 0.003);
  EXPECT_LT(differing(boundary, false), differing(boxes, false) + 20);
}

TEST(BoxPipeline, BoxPassesBoundTheRoundsOfTheBoundaryPass) {
  // Each round takes the neighbours of the points the last one turned; a round that turns
  // none ends the pass. So one round stops short of what eight give, and once the pass
  // stops on its own more rounds change nothing.
  const Cloud camera = renderBoxes(0.002F);
  GreenSegParameters parameters;
  parameters.search = SearchMethod::kBox;
  const auto run = [&](int passes) {
    parameters.box_passes = passes;
    return runPipeline(camera, parameters);
  };
  const GreenSegResult one = run(1), eight = run(8), many = run(64);
  const auto differing = [](const GreenSegResult& a, const GreenSegResult& b) {
    std::size_t n = 0;
    for (std::size_t i = 0; i < a.cloud->size(); ++i)
      n += (*a.cloud)[i].label != (*b.cloud)[i].label ? 1 : 0;
    return n;
  };
  // Here 226 labels differ between one round and eight, the later rounds turning ground
  // beside the boxes into obstacle (72,132 ground points against 71,906).
  EXPECT_GT(differing(one, eight), 100U);
  const auto ground = toValue(Label::kGround);
  EXPECT_GT(one.label_counts[ground], eight.label_counts[ground]);
  EXPECT_EQ(differing(eight, many), 0U);
}

TEST(BoxPipeline, TheBoundaryPassKeepsTheFiltersCandidates) {
  // The pass decides Eqs. 14 and 16 point by point as its spheres turn points; what it
  // hands to region growing must be what the two filters give on the final normals.
  const Cloud camera = renderBoxes(0.002F);
  GreenSegParameters parameters;
  parameters.search = SearchMethod::kBox;
  const GreenSegResult boxes = runPipeline(camera, parameters);
  parameters.box_boundary = 0;
  const GreenSegResult unrefined = runPipeline(camera, parameters);
  GreenSegPipeline base(parameters, Method::kBase);
  base.setExtrinsics(kMount);
  GreenSegResult base_labels;
  base.compute(camera, base_labels);
  auto base_ground = pcl::make_shared<pcl::Indices>();
  for (std::size_t i = 0; i < base_labels.cloud->size(); ++i)
    if (labelFromValue((*base_labels.cloud)[i].label) == Label::kGround)
      base_ground->push_back(static_cast<pcl::index_t>(i));
  ASSERT_EQ(base_ground->size(), boxes.base_ground_points);

  NormalConsistencyFilter<pcl::PointXYZL> rho_filter;
  rho_filter.setInputCloud(boxes.cloud);
  rho_filter.setIndices(base_ground);
  rho_filter.setInputNormals(boxes.normals);
  rho_filter.setGroundPlane(boxes.plane);
  rho_filter.setRhoMin(static_cast<float>(parameters.rho_min));
  auto rho = pcl::make_shared<pcl::Indices>();
  rho_filter.filter(*rho);
  CurvatureFilter<pcl::PointXYZL> kappa_filter;
  kappa_filter.setInputCloud(boxes.cloud);
  kappa_filter.setIndices(rho);
  kappa_filter.setInputNormals(boxes.normals);
  kappa_filter.setKappaMax(static_cast<float>(parameters.kappa_max));
  pcl::Indices kappa;
  kappa_filter.filter(kappa);
  EXPECT_EQ(boxes.rho_candidates, rho->size());
  EXPECT_EQ(boxes.kappa_candidates, kappa.size());
  // Not trivially: the pass turned points, so the candidates of the boxes alone differ.
  EXPECT_NE(unrefined.kappa_candidates, boxes.kappa_candidates);
  std::size_t in_region = 0;
  for (const auto i : kappa) in_region += labelFromValue((*boxes.cloud)[i].label) == Label::kGround;
  EXPECT_EQ(in_region, boxes.region_points);  // the verified ground is within the candidates
}

TEST(BoxPipeline, NeedsAPixelGrid) {
  Cloud camera = renderBoxes(0.0F);
  camera.width = static_cast<std::uint32_t>(camera.size());
  camera.height = 1;
  GreenSegParameters parameters;
  parameters.search = SearchMethod::kBox;
  GreenSegPipeline pipeline(parameters);
  pipeline.setExtrinsics(kMount);
  GreenSegResult result;
  EXPECT_THROW(pipeline.compute(camera, result), std::runtime_error);
}

TEST(SearchMethodNames, BoxRoundTrips) {
  SearchMethod method = SearchMethod::kAuto;
  ASSERT_TRUE(fromString("box", method));
  EXPECT_EQ(method, SearchMethod::kBox);
  EXPECT_EQ(toString(SearchMethod::kBox), "box");
}

}  // namespace
}  // namespace pcl_greenseg::test
