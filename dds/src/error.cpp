#include "platoon/dds/error.hpp"

#include <fmt/format.h>

namespace platoon::dds {

DdsError::DdsError(dds_return_t code, std::string_view what)
    : std::runtime_error(fmt::format("{} failed: {} ({})", what, dds_strretcode(code), code)),
      code_(code) {}

dds_return_t check(dds_return_t rc, std::string_view what) {
  if (rc < 0) throw DdsError(rc, what);
  return rc;
}

}  // namespace platoon::dds
