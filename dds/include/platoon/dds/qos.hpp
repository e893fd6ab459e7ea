#pragma once
// RAII dds_qos_t with a small fluent builder.
#include <dds/dds.h>

#include <cstdint>

namespace platoon::dds {

class Qos {
 public:
  Qos();
  ~Qos();
  Qos(Qos&& other) noexcept;
  Qos& operator=(Qos&&) = delete;
  Qos(const Qos&) = delete;
  Qos& operator=(const Qos&) = delete;

  Qos& reliable(dds_duration_t max_blocking = DDS_SECS(10));
  Qos& best_effort();
  Qos& keep_all();
  Qos& keep_last(int32_t depth);
  Qos& transient_local();
  Qos& volatile_durability();

  const dds_qos_t* get() const { return qos_; }

  // Reliable, keep-all, volatile: every sample between the agents, the
  // emulator and the recorder arrives, so that every loss is a modeled one.
  static Qos lossless();
  // Reliable, keep-last(1), transient-local: state a late joiner must see.
  static Qos latest_state();
  // Reliable, keep-all, transient-local: commands a late or restarted
  // emulator must still see, in order.
  static Qos durable_commands();

 private:
  dds_qos_t* qos_;
};

}  // namespace platoon::dds
