#include "platoon/emulator/tick_jitter.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace platoon::emulator {

void TickJitter::note(std::uint32_t step, std::chrono::steady_clock::duration late) {
  ticks_.push_back({step, std::chrono::duration<double, std::milli>(late).count()});
}

std::string TickJitter::report() const {
  if (ticks_.empty()) return "no ticks";
  // Latest first; ties in the order noted: the same report for the same ticks.
  std::vector<Tick> by_lateness = ticks_;
  std::stable_sort(by_lateness.begin(), by_lateness.end(),
                   [](const Tick& a, const Tick& b) { return a.late_ms > b.late_ms; });
  const std::size_t last = by_lateness.size() - 1;
  const auto at = [&](double q) {  // the q quantile: index q * last counted from the earliest
    return by_lateness[last - static_cast<std::size_t>(q * static_cast<double>(last))].late_ms;
  };
  std::string out = fmt::format("p50 {:.3f} ms p99 {:.3f} ms max {:.3f} ms over {} ticks", at(0.5),
                                at(0.99), by_lateness.front().late_ms, ticks_.size());
  for (std::size_t i = 0; i < std::min(kLatest, by_lateness.size()); ++i)
    out += fmt::format("{}{} ({:.3f} ms)", i == 0 ? "; latest at steps " : ", ",
                       by_lateness[i].step, by_lateness[i].late_ms);
  return out;
}

}  // namespace platoon::emulator
