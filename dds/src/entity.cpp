#include "platoon/dds/entity.hpp"

#include <spdlog/spdlog.h>

namespace platoon::dds {

Entity::~Entity() {
  reset();
}

Entity& Entity::operator=(Entity&& other) noexcept {
  if (this != &other) {
    reset();
    handle_ = other.release();
  }
  return *this;
}

void Entity::reset() {
  if (handle_ <= 0) return;
  const dds_return_t rc = dds_delete(handle_);
  // Deleting a parent deletes its children first, so a child may already be
  // gone: that is not an error worth reporting.
  if (rc < 0 && rc != DDS_RETCODE_BAD_PARAMETER && rc != DDS_RETCODE_ALREADY_DELETED) {
    spdlog::warn("dds_delete({}) failed: {}", handle_, dds_strretcode(rc));
  }
  handle_ = 0;
}

}  // namespace platoon::dds
