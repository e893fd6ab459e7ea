// Unit tests of the committed default profiles (profiles/*.textproto) and of
// their generation (tools/derive-profiles/profile_files.*): the files parse,
// every table is a valid IPG chain, they match the published PDR, and they are
// byte-identical to a fresh regeneration.
#include <google/protobuf/text_format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>

#include "derivation.hpp"
#include "profile_files.hpp"

namespace platoon::profiles {
namespace {

namespace fs = std::filesystem;
namespace cfg = platoon::config;

const fs::path kProfilesDir = fs::path(PLATOON_SOURCE_DIR) / "profiles";

// A fresh directory per process, so concurrent ctest runs do not collide.
fs::path scratch_dir(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("derive_profiles_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  return dir;
}

std::string slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  EXPECT_TRUE(in) << "cannot read " << path;
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

cfg::LossProfile parse(const std::string& text) {
  cfg::LossProfile profile;
  EXPECT_TRUE(google::protobuf::TextFormat::ParseFromString(text, &profile));
  return profile;
}

// The committed file of every default profile, parsed.
const std::map<std::string, cfg::LossProfile>& committed() {
  static const std::map<std::string, cfg::LossProfile> profiles = [] {
    std::map<std::string, cfg::LossProfile> out;
    for (const ProfileSpec& spec : default_profile_specs())
      out[profile_name(spec)] = parse(slurp(kProfilesDir / profile_file_name(spec)));
    return out;
  }();
  return profiles;
}

Eigen::MatrixXd tpm_of(const cfg::IpgTable& table) {
  Eigen::MatrixXd p(table.row_size(), table.row_size());
  for (int r = 0; r < table.row_size(); ++r) {
    EXPECT_EQ(table.row(r).p_size(), table.row_size());
    for (int c = 0; c < table.row(r).p_size() && c < table.row_size(); ++c)
      p(r, c) = table.row(r).p(c);
  }
  return p;
}

const cfg::IpgTable& table_at(const cfg::LossProfile& profile, double distance_m) {
  for (const cfg::IpgTable& table : profile.table())
    if (table.distance_m() == distance_m) return table;
  throw std::out_of_range("no table at that distance");
}

// DESIGN.md section 4, 50 ... 300 m (independent copy of the reference).
const std::map<std::string, std::array<double, 4>> kDesignBase{
    {"low-base", {0.986, 0.980, 0.968, 0.916}},
    {"medium-base", {0.962, 0.945, 0.906, 0.784}},
    {"high-base", {0.949, 0.924, 0.844, 0.673}},
};
constexpr std::array<double, 4> kDesignDistances{50, 100, 200, 300};

// ---------------------------------------------------------------- content --

TEST(CommittedProfiles, HaveTheExpectedHeaderFields) {
  const std::map<std::string, std::pair<cfg::DensityClass, double>> expected{
      {"low", {cfg::DENSITY_LOW, 0.1}},
      {"medium", {cfg::DENSITY_MEDIUM, 0.2}},
      {"high", {cfg::DENSITY_HIGH, 0.3}}};
  for (const ProfileSpec& spec : default_profile_specs()) {
    const cfg::LossProfile& p = committed().at(profile_name(spec));
    const auto& [density, rho] = expected.at(std::string(density_label(spec.density)));
    EXPECT_EQ(p.name(), profile_name(spec));
    EXPECT_EQ(p.density(), density);
    EXPECT_DOUBLE_EQ(p.density_veh_per_m(), rho);
    EXPECT_EQ(p.congestion_control(), spec.congestion_control);
    EXPECT_EQ(p.provenance().rfind("DERIVED, NOT MEASURED.", 0), 0u);
    EXPECT_NE(p.provenance().find("1807.06508"), std::string::npos);
    EXPECT_NE(p.provenance().find("derive-profiles --out profiles/"), std::string::npos);
    EXPECT_NE(p.provenance().find(spec.congestion_control ? "J2945/1" : "Base"), std::string::npos);
  }
}

TEST(CommittedProfiles, TabulateEvery25MetresUpTo700) {
  for (const auto& [name, p] : committed()) {
    ASSERT_EQ(p.table_size(), 28) << name;
    for (int i = 0; i < p.table_size(); ++i)
      EXPECT_DOUBLE_EQ(p.table(i).distance_m(), 25.0 * (i + 1)) << name;
    // Every platoon link k x gap, gap 25..175 m, k = 1..4, is tabulated exactly.
    for (int gap = 25; gap <= 175; gap += 25)
      for (int k = 1; k <= 4; ++k) EXPECT_NO_THROW(table_at(p, gap * k)) << name;
  }
}

TEST(CommittedProfiles, EveryRowIsStochasticAndTheStationaryLawUnique) {
  for (const auto& [name, p] : committed())
    for (const cfg::IpgTable& table : p.table()) {
      ASSERT_EQ(table.row_size(), kGapStates);
      const Eigen::MatrixXd tpm = tpm_of(table);
      for (Eigen::Index r = 0; r < kGapStates; ++r) {
        double sum = 0.0;
        for (Eigen::Index c = 0; c < kGapStates; ++c) {
          EXPECT_GE(tpm(r, c), 0.0);
          sum += tpm(r, c);
        }
        EXPECT_NEAR(sum, 1.0, 1e-9) << name << " " << table.distance_m() << " row " << r + 1;
      }
      EXPECT_EQ(closed_class_count(tpm), 1) << name << " " << table.distance_m();
    }
}

TEST(CommittedProfiles, PdrFieldIsTheInverseMeanGapOfTheTable) {
  for (const auto& [name, p] : committed())
    for (const cfg::IpgTable& table : p.table()) {
      const double implied = 1.0 / mean_gap(stationary_law(tpm_of(table)));
      EXPECT_NEAR(table.pdr(), implied, 1e-11) << name << " " << table.distance_m();
    }
}

TEST(CommittedProfiles, TablePdrIsTheModelDeliveryRatioUpToTruncation) {
  // Before the >1000 ms truncation 1/E[g] is exactly the model's deliveries
  // per slot (test_derivation.cpp); after it the table's ratio is never
  // lower, and within 0.005 wherever Pr(gap > 1000 ms) <= 1e-3.
  const ModelParameters params;
  for (const ProfileSpec& spec : default_profile_specs()) {
    const cfg::LossProfile& p = committed().at(profile_name(spec));
    const int itt = profile_itt_ms(spec, params);
    for (const cfg::IpgTable& table : p.table()) {
      const LinkHmm hmm = build_link_hmm(
          loss_breakdown(spec.density, table.distance_m(), itt, params), itt, params);
      EXPECT_GE(table.pdr(), hmm.per_slot_delivery - 1e-9);
      if (derive_tpm(hmm).tail_mass <= 1e-3) {
        EXPECT_NEAR(table.pdr(), hmm.per_slot_delivery, 0.005)
            << p.name() << " " << table.distance_m();
      }
    }
  }
}

TEST(CommittedProfiles, BasePdrMatchesThePublishedTableUpTo300m) {
  for (const auto& [name, reference] : kDesignBase) {
    const cfg::LossProfile& p = committed().at(name);
    for (std::size_t i = 0; i < kDesignDistances.size(); ++i) {
      const cfg::IpgTable& table = table_at(p, kDesignDistances[i]);
      EXPECT_NEAR(table.pdr(), reference[i], 0.005) << name << " " << kDesignDistances[i];
      const double implied = 1.0 / mean_gap(stationary_law(tpm_of(table)));
      EXPECT_NEAR(implied, reference[i], 0.005) << name << " " << kDesignDistances[i];
    }
  }
}

TEST(CommittedProfiles, PdrDecreasesWithDistanceAndDensity) {
  for (const auto& [name, p] : committed())
    for (int i = 1; i < p.table_size(); ++i)
      EXPECT_LE(p.table(i).pdr(), p.table(i - 1).pdr()) << name << " " << p.table(i).distance_m();
  for (const std::string mode : {"base", "cc"})
    for (int i = 0; i < 28; ++i) {
      const double low = committed().at("low-" + mode).table(i).pdr();
      const double medium = committed().at("medium-" + mode).table(i).pdr();
      const double high = committed().at("high-" + mode).table(i).pdr();
      EXPECT_GT(low, medium) << mode << " " << 25 * (i + 1);
      EXPECT_GT(medium, high) << mode << " " << 25 * (i + 1);
    }
  // Low density: N_s = 20 < B, CC is inactive and the profiles coincide.
  for (int i = 0; i < 28; ++i)
    EXPECT_EQ(committed().at("low-cc").table(i).SerializeAsString(),
              committed().at("low-base").table(i).SerializeAsString());
}

TEST(CommittedProfiles, HighDensityRowsShowTimeCorrelation) {
  // Same margin and reason as in test_derivation.cpp: 20x the PDR accuracy.
  for (const double d : {25.0, 100.0, 175.0, 300.0}) {
    const Eigen::MatrixXd tpm = tpm_of(table_at(committed().at("high-base"), d));
    EXPECT_GT(tpm(0, 0) - tpm(4, 0), 0.1) << d;
  }
  // CC at 240 ms: gap 1 never occurs; a gap of 3 slots (off the 2-slot
  // pattern gap) and one of 2 lead to different next gaps.
  const Eigen::MatrixXd cc = tpm_of(table_at(committed().at("high-cc"), 175));
  EXPECT_EQ(cc.col(0).maxCoeff(), 0.0);
  EXPECT_GT((cc.row(1) - cc.row(2)).cwiseAbs().maxCoeff(), 0.1);
}

// ----------------------------------------------------------- generation --

TEST(Rendering, ParsesBackToTheSameMessage) {
  const ModelParameters params;
  for (const ProfileSpec& spec : default_profile_specs()) {
    const cfg::LossProfile profile = derive_profile(spec, params);
    const cfg::LossProfile back = parse(render_profile(profile));
    EXPECT_EQ(back.SerializeAsString(), profile.SerializeAsString()) << profile_name(spec);
  }
}

TEST(Rendering, PrintableRowSumsToOneAndKeepsTwelveDigits) {
  Eigen::VectorXd row(4);
  row << 1.0 / 3.0, 1.0 / 7.0, 1e-20, 1.0 - 1.0 / 3.0 - 1.0 / 7.0 - 1e-20;
  const std::vector<double> printed = printable_row(row);
  EXPECT_EQ(printed[0], 0.333333333333);
  EXPECT_EQ(printed[1], 0.142857142857);
  EXPECT_EQ(printed[2], 1e-20);
  EXPECT_NEAR(printed[0] + printed[1] + printed[2] + printed[3], 1.0, 1e-15);
  EXPECT_NEAR(printed[3], row(3), 1e-12);
}

TEST(Regeneration, CommittedFilesAreByteIdenticalToTheLibrary) {
  const fs::path dir = scratch_dir("lib");
  const auto written = write_profiles(dir, ModelParameters{});
  ASSERT_EQ(written.size(), 6u);
  std::set<std::string> names;
  for (const fs::path& path : written) {
    names.insert(path.filename().string());
    EXPECT_EQ(slurp(path), slurp(kProfilesDir / path.filename()))
        << path.filename() << " is stale: run derive-profiles --out profiles/";
  }
  // No other profile file is committed next to them.
  std::set<std::string> present;
  for (const auto& entry : fs::directory_iterator(kProfilesDir))
    if (entry.path().extension() == ".textproto") present.insert(entry.path().filename().string());
  EXPECT_EQ(present, names);
  EXPECT_TRUE(stale_profiles(kProfilesDir, ModelParameters{}).empty());
  fs::remove(dir / "low-cc.textproto");
  EXPECT_EQ(stale_profiles(dir, ModelParameters{}),
            std::vector<fs::path>{dir / "low-cc.textproto"});
  fs::remove_all(dir);
}

TEST(Regeneration, CommittedFilesAreByteIdenticalToTheTool) {
  const fs::path dir = scratch_dir("cli");
  const std::string tool = DERIVE_PROFILES_EXE;
  ASSERT_EQ(std::system((tool + " --out " + dir.string() + " > /dev/null").c_str()), 0);
  for (const ProfileSpec& spec : default_profile_specs())
    EXPECT_EQ(slurp(dir / profile_file_name(spec)), slurp(kProfilesDir / profile_file_name(spec)))
        << profile_file_name(spec);
  EXPECT_EQ(std::system((tool + " --out " + kProfilesDir.string() + " --check").c_str()), 0);
  // --check notices a stale file.
  { std::ofstream(dir / "high-cc.textproto", std::ios::app) << "# edited\n"; }
  EXPECT_NE(std::system((tool + " --out " + dir.string() + " --check 2> /dev/null").c_str()), 0);
  fs::remove_all(dir);
}

TEST(Regeneration, NonDefaultParametersAreRecordedInTheCommand) {
  ModelParameters params;
  EXPECT_EQ(regenerate_command(params), "derive-profiles --out profiles/");
  params.conflict_loss = 0.6;
  params.mean_conflict_tx = 5;
  EXPECT_EQ(regenerate_command(params),
            "derive-profiles --out profiles/ --mean-conflict-tx 5 --conflict-loss 0.6");
  EXPECT_NE(derive_profile({Density::High, true}, params)
                .provenance()
                .find("--mean-conflict-tx 5 --conflict-loss 0.6"),
            std::string::npos);
}

}  // namespace
}  // namespace platoon::profiles
