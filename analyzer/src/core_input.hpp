#pragma once
// The analyzer reads scenarios, profiles and run files with platoon::core,
// whose errors are core::ConfigError; its own commands report InputError
// (the same file, field and reason), so that every subcommand exits 2 the
// same way.
#include <utility>

#include "platoon/analyzer/case_file.hpp"
#include "platoon/core/scenario.hpp"

namespace platoon::analyzer {

template <typename Read>
auto core_input(Read&& read) {
  try {
    return std::forward<Read>(read)();
  } catch (const core::ConfigError& e) {
    throw InputError(e.file(), e.field(), e.reason());
  }
}

}  // namespace platoon::analyzer
