#pragma once
// The six default loss profiles (low/medium/high density x Base/CC) made from
// simulation: per distance bin, the IPG TPM estimated from the simulated gap
// sequences, written as LossProfile text files (proto/platoon_config.proto)
// with every generator parameter recorded in them.
#include <Eigen/Dense>
#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "platoon/sidelink/reports.hpp"
#include "platoon_config.pb.h"

namespace platoon::sidelink {

struct ProfileSpec {
  std::string name;  // e.g. "high-cc"
  platoon::config::DensityClass density = platoon::config::DENSITY_LOW;
  double density_veh_per_m = 0.1;
  bool congestion_control = false;
};

// low-base, low-cc, medium-base, medium-cc, high-base, high-cc (0.1, 0.2, 0.3 veh/m).
std::vector<ProfileSpec> default_profile_specs();
std::string profile_file_name(const ProfileSpec& spec);  // "<name>.textproto"
// 25, 50, ..., 700 m: every link of the paper's platoons (k x gap, gap 25..175 m, k = 1..4).
std::vector<double> profile_distances();
inline constexpr double kProfileBinWidthM = 25.0;

// How the rows of a table were obtained.
enum class TableFill {
  Observed,     // every row from its own pairs
  RowsFromLaw,  // rows without pairs hold the table's next-gap law
  Renewal,      // every row is the next-gap law (the observed rows did not
                // form one closed class, or there were no pairs but single gaps)
  NoData,       // no gap of 10 steps or fewer at all: every row is "10 steps"
};
std::string to_string(TableFill fill);

struct TableEstimate {
  double distance_m = 0.0;
  Eigen::MatrixXd tpm;                        // as printed (12 significant digits)
  std::array<std::uint64_t, 10> row_pairs{};  // observed pairs per row
  std::vector<int> filled_rows;               // 1-based gap states not from their own pairs
  TableFill fill = TableFill::Observed;
  double pdr = 0.0;  // 1 / E_mu[g] of the printed tpm
};

// The TPM of one bin: row-normalised counts of (IPG_m, IPG_{m+1}), both <= 10
// steps (longer gaps omitted, as in the paper); rows without data handled as
// TableFill says. Always a stochastic matrix with a unique stationary law.
TableEstimate estimate_table(const BinStats& bin);

struct GeneratedProfile {
  ProfileSpec spec;
  Parameters parameters;  // of this profile's run (density and CC set by spec)
  SimulationResult result;
  std::vector<TableEstimate> tables;
  std::string regenerate;  // the command that remakes it
};

// Parameters of one profile: `base` with the spec's density and CC.
Parameters profile_parameters(const ProfileSpec& spec, const Parameters& base);
// "profile-gen profiles --out profiles/" plus base's non-default options
// (density and CC are the specs', not options of this command).
std::string regenerate_command(const Parameters& base);

std::vector<GeneratedProfile> generate_profiles(const Parameters& base, const RunControl& control);

// The message the emulator loads (provenance included) and its text: one TPM
// row per line, the simulated statistics of each table as comments.
platoon::config::LossProfile to_loss_profile(const GeneratedProfile& g);
std::string render_profile(const GeneratedProfile& g);

// Markdown: per profile and a few distances, "per-packet PDR / deliveries
// per step / table pdr" (simulated, simulated, implied by the truncated chain).
std::string profiles_summary(const std::vector<GeneratedProfile>& profiles);

// Writes every profile into `dir` (created); returns the paths written.
std::vector<std::filesystem::path> write_profiles(const std::filesystem::path& dir,
                                                  const std::vector<GeneratedProfile>& profiles);
// The files in `dir` that are missing or differ from what write_profiles writes.
std::vector<std::filesystem::path> stale_profiles(const std::filesystem::path& dir,
                                                  const std::vector<GeneratedProfile>& profiles);

}  // namespace platoon::sidelink
