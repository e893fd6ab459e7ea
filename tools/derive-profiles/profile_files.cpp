#include "profile_files.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string_view>

namespace platoon::profiles {
namespace {

namespace cfg = platoon::config;

cfg::DensityClass to_proto(Density density) {
  switch (density) {
    case Density::Low:
      return cfg::DENSITY_LOW;
    case Density::Medium:
      return cfg::DENSITY_MEDIUM;
    case Density::High:
      return cfg::DENSITY_HIGH;
  }
  throw std::invalid_argument("unknown density class");
}

double round_significant(double x) {
  if (x == 0.0 || !std::isfinite(x)) return x;
  const std::string text = fmt::format("{:.12g}", x);
  return std::strtod(text.c_str(), nullptr);
}

// Shortest text that parses back to exactly `x`.
std::string number(double x) {
  return fmt::format("{}", x);
}

std::string text_literal(std::string_view text) {
  std::string out = "\"";
  for (const char ch : text) {
    if (ch == '"' || ch == '\\') {
      out += '\\';
      out += ch;
    } else if (ch >= 0x20 && ch < 0x7f) {
      out += ch;
    } else {
      throw std::invalid_argument("provenance text must be printable ASCII");
    }
  }
  out += '"';
  return out;
}

// Splits `text` at spaces into pieces of at most `width` characters (a
// piece keeps its trailing space, so concatenation restores the text).
std::vector<std::string> wrap(std::string_view text, std::size_t width) {
  std::vector<std::string> pieces;
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.size();
    if (end - start > width) {
      const std::size_t space = text.rfind(' ', start + width);
      end = (space == std::string_view::npos || space < start) ? start + width : space + 1;
    }
    pieces.emplace_back(text.substr(start, end - start));
    start = end;
  }
  return pieces;
}

std::string join_numbers(const std::array<double, 6>& values) {
  std::string out;
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i > 0) out += ", ";
    out += fmt::format("{} at {} m", number(values[i]), number(kTableDistancesM[i]));
  }
  return out;
}

std::string provenance(const ProfileSpec& spec, const ModelParameters& params, int itt_ms,
                       const std::vector<int>& impossible_gaps, double long_gaps_from_m) {
  const double rho = density_veh_per_m(spec.density);
  const auto pattern = transmit_pattern(itt_ms);
  const auto tx = std::count(pattern.begin(), pattern.end(), true);
  std::string transmissions;
  if (spec.congestion_control) {
    transmissions = fmt::format(
        "Transmissions: SAE J2945/1 congestion control in steady state, ITT = min(600, 100 "
        "max(1, N_s/B)) ms with B = {}, N_s = {} veh/m x {} m = {} vehicles within {} m, so "
        "ITT = {} ms, quantised to 100 ms slots (slot k transmits iff floor((k+1) 100/ITT) > "
        "floor(k 100/ITT): {} transmissions per {} slots); the collision loss is scaled by "
        "100/ITT = 100/{} (channel load), the half-duplex loss is not. ",
        number(params.cc_vehicles_b), number(rho), number(2.0 * params.cc_range_m),
        number(sensed_vehicles(spec.density, params)), number(params.cc_range_m), itt_ms, tx,
        pattern.size(), itt_ms);
    if (itt_ms == kSlotMs)
      transmissions += "At this density N_s <= B: CC is inactive and the tables equal Base. ";
  } else {
    transmissions = "Transmissions: Base, one BSM in every 100 ms slot. ";
  }
  std::string impossible;
  if (impossible_gaps.empty()) {
    impossible = "Every gap state 1..10 can occur. ";
  } else {
    std::string list;
    for (std::size_t i = 0; i < impossible_gaps.size(); ++i)
      list += (i > 0 ? ", " : "") + std::to_string(impossible_gaps[i]);
    impossible = fmt::format(
        "Gap states that cannot occur under this transmit pattern ({}) have as row the "
        "marginal gap law Pr(G = g' | G <= 10), so every row is stochastic and they are "
        "transient. ",
        list);
  }
  return fmt::format(
      "DERIVED, NOT MEASURED. IPG transition matrices computed exactly (matrix products, no "
      "Monte Carlo) by tools/derive-profiles from the LTE-V2X mode 4 PDR-vs-distance table of "
      "Gonzalez-Martin et al., IEEE TVT 2019, arXiv 1807.06508 (190 B, 20 dBm, 4 subchannels, "
      "10 Hz), at {} veh/m as tabulated in DESIGN.md section 4: PDR {}. PDR is linear in "
      "distance between tabulated distances, the 50 m value below 50 m, and beyond 500 m the "
      "log-linear extrapolation PDR(d) = PDR(500) (PDR(500)/PDR(400))^((d-500)/100). Loss per "
      "packet = half duplex h = {} + collisions c(d) + below sensing/propagation s(d); s(d) is "
      "the 0.1 veh/m breakdown for every density (0 up to 300 m, 0.169 at 400 m, 0.594 at "
      "500 m, linear in between; beyond 500 m the 0.1 veh/m share of collisions among packets "
      "not lost to half duplex or sensing is held at its 500 m value), c(d) = 1 - PDR - h - s "
      "clamped >= 0. {}Link model: a hidden Markov chain per directed link and 100 ms slot, "
      "state = (phase of the transmit pattern, clear/conflict); the conflict chain steps once "
      "per transmission, conflict episodes are geometric with mean {} transmissions (mean SPS "
      "reselection period, counter uniform on 5..15), a packet sent in conflict is lost with "
      "probability {}, so the stationary conflict share is (h + c)/{}; below-sensing loss is "
      "i.i.d. per packet with probability s/(1 - h - c). TPM row g, column g' = Pr(next gap "
      "g' | gap g), from Pr(g, g') proportional to alpha E^(g-1) D E^(g'-1) D 1 (alpha = hidden "
      "law after a delivery, E = Q diag(1-d), D = Q diag(d)). As in the paper, gaps above "
      "1000 ms are omitted: each row is renormalised over g' = 1..10, which raises the "
      "table's delivery ratio above the model's where gaps above 1000 ms are frequent ({}). "
      "{}Entries are rounded to 12 significant digits with the residual on the "
      "largest; pdr = 1/E_mu[g] of the table (delivery ratio per 100 ms step; per packet for "
      "Base). Regenerate: {} (see profiles/README.md).",
      number(rho), join_numbers(published_pdr(spec.density)), number(params.half_duplex),
      transmissions, number(params.mean_conflict_tx), number(params.conflict_loss),
      number(params.conflict_loss),
      long_gaps_from_m > 0.0
          ? fmt::format("Pr(gap > 1000 ms) > 1 % from {} m on", number(long_gaps_from_m))
          : std::string("Pr(gap > 1000 ms) <= 1 % at every tabulated distance"),
      impossible, regenerate_command(params));
}

}  // namespace

std::vector<ProfileSpec> default_profile_specs() {
  std::vector<ProfileSpec> specs;
  for (const Density density : kDensities)
    for (const bool cc : {false, true}) specs.push_back({density, cc});
  return specs;
}

std::string profile_name(const ProfileSpec& spec) {
  return fmt::format("{}-{}", density_label(spec.density), spec.congestion_control ? "cc" : "base");
}

std::string profile_file_name(const ProfileSpec& spec) {
  return profile_name(spec) + ".textproto";
}

std::vector<double> profile_distances(const ModelParameters& params) {
  validate(params);
  std::vector<double> out;
  for (int k = 1;; ++k) {
    const double d = static_cast<double>(k) * params.distance_step_m;
    if (d > params.distance_max_m * (1.0 + 1e-12)) break;
    out.push_back(d);
  }
  return out;
}

int profile_itt_ms(const ProfileSpec& spec, const ModelParameters& params) {
  if (!spec.congestion_control) return kSlotMs;
  return congestion_itt_ms(sensed_vehicles(spec.density, params), params);
}

std::string regenerate_command(const ModelParameters& params) {
  const ModelParameters defaults;
  std::string cmd = "derive-profiles --out profiles/";
  auto option = [&](std::string_view flag, double value, double default_value) {
    if (value != default_value) cmd += fmt::format(" {} {}", flag, number(value));
  };
  option("--half-duplex", params.half_duplex, defaults.half_duplex);
  option("--mean-conflict-tx", params.mean_conflict_tx, defaults.mean_conflict_tx);
  option("--conflict-loss", params.conflict_loss, defaults.conflict_loss);
  option("--cc-range", params.cc_range_m, defaults.cc_range_m);
  option("--cc-b", params.cc_vehicles_b, defaults.cc_vehicles_b);
  option("--distance-step", params.distance_step_m, defaults.distance_step_m);
  option("--distance-max", params.distance_max_m, defaults.distance_max_m);
  return cmd;
}

std::vector<double> printable_row(const Eigen::VectorXd& row) {
  std::vector<double> out(static_cast<std::size_t>(row.size()));
  std::size_t largest = 0;
  for (std::size_t i = 0; i < out.size(); ++i) {
    out[i] = round_significant(row(static_cast<Eigen::Index>(i)));
    if (out[i] > out[largest]) largest = i;
  }
  double others = 0.0;
  for (std::size_t i = 0; i < out.size(); ++i)
    if (i != largest) others += out[i];
  out[largest] = 1.0 - others;
  return out;
}

cfg::LossProfile derive_profile(const ProfileSpec& spec, const ModelParameters& params) {
  validate(params);
  const int itt = profile_itt_ms(spec, params);
  cfg::LossProfile profile;
  profile.set_name(profile_name(spec));
  profile.set_density(to_proto(spec.density));
  profile.set_congestion_control(spec.congestion_control);
  profile.set_density_veh_per_m(density_veh_per_m(spec.density));
  std::vector<bool> impossible(kGapStates, false);
  double long_gaps_from_m = 0.0;  // first distance with Pr(G > 10) > 1 %
  for (const double distance : profile_distances(params)) {
    const LinkHmm hmm =
        build_link_hmm(loss_breakdown(spec.density, distance, itt, params), itt, params);
    const DerivedTpm derived = derive_tpm(hmm);
    if (long_gaps_from_m == 0.0 && derived.tail_mass > 0.01) long_gaps_from_m = distance;
    Eigen::MatrixXd printed(kGapStates, kGapStates);
    cfg::IpgTable* table = profile.add_table();
    table->set_distance_m(distance);
    for (Eigen::Index g = 0; g < kGapStates; ++g) {
      const std::vector<double> row = printable_row(derived.tpm.row(g).transpose());
      cfg::TpmRow* out_row = table->add_row();
      for (std::size_t j = 0; j < row.size(); ++j) {
        out_row->add_p(row[j]);
        printed(g, static_cast<Eigen::Index>(j)) = row[j];
      }
      if (!derived.occurs[static_cast<std::size_t>(g)])
        impossible[static_cast<std::size_t>(g)] = true;
    }
    table->set_pdr(round_significant(1.0 / mean_gap(stationary_law(printed))));
  }
  std::vector<int> impossible_gaps;
  for (int g = 0; g < kGapStates; ++g)
    if (impossible[static_cast<std::size_t>(g)]) impossible_gaps.push_back(g + 1);
  profile.set_provenance(provenance(spec, params, itt, impossible_gaps, long_gaps_from_m));
  return profile;
}

std::string render_profile(const cfg::LossProfile& profile) {
  std::string out;
  out += "# proto-file: proto/platoon_config.proto\n";
  out += "# proto-message: platoon.config.LossProfile\n";
  out += "# Generated by tools/derive-profiles: do not edit, regenerate (profiles/README.md).\n";
  out += fmt::format("name: {}\n", text_literal(profile.name()));
  out += fmt::format("density: {}\n", cfg::DensityClass_Name(profile.density()));
  out += fmt::format("congestion_control: {}\n", profile.congestion_control() ? "true" : "false");
  out += fmt::format("density_veh_per_m: {}\n", number(profile.density_veh_per_m()));
  out += "provenance:\n";
  for (const std::string& piece : wrap(profile.provenance(), 84))
    out += fmt::format("  {}\n", text_literal(piece));
  for (const cfg::IpgTable& table : profile.table()) {
    out += "table {\n";
    out += fmt::format("  distance_m: {}\n", number(table.distance_m()));
    out += fmt::format("  pdr: {}\n", number(table.pdr()));
    for (const cfg::TpmRow& row : table.row()) {
      out += "  row { p: [";
      for (int j = 0; j < row.p_size(); ++j) out += (j > 0 ? ", " : "") + number(row.p(j));
      out += "] }\n";
    }
    out += "}\n";
  }
  return out;
}

std::string summary_table(const ModelParameters& params) {
  std::string out = fmt::format(
      "{:<12} {:>6} {:>4} {:>7} {:>7} {:>7} {:>7} {:>8} {:>8} {:>8} {:>8}\n", "profile", "d_m",
      "itt", "h", "c", "s", "sigma", "pdr_pkt", "pdr_step", "P(G>10)", "pdr_tab");
  for (const ProfileSpec& spec : default_profile_specs()) {
    const int itt = profile_itt_ms(spec, params);
    const cfg::LossProfile profile = derive_profile(spec, params);
    for (const cfg::IpgTable& table : profile.table()) {
      const LossBreakdown loss = loss_breakdown(spec.density, table.distance_m(), itt, params);
      const LinkHmm hmm = build_link_hmm(loss, itt, params);
      out += fmt::format(
          "{:<12} {:>6} {:>4} {:>7.4f} {:>7.4f} {:>7.4f} {:>7.4f} {:>8.4f} {:>8.4f} {:>8.4f} "
          "{:>8.4f}\n",
          profile.name(), number(table.distance_m()), itt, loss.half_duplex, loss.collision,
          loss.below_sensing, hmm.conflict_share, hmm.per_packet_pdr, hmm.per_slot_delivery,
          derive_tpm(hmm).tail_mass, table.pdr());
    }
  }
  return out;
}

std::vector<std::filesystem::path> write_profiles(const std::filesystem::path& dir,
                                                  const ModelParameters& params) {
  std::filesystem::create_directories(dir);
  std::vector<std::filesystem::path> written;
  for (const ProfileSpec& spec : default_profile_specs()) {
    const std::string text = render_profile(derive_profile(spec, params));
    const std::filesystem::path path = dir / profile_file_name(spec);
    std::ofstream file(path, std::ios::binary | std::ios::trunc);
    if (!file) throw std::runtime_error(fmt::format("cannot open {} for writing", path.string()));
    file << text;
    file.close();
    if (!file) throw std::runtime_error(fmt::format("cannot write {}", path.string()));
    written.push_back(path);
  }
  return written;
}

std::vector<std::filesystem::path> stale_profiles(const std::filesystem::path& dir,
                                                  const ModelParameters& params) {
  std::vector<std::filesystem::path> stale;
  for (const ProfileSpec& spec : default_profile_specs()) {
    const std::filesystem::path path = dir / profile_file_name(spec);
    std::ifstream in(path, std::ios::binary);
    std::ostringstream text;
    if (in) text << in.rdbuf();
    if (!in || text.str() != render_profile(derive_profile(spec, params))) stale.push_back(path);
  }
  return stale;
}

}  // namespace platoon::profiles
