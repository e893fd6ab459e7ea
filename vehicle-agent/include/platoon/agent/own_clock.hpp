#pragma once
// When a realtime agent steps on its own clock: no RxFrame for 1.5 steps once
// the emulator's wall clock runs means the emulator is gone (a HIL vehicle
// keeps driving); frames coming back end it. The emulator's clock runs from
// its second frame on: it sends the first two steps only when every agent's
// Bsm is in, which may take longer than a step right after discovery. Time is
// passed in, so the policy is unit-testable.
#include <chrono>
#include <optional>

namespace platoon::agent {

class OwnClock {
 public:
  using Clock = std::chrono::steady_clock;
  // `started`: the emulator's clock runs already (a rejoining agent).
  OwnClock(Clock::duration step_period, bool started, Clock::time_point now);

  // A frame was taken. True when it ends a stretch on the own clock.
  bool on_frame(Clock::time_point now);
  // A frame that tells the emulator is alive without being used (late, or a
  // new emulator appeared): the silence restarts.
  void heard(Clock::time_point now) { last_ = now; }
  // An own-clock step is due now.
  bool due(Clock::time_point now) const;
  // When the next own-clock step falls due without a frame (nullopt before
  // the emulator's second frame): the agent sleeps until then, not less.
  std::optional<Clock::time_point> next_due() const;
  // One own-clock step was run: the next is due one period later. True when
  // it starts a stretch on the own clock.
  bool stepped();
  bool started() const { return frames_to_start_ == 0; }
  bool on_own_clock() const { return on_own_clock_; }
  // Since the last frame (or the last own-clock step's nominal time).
  Clock::duration silence(Clock::time_point now) const { return now - last_; }
  // No frame for longer than `timeout`.
  bool silent_for(Clock::time_point now, Clock::duration timeout) const {
    return silence(now) > timeout;
  }

 private:
  Clock::duration period_;
  int frames_to_start_;  // frames until the emulator's wall clock runs
  bool on_own_clock_ = false;
  Clock::time_point last_;
};

}  // namespace platoon::agent
