// PCG32 (O'Neill 2014, pcg-random.org, "pcg32" = PCG-XSH-RR 64/32): small, fast and, unlike the
// standard distributions, bit-identical on every platform, which deterministic bakes need.
#pragma once

#include <cstdint>

namespace caustics::bake::detail {

class Pcg32 {
 public:
  explicit Pcg32(uint64_t seed, uint64_t stream = 0xda3e39cb94b95bdbull)
      : m_inc((stream << 1u) | 1u) {
    next();
    m_state += seed;
    next();
  }
  uint32_t next() {
    const uint64_t old = m_state;
    m_state = old * 6364136223846793005ull + m_inc;
    const uint32_t xorShifted = static_cast<uint32_t>(((old >> 18u) ^ old) >> 27u);
    const uint32_t rot = static_cast<uint32_t>(old >> 59u);
    return (xorShifted >> rot) | (xorShifted << ((0u - rot) & 31u));
  }
  // Uniform in [0, 1).
  double uniform() { return static_cast<double>(next()) * 0x1p-32; }

 private:
  uint64_t m_state = 0;
  uint64_t m_inc;
};

}  // namespace caustics::bake::detail
