#include "tasks/spawn.h"

namespace tudp::tasks {

std::optional<Placement> BoundarySampler::sample(Rng& rng, double radius, double yaw_lo, double yaw_hi,
                                                 int max_failures) {
  const double x = half_x_ - radius, y = half_y_ - radius;
  if (x < 0 || y < 0) return std::nullopt;
  for (int attempt = 0; attempt <= max_failures; ++attempt) {
    Placement p;
    p.position = sim::Vec3(rng.uniform(-x, x), rng.uniform(-y, y), 0.0);
    p.yaw = rng.uniform(yaw_lo, yaw_hi);
    bool clear = true;
    for (const Disc& d : placed_) {
      const double gap = (d.p - p.position).head<2>().norm();
      clear &= gap >= d.r + radius && gap >= min_distance_;
    }
    if (clear) {
      placed_.push_back({p.position, radius});
      return p;
    }
  }
  return std::nullopt;
}

}  // namespace tudp::tasks
