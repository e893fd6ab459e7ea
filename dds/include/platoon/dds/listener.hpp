#pragma once
// Move-only owner of one dds_listener_t: the destructor calls
// dds_delete_listener. Cyclone copies a listener into the entity it is given
// to, so the owner may go away once the entity exists; owning it means a
// failed dds_create_reader (or anything thrown before it) no longer leaks it.
#include <dds/dds.h>

namespace platoon::dds {

class Listener {
 public:
  // `arg` is passed to every callback.
  explicit Listener(void* arg);
  ~Listener();
  Listener(Listener&& other) noexcept;
  Listener& operator=(Listener&& other) noexcept;
  Listener(const Listener&) = delete;
  Listener& operator=(const Listener&) = delete;

  Listener& on_data_available(dds_on_data_available_fn callback);
  // A writer matched or went away (a reader's status; Cyclone calls it from
  // its discovery thread).
  Listener& on_subscription_matched(dds_on_subscription_matched_fn callback);
  const dds_listener_t* get() const { return listener_; }

 private:
  dds_listener_t* listener_;
};

}  // namespace platoon::dds
