#pragma once
// Move-only owner of one dds_entity_t: the destructor deletes it (and with it
// every child entity), logs a failure, never throws.
#include <dds/dds.h>

namespace platoon::dds {

class Entity {
 public:
  Entity() = default;
  explicit Entity(dds_entity_t handle) : handle_(handle) {}
  ~Entity();
  Entity(Entity&& other) noexcept : handle_(other.release()) {}
  Entity& operator=(Entity&& other) noexcept;
  Entity(const Entity&) = delete;
  Entity& operator=(const Entity&) = delete;

  dds_entity_t get() const { return handle_; }
  explicit operator bool() const { return handle_ > 0; }
  dds_entity_t release() {
    dds_entity_t h = handle_;
    handle_ = 0;
    return h;
  }

 private:
  void reset();
  dds_entity_t handle_ = 0;
};

}  // namespace platoon::dds
