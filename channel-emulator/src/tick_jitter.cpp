#include "platoon/emulator/tick_jitter.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <numeric>

namespace platoon::emulator {

void TickJitter::note(std::uint32_t step, std::chrono::steady_clock::duration late) {
  late_ms_.push_back(std::chrono::duration<double, std::milli>(late).count());
  steps_.push_back(step);
}

std::string TickJitter::report() const {
  if (late_ms_.empty()) return "no ticks";
  std::vector<double> sorted = late_ms_;
  std::sort(sorted.begin(), sorted.end());
  const auto at = [&](double q) {
    return sorted[static_cast<std::size_t>(q * static_cast<double>(sorted.size() - 1))];
  };
  std::string out = fmt::format("p50 {:.3f} ms p99 {:.3f} ms max {:.3f} ms over {} ticks", at(0.5),
                                at(0.99), sorted.back(), sorted.size());
  std::vector<std::size_t> order(late_ms_.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  const std::size_t latest = std::min(kLatest, order.size());
  // Ties in the order they were noted: the same report for the same ticks.
  std::partial_sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(latest), order.end(),
                    [&](std::size_t a, std::size_t b) {
                      return late_ms_[a] != late_ms_[b] ? late_ms_[a] > late_ms_[b] : a < b;
                    });
  for (std::size_t i = 0; i < latest; ++i)
    out += fmt::format("{}{} ({:.3f} ms)", i == 0 ? "; latest at steps " : ", ", steps_[order[i]],
                       late_ms_[order[i]]);
  return out;
}

}  // namespace platoon::emulator
