// Explicit, seeded random numbers. There is no global generator anywhere in tudp-bench: every random
// choice draws from an Rng built from a seed that the caller derives with seed_hash() from
// (base seed, task, split, episode, ...). The draws are defined here bit for bit (no std::
// distributions, whose output differs between standard libraries), so the same seed gives the same
// numbers on every platform.
#pragma once

#include <cstdint>
#include <initializer_list>
#include <string_view>

namespace tudp {

// A 64-bit seed; a distinct type so that a seed is never confused with a count or an index.
struct Seed {
  std::uint64_t value = 0;
  friend bool operator==(Seed, Seed) = default;
};

// The project's one seed hash: combines a base seed with integers and names (order matters).
Seed seed_hash(Seed base, std::initializer_list<std::uint64_t> parts);
Seed seed_hash(Seed base, std::string_view name, std::initializer_list<std::uint64_t> parts = {});

// xoshiro256** seeded through splitmix64: fast, 2^256 period, well tested.
class Rng {
 public:
  explicit Rng(Seed seed);

  std::uint64_t next_u64();
  // uniform in [0, 1) with 53 random bits.
  double uniform();
  // uniform in [lo, hi).
  double uniform(double lo, double hi);
  // uniform integer in [0, n), n > 0, without modulo bias.
  std::uint64_t below(std::uint64_t n);
  // standard normal (Box-Muller; both values of a pair are used).
  double normal();
  // a new generator whose stream is independent of this one's (for sub-tasks).
  Rng split();

 private:
  std::uint64_t s_[4];
  double spare_normal_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace tudp
