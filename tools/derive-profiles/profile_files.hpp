#pragma once
// The default loss profiles: one LossProfile per density class x {Base, CC},
// built from the derivation, and their deterministic text-format rendering.
#include <filesystem>
#include <string>
#include <vector>

#include "derivation.hpp"
#include "platoon_config.pb.h"

namespace platoon::profiles {

struct ProfileSpec {
  Density density = Density::Low;
  bool congestion_control = false;
};

// low-base, low-cc, medium-base, medium-cc, high-base, high-cc.
std::vector<ProfileSpec> default_profile_specs();
std::string profile_name(const ProfileSpec& spec);       // e.g. "high-cc"
std::string profile_file_name(const ProfileSpec& spec);  // e.g. "high-cc.textproto"

// Distances step, 2 step, ..., max (inclusive).
std::vector<double> profile_distances(const ModelParameters& params);
// Transmit interval of a profile: 100 ms for Base, the J2945/1 ITT for CC.
int profile_itt_ms(const ProfileSpec& spec, const ModelParameters& params);

// The command line that regenerates files with these parameters (options
// that differ from the defaults are spelled out).
std::string regenerate_command(const ModelParameters& params);

// Rounds to 12 significant digits (so the files do not carry the last,
// build-dependent bits) and puts the residual of the row sum on the
// largest entry, so every row sums to 1 within a few ulp after parsing.
std::vector<double> printable_row(const Eigen::VectorXd& row);

// The profile with its tables (TPM rows as printed; pdr = 1/E_mu[g] of the
// printed TPM, i.e. the per-100-ms-step delivery ratio the table implies).
platoon::config::LossProfile derive_profile(const ProfileSpec& spec, const ModelParameters& params);

// Protobuf text format, one TPM row per line; parses back to `profile`.
std::string render_profile(const platoon::config::LossProfile& profile);

// One line per profile and distance: ITT, loss split (h, c, s), conflict
// share, the model's per-packet PDR and deliveries per step, Pr(gap > 10),
// and the table's pdr field.
std::string summary_table(const ModelParameters& params);

// Writes every default profile into `dir` (created if missing); returns the
// paths written, in default_profile_specs() order.
std::vector<std::filesystem::path> write_profiles(const std::filesystem::path& dir,
                                                  const ModelParameters& params);

// The default profile files in `dir` that are missing or differ from what
// write_profiles() would write (empty: up to date).
std::vector<std::filesystem::path> stale_profiles(const std::filesystem::path& dir,
                                                  const ModelParameters& params);

}  // namespace platoon::profiles
