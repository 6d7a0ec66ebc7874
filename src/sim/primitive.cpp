#include "pcl_greenseg/sim/primitive.h"

#include <algorithm>
#include <cmath>

#include "pcl_greenseg/sim/random.h"

namespace pcl_greenseg::sim {

Primitive Primitive::box(ElementClass element, const Eigen::Vector3d& lo,
                         const Eigen::Vector3d& hi) {
  Primitive p;
  p.shape = Shape::kBox;
  p.element = element;
  p.a = lo;
  p.b = hi;
  return p;
}

Primitive Primitive::capsule(ElementClass element, const Eigen::Vector3d& p0,
                             const Eigen::Vector3d& p1, double radius) {
  Primitive p;
  p.shape = Shape::kCapsule;
  p.element = element;
  p.a = p0;
  p.b = p1;
  p.radius = radius;
  return p;
}

Primitive Primitive::ellipsoid(ElementClass element, const Eigen::Vector3d& centre,
                               const Eigen::Vector3d& semi_axes, double porosity) {
  Primitive p;
  p.shape = Shape::kEllipsoid;
  p.element = element;
  p.a = centre;
  p.b = semi_axes;
  p.inverse_axes = semi_axes.cwiseInverse();
  p.porosity = porosity;
  return p;
}

Eigen::Vector3d Primitive::boundsMin() const {
  switch (shape) {
    case Shape::kBox:
      return a;
    case Shape::kCapsule:
      return a.cwiseMin(b).array() - radius;
    case Shape::kEllipsoid:
      return a - b;
  }
  return a;
}

Eigen::Vector3d Primitive::boundsMax() const {
  switch (shape) {
    case Shape::kBox:
      return b;
    case Shape::kCapsule:
      return a.cwiseMax(b).array() + radius;
    case Shape::kEllipsoid:
      return a + b;
  }
  return b;
}

namespace {

bool sphereEntry(const Eigen::Vector3d& oc, const Eigen::Vector3d& d, double r, double& t) {
  const double b = oc.dot(d), c = oc.squaredNorm() - r * r;
  const double h = b * b - c;
  if (h < 0.0) return false;
  t = -b - std::sqrt(h);
  return true;
}

}  // namespace

bool Primitive::intersect(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_max,
                          double& t) const {
  double hit = 0.0;
  switch (shape) {
    case Shape::kBox: {  // slab test
      double t_near = 0.0, t_far = t_max;
      for (int k = 0; k < 3; ++k) {
        if (d[k] == 0.0) {
          if (o[k] < a[k] || o[k] > b[k]) return false;
          continue;
        }
        double ta = (a[k] - o[k]) / d[k], tb = (b[k] - o[k]) / d[k];
        if (ta > tb) std::swap(ta, tb);
        t_near = std::max(t_near, ta);
        t_far = std::min(t_far, tb);
        if (t_near > t_far) return false;
      }
      hit = t_near;
      break;
    }
    case Shape::kCapsule: {  // the segment's cylinder, else the nearer end sphere
      const Eigen::Vector3d ba = b - a, oa = o - a;
      const double baba = ba.dot(ba), bard = ba.dot(d), baoa = ba.dot(oa);
      const double rdoa = d.dot(oa), oaoa = oa.dot(oa);
      const double qa = baba - bard * bard;
      const double qb = baba * rdoa - baoa * bard;
      const double qc = baba * oaoa - baoa * baoa - radius * radius * baba;
      const double h = qb * qb - qa * qc;
      if (h < 0.0) return false;
      const double tc = qa > 1e-12 ? (-qb - std::sqrt(h)) / qa : 0.0;
      const double y = baoa + tc * bard;
      if (qa > 1e-12 && y > 0.0 && y < baba) {
        hit = tc;
      } else {
        const Eigen::Vector3d oc = y <= 0.0 ? oa : Eigen::Vector3d(o - b);
        if (!sphereEntry(oc, d, radius, hit)) return false;
      }
      break;
    }
    case Shape::kEllipsoid: {  // a unit sphere in scaled space
      const Eigen::Vector3d oc = (o - a).cwiseProduct(inverse_axes),
                            dd = d.cwiseProduct(inverse_axes);
      const double qa = dd.squaredNorm(), qb = oc.dot(dd), qc = oc.squaredNorm() - 1.0;
      const double h = qb * qb - qa * qc;
      if (h < 0.0) return false;
      hit = (-qb - std::sqrt(h)) / qa;
      if (porosity > 0.0 && hit > 0.0) {
        const Eigen::Vector3d p = o + hit * d;
        const double u =
            Random::hash01(0xf011a9e5ULL + id, static_cast<std::int64_t>(std::floor(p.x() / 0.04)),
                           static_cast<std::int64_t>(std::floor(p.y() / 0.04)),
                           static_cast<std::int64_t>(std::floor(p.z() / 0.04)));
        if (u < porosity) return false;
      }
      break;
    }
  }
  if (hit <= 1e-9 || hit >= t_max) return false;  // behind, inside, or beyond the current best
  t = hit;
  return true;
}

}  // namespace pcl_greenseg::sim
