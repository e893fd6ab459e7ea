#pragma once
// 4-bit rolling counter: the sender adds 1 mod 16 per frame; the receiver
// accepts +1, accepts +2..max_delta as "frames lost", rejects a repeated
// counter (frozen sender) and a bigger jump (resynchronises on it), in the
// spirit of AUTOSAR E2E profile 1.
#include <cstdint>
#include <optional>

namespace platoon::can {

class RollingCounter {
 public:
  std::uint8_t next() {
    const std::uint8_t c = value_;
    value_ = static_cast<std::uint8_t>((value_ + 1u) & 0x0Fu);
    return c;
  }

 private:
  std::uint8_t value_ = 0;
};

enum class CounterResult { Initial, Ok, OkSomeLost, Repeated, WrongSequence };

class CounterCheck {
 public:
  explicit CounterCheck(unsigned max_delta = 3) : max_delta_(max_delta) {}
  CounterResult check(std::uint8_t counter);
  static bool accepted(CounterResult r) {
    return r == CounterResult::Initial || r == CounterResult::Ok || r == CounterResult::OkSomeLost;
  }
  // Frames lost according to the last OkSomeLost (delta - 1).
  unsigned last_lost() const { return last_lost_; }
  void reset() { last_.reset(); }

 private:
  unsigned max_delta_;
  std::optional<std::uint8_t> last_;
  unsigned last_lost_ = 0;
};

}  // namespace platoon::can
