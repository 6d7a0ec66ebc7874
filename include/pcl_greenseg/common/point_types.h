#pragma once

#include <cstdint>

#include <pcl/point_types.h>
#include <pcl/register_point_struct.h>

namespace pcl_greenseg {

/// What the tools write: the label, its viewing colour, and the verification stage's
/// per-point evidence (local normal m_i, rho_i of Eq. 13, kappa_i of Eq. 15 and |N_i|).
/// Fields the stage did not compute are NaN (neighbours 0).
struct EIGEN_ALIGN16 PointGreenSeg {
  PCL_ADD_POINT4D;
  PCL_ADD_RGB;
  std::uint32_t label;
  float normal_x;
  float normal_y;
  float normal_z;
  float rho;
  float kappa;
  std::uint32_t neighbours;
  PCL_MAKE_ALIGNED_OPERATOR_NEW
};

}  // namespace pcl_greenseg

POINT_CLOUD_REGISTER_POINT_STRUCT(
    pcl_greenseg::PointGreenSeg,
    (float, x, x)(float, y, y)(float, z, z)(float, rgb, rgb)(std::uint32_t, label, label)(
        float, normal_x, normal_x)(float, normal_y, normal_y)(float, normal_z, normal_z)(
        float, rho, rho)(float, kappa, kappa)(std::uint32_t, neighbours, neighbours))
