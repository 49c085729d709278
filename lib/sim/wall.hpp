#pragma once
// A rigid planar wall (docs/physics.md "Walls"): the impact plate is one fixed wall z = 0; the
// platens of a compression or Brazilian test are two walls driven towards each other at a set
// speed after a linear ramp (displacement control). Particles live on the side the normal points to.
#include <string>

#include "core/vec.hpp"

namespace dembreak {

struct PlanarWall {
  std::string name = "plate";   // used in messages and dataset names
  Vec3 point = Vec3::Zero();    // a point of the plane at t = 0 (m)
  Vec3 normal = Vec3::UnitZ();  // unit normal, towards the particles
  double speed = 0;             // speed along +normal once ramped (m/s); 0: a fixed wall
  double ramp_time = 0;         // the speed rises linearly from 0 to `speed` over this time (s)

  bool moving() const { return speed != 0; }
  /// Speed along +normal at time t: speed · min(t / ramp_time, 1).
  double speed_at(double t) const {
    if (speed == 0) return 0;
    return (ramp_time > 0 && t < ramp_time) ? speed * t / ramp_time : speed;
  }
  /// Displacement along +normal at time t, the integral of speed_at: speed t² / (2 t_r) during
  /// the ramp, speed (t − t_r / 2) after it.
  double travel(double t) const {
    if (speed == 0 || t <= 0) return 0;
    if (ramp_time > 0 && t < ramp_time) return 0.5 * speed * t * t / ramp_time;
    return speed * (t - 0.5 * ramp_time);
  }
};

}  // namespace dembreak
