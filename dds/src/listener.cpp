#include "platoon/dds/listener.hpp"

#include <stdexcept>
#include <utility>

namespace platoon::dds {

Listener::Listener(void* arg) : listener_(dds_create_listener(arg)) {
  if (listener_ == nullptr) throw std::runtime_error("dds_create_listener failed");
}

Listener::~Listener() {
  if (listener_ != nullptr) dds_delete_listener(listener_);
}

Listener::Listener(Listener&& other) noexcept
    : listener_(std::exchange(other.listener_, nullptr)) {}

Listener& Listener::operator=(Listener&& other) noexcept {
  if (this != &other) {
    if (listener_ != nullptr) dds_delete_listener(listener_);
    listener_ = std::exchange(other.listener_, nullptr);
  }
  return *this;
}

Listener& Listener::on_data_available(dds_on_data_available_fn callback) {
  dds_lset_data_available(listener_, callback);
  return *this;
}

Listener& Listener::on_subscription_matched(dds_on_subscription_matched_fn callback) {
  dds_lset_subscription_matched(listener_, callback);
  return *this;
}

}  // namespace platoon::dds
