#include "sim/rng.h"

#include <cmath>
#include <numbers>

#include "sim/error.h"

namespace tudp {
namespace {

std::uint64_t splitmix64(std::uint64_t& x) {
  std::uint64_t z = (x += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

std::uint64_t rotl(std::uint64_t x, int k) {
  return (x << k) | (x >> (64 - k));
}

std::uint64_t mix(std::uint64_t h, std::uint64_t v) {
  std::uint64_t state = h ^ (v + 0x632BE59BD9B4E019ULL + (h << 6) + (h >> 2));
  return splitmix64(state);
}

}  // namespace

Seed seed_hash(Seed base, std::initializer_list<std::uint64_t> parts) {
  std::uint64_t h = mix(0x243F6A8885A308D3ULL, base.value);
  for (std::uint64_t p : parts) h = mix(h, p);
  return Seed{h};
}

Seed seed_hash(Seed base, std::string_view name, std::initializer_list<std::uint64_t> parts) {
  // FNV-1a over the name, then the integer parts
  std::uint64_t f = 0xCBF29CE484222325ULL;
  for (unsigned char c : name) f = (f ^ c) * 0x100000001B3ULL;
  std::uint64_t h = mix(mix(0x13198A2E03707344ULL, base.value), f);
  for (std::uint64_t p : parts) h = mix(h, p);
  return Seed{h};
}

Rng::Rng(Seed seed) {
  std::uint64_t x = seed.value;
  for (auto& s : s_) s = splitmix64(x);
}

std::uint64_t Rng::next_u64() {
  const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
  const std::uint64_t t = s_[1] << 17;
  s_[2] ^= s_[0];
  s_[3] ^= s_[1];
  s_[1] ^= s_[2];
  s_[0] ^= s_[3];
  s_[2] ^= t;
  s_[3] = rotl(s_[3], 45);
  return result;
}

double Rng::uniform() {
  return static_cast<double>(next_u64() >> 11) * 0x1.0p-53;
}

double Rng::uniform(double lo, double hi) {
  return lo + (hi - lo) * uniform();
}

std::uint64_t Rng::below(std::uint64_t n) {
  TUDP_DEMAND(n > 0, "Rng::below needs n > 0");
  // Lemire's rejection method
  const std::uint64_t threshold = (0 - n) % n;
  for (;;) {
    const std::uint64_t r = next_u64();
    if (r >= threshold) return r % n;
  }
}

double Rng::normal() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_normal_;
  }
  double u1 = uniform();
  while (u1 <= 0.0) u1 = uniform();
  const double u2 = uniform();
  const double r = std::sqrt(-2.0 * std::log(u1));
  const double a = 2.0 * std::numbers::pi * u2;
  spare_normal_ = r * std::sin(a);
  has_spare_ = true;
  return r * std::cos(a);
}

Rng Rng::split() {
  return Rng(Seed{next_u64() ^ 0xA0761D6478BD642FULL});
}

}  // namespace tudp
