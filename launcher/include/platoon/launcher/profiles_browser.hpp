#pragma once
// `platoon profiles list/show`: browse the loss-profile library.
#include <filesystem>
#include <optional>
#include <string>

namespace platoon::launcher {

// One line per profile file in `dir`: name, density, CC, distances, PDR.
std::string list_profiles(const std::filesystem::path& dir);
// Provenance, and the TPM (with its stationary law and delivery ratio) at the
// tabulated distance nearest `distance_m` (every distance when not given).
std::string show_profile(const std::filesystem::path& file, std::optional<double> distance_m);

}  // namespace platoon::launcher
