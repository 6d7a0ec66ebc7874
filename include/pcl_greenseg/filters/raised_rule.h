#pragma once

#include "pcl_greenseg/common/parameters.h"

namespace pcl_greenseg {

/// The field profile's addition to Eq. 14 for what lies on the floor (a hose, a cable, the
/// foot of a low ridge): a point more than `height` above the plane whose kappa exceeds
/// `kappa` needs rho >= `rho_min`. On the floor the normal tilts with the sensor's noise, or
/// with its distortion near the image's corners, where the floor stays flat (kappa ~0.01);
/// on a hose it tilts with the hose's round section, which is curved and stands above the
/// floor. `rho_min` = 0 turns it off (the paper).
struct RaisedRule {
  float height = 0.01F;  ///< [m] delta_i above which the rule holds
  float rho_min = 0.0F;  ///< the rho_min of such a point; 0 = off
  float kappa = 0.03F;   ///< ... when its kappa_i exceeds this

  static RaisedRule of(const GreenSegParameters& p) {
    return {static_cast<float>(p.raised_height), static_cast<float>(p.raised_rho_min),
            static_cast<float>(p.raised_kappa)};
  }
  bool on() const { return rho_min > 0.0F; }
  /// Whether a point delta above the plane may fall under the rule (whatever its kappa).
  bool raised(float delta) const { return on() && delta > height; }
  /// False when the rule rejects a point that passes Eq. 14's rho_min.
  bool passes(float rho, float delta, float kappa_i) const {
    return !(raised(delta) && kappa_i > kappa && !(rho >= rho_min));
  }
};

}  // namespace pcl_greenseg
