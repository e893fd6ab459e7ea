#pragma once
// The one checker every Cyclone DDS C return code goes through: negative codes
// become a DdsError that says which call failed and why.
#include <dds/dds.h>

#include <stdexcept>
#include <string>
#include <string_view>

namespace platoon::dds {

class DdsError : public std::runtime_error {
 public:
  DdsError(dds_return_t code, std::string_view what);
  dds_return_t code() const { return code_; }

 private:
  dds_return_t code_;
};

// Returns `rc` when it is a valid entity/count, throws DdsError otherwise.
dds_return_t check(dds_return_t rc, std::string_view what);

}  // namespace platoon::dds
