#pragma once
// Realtime: how late each tick was served (the step ends when the wall clock
// passes the tick; a busy host serves it later), and which steps were the
// latest: whether they recur (every 10th step: something once a second) or
// not is the first thing to know about a late tick.
#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

namespace platoon::emulator {

class TickJitter {
 public:
  void note(std::uint32_t step, std::chrono::steady_clock::duration late);
  // "p50 0.081 ms p99 0.412 ms max 1.530 ms over 600 ticks; latest at steps
  // 412 (1.530 ms), 17 (0.9 ms), ..." (the kLatest latest, latest first)
  std::string report() const;

  static constexpr std::size_t kLatest = 5;

 private:
  struct Tick {
    std::uint32_t step;
    double late_ms;
  };
  std::vector<Tick> ticks_;  // in the order noted
};

}  // namespace platoon::emulator
