#include "platoon/can/counter.hpp"

namespace platoon::can {

CounterResult CounterCheck::check(std::uint8_t counter) {
  counter &= 0x0F;
  last_lost_ = 0;
  if (!last_) {
    last_ = counter;
    return CounterResult::Initial;
  }
  const unsigned delta = (static_cast<unsigned>(counter) + 16u - *last_) & 0x0Fu;
  if (delta == 0) return CounterResult::Repeated;  // keep last_: the sender is frozen
  last_ = counter;
  if (delta == 1) return CounterResult::Ok;
  if (delta <= max_delta_) {
    last_lost_ = delta - 1;
    return CounterResult::OkSomeLost;
  }
  return CounterResult::WrongSequence;  // resynchronised on this counter
}

}  // namespace platoon::can
