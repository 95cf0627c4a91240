#pragma once
// A crude kinematic ownship for exercising the guidance state machine without the model layer: each sample the
// heading and elevation move towards the command by at most 10 and 15 deg/s, then it flies straight for t_sam.
#include <deconflict/core/guidance.hpp>

#include <algorithm>

namespace deconflict::core::test {

struct Kinematic {
  Vec3 p;
  double speed, heading, elevation;
  void fly(const GuidanceOutput& c, double t_sam) {
    const double dh = std::clamp(wrapAngle(c.heading_rad - heading), -degToRad(10) * t_sam, degToRad(10) * t_sam);
    const double de = std::clamp(c.elevation_rad - elevation, -degToRad(15) * t_sam, degToRad(15) * t_sam);
    heading = wrapAngle(heading + dh);
    elevation += de;
    p += velocityFrom(speed, heading, elevation) * t_sam;
  }
  OwnshipState state() const { return {p, velocityFrom(speed, heading, elevation)}; }
};

}  // namespace deconflict::core::test
