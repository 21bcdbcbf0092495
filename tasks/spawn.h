// Placing objects as RLBench does: rejection sampling of footprints inside a boundary box, each at a
// random yaw, clear of those already placed and at least `min_distance` apart, giving up after a number
// of failures. Footprints are discs (radius of the object's rotated footprint), which is conservative.
#pragma once

#include <optional>
#include <vector>

#include "sim/pose.h"
#include "sim/rng.h"

namespace tudp::tasks {

struct Placement {
  sim::Vec3 position = sim::Vec3::Zero();  // in the boundary's frame (z = 0)
  double yaw = 0.0;
};

class BoundarySampler {
 public:
  // a boundary box of half size (half_x, half_y) centred in its own frame
  BoundarySampler(double half_x, double half_y, double min_distance_m = 0.01)
      : half_x_(half_x), half_y_(half_y), min_distance_(min_distance_m) {}

  // a position for a disc of `radius`, with a yaw in [yaw_lo, yaw_hi]; nothing after `max_failures`
  std::optional<Placement> sample(Rng& rng, double radius, double yaw_lo, double yaw_hi,
                                  int max_failures = 100);
  // blocks a disc (already placed objects that were not sampled here)
  void occupy(const sim::Vec3& position, double radius) { placed_.push_back({position, radius}); }
  void clear() { placed_.clear(); }

 private:
  struct Disc {
    sim::Vec3 p;
    double r;
  };
  double half_x_, half_y_, min_distance_;
  std::vector<Disc> placed_;
};

}  // namespace tudp::tasks
