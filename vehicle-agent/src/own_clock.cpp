#include "platoon/agent/own_clock.hpp"

namespace platoon::agent {

OwnClock::OwnClock(Clock::duration step_period, bool started, Clock::time_point now)
    : period_(step_period), frames_to_start_(started ? 0 : 2), last_(now) {}

bool OwnClock::on_frame(Clock::time_point now) {
  last_ = now;
  if (frames_to_start_ > 0) --frames_to_start_;
  const bool resumed = on_own_clock_;
  on_own_clock_ = false;
  return resumed;
}

bool OwnClock::due(Clock::time_point now) const {
  // Before the emulator's second frame it may still wait for the others.
  return started() && now - last_ > period_ + period_ / 2;
}

std::optional<OwnClock::Clock::time_point> OwnClock::next_due() const {
  if (!started()) return std::nullopt;
  // due() holds strictly after this instant.
  return last_ + period_ + period_ / 2 + Clock::duration(1);
}

bool OwnClock::stepped() {
  last_ += period_;
  const bool began = !on_own_clock_;
  on_own_clock_ = true;
  return began;
}

}  // namespace platoon::agent
