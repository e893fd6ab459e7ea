#include <gtest/gtest.h>

#include <sstream>

#include "platoon/analyzer/commands.hpp"

namespace platoon::analyzer {
namespace {

CaseSpec platoon_case(unsigned n, double kp = 0.5) {
  return parse_case(R"({"N": )" + std::to_string(n) + R"(, "Kp": )" + std::to_string(kp) +
                        R"(, "Kd": 1, "T": 0.1, "links": [[0.7, 0.3, 0.1, 0.9]]})",
                    "case.json");
}

TEST(MjlsReport, PlatoonFields) {
  const auto r = mjls_report(platoon_case(5));
  EXPECT_EQ(r["kind"], "platoon");
  EXPECT_DOUBLE_EQ(r["rho_S"].get<double>(), 0.9025);
  EXPECT_LT(r["R2"].get<double>(), 1.0);
  EXPECT_EQ(r["stable"], true);
  EXPECT_EQ(r["certified"], true);
  EXPECT_EQ(r["method"].get<std::string>().rfind("triangular+", 0), 0U);
  EXPECT_EQ(r["modes"].get<double>(), 64.0);
  EXPECT_EQ(r["n"], 8);
  ASSERT_TRUE(r["pi"].is_array());
  EXPECT_EQ(r["pi"].size(), 64U);
  double total = 0.0;
  for (const auto& p : r["pi"]) total += p.get<double>();
  EXPECT_NEAR(total, 1.0, 1e-12);
  EXPECT_EQ(r["blocks"].size(), 4U);
  for (const char* key : {"lower", "upper", "residual", "converged", "operator_applications"})
    EXPECT_TRUE(r["certificate"].contains(key)) << key;
  EXPECT_EQ(r["links"].size(), 6U);
  EXPECT_EQ(r["links"][2]["sender"], 1);
  EXPECT_EQ(r["links"][2]["receiver"], 3);
}

TEST(MjlsReport, LargePlatoonPrintsPerLinkLawInsteadOfModes) {
  const auto r = mjls_report(platoon_case(7));  // 15 comm links, 32768 modes
  EXPECT_EQ(r["modes"].get<double>(), 32768.0);
  ASSERT_TRUE(r["pi"].is_object());
  EXPECT_EQ(r["pi"]["link_up_probability"].size(), 15U);
  EXPECT_NEAR(r["pi"]["link_up_probability"][0].get<double>(), 0.75, 1e-12);
}

TEST(MjlsReport, UndecomposedPlatoonAgrees) {
  MjlsCommandOptions whole;
  whole.decompose = false;
  const auto split = mjls_report(platoon_case(4, 2.0));
  const auto full = mjls_report(platoon_case(4, 2.0), whole);
  EXPECT_FALSE(full.contains("blocks"));
  EXPECT_NEAR(split["rho_S"].get<double>(), full["rho_S"].get<double>(), 1e-9);
}

// Every link its own chain, so nothing lumps and follower 8's block has 2^7
// modes (Krylov); the radar-only floor dominates it.
CaseSpec distinct_links_case() {
  std::string links;
  for (int l = 0; l < 28; ++l) {
    const double du = 0.05 + 0.01 * l, ud = 0.5 - 0.01 * l;
    links += (l ? ", [" : "[") + std::to_string(1 - du) + ", " + std::to_string(du) + ", " +
             std::to_string(ud) + ", " + std::to_string(1 - ud) + "]";
  }
  return parse_case(R"({"N": 9, "Kp": 0.5, "Kd": 1, "T": 0.1, "links": [)" + links + "]}",
                    "case.json");
}

TEST(MjlsReport, DominatedBlocksAreMarkedAndEveryBlockSolvesThem) {
  MjlsCommandOptions every_block;
  every_block.platoon.prune_dominated_blocks = false;
  const auto pruned = mjls_report(distinct_links_case());
  const auto exact = mjls_report(distinct_links_case(), every_block);
  EXPECT_DOUBLE_EQ(pruned["rho_S"].get<double>(), 0.9025);
  EXPECT_DOUBLE_EQ(exact["rho_S"].get<double>(), 0.9025);
  EXPECT_EQ(pruned["certified"], true);
  ASSERT_EQ(pruned["blocks"].size(), exact["blocks"].size());
  int dominated = 0;
  for (std::size_t b = 0; b < pruned["blocks"].size(); ++b) {
    EXPECT_EQ(exact["blocks"][b]["dominated"], false) << b;
    if (pruned["blocks"][b]["dominated"] == true) {
      ++dominated;
      const double upper = pruned["blocks"][b]["certificate"]["upper"].get<double>();
      EXPECT_LT(upper, 0.9025) << b;
      EXPECT_GE(upper, exact["blocks"][b]["rho"].get<double>()) << b;
    }
  }
  EXPECT_GE(dominated, 1);
}

TEST(MjlsReport, GenericBlockTriangularCaseDecomposes) {
  const CaseSpec spec = parse_case(R"({"A": [[[0.5, 0], [0.3, 1.1]], [[0.9, 0], [2, 0.2]]],
                                      "P": [[0.6, 0.4], [0.5, 0.5]]})",
                                   "case.json");
  const auto r = mjls_report(spec);
  EXPECT_EQ(r["kind"], "generic");
  EXPECT_EQ(r["method"].get<std::string>().rfind("triangular+", 0), 0U);
  EXPECT_EQ(r["blocks"].size(), 2U);
  MjlsCommandOptions whole;
  whole.decompose = false;
  EXPECT_NEAR(r["rho_S"].get<double>(), mjls_report(spec, whole)["rho_S"].get<double>(), 1e-10);
  EXPECT_EQ(r["pi"].size(), 2U);
}

TEST(DropVariantReport, Fields) {
  const CaseSpec spec = parse_case(
      R"({"N": 5, "Kp": 40, "Kd": 4, "T": 0.1, "links": [[0.1, 0.9, 0.9, 0.1]]})", "case.json");
  const auto r = drop_variant_report(spec, 50);
  EXPECT_GT(r["rho_S"].get<double>(), 1.0);
  EXPECT_EQ(r["proposition_applies"], true);
  ASSERT_TRUE(r["n0"].is_number());
  EXPECT_GT(r["n0"].get<int>(), 1);
  EXPECT_LT(r["rho_variant"].get<double>(), 1.0);
  EXPECT_TRUE(r["slowdown_vs_original"].is_null());
  EXPECT_GT(r["slowdown_vs_bernoulli"].get<double>(), 1.0);
  EXPECT_EQ(r["search"].size(), r["n0"].get<std::size_t>());
  EXPECT_EQ(r["capped"], false);
}

TEST(SweepCsv, HeaderAndRows) {
  std::ostringstream out;
  write_sweep_csv(out, {{0.5, 0.4, 0.3}});
  EXPECT_EQ(out.str(), "eps,rho_markov,r2\n0.5,0.4,0.3\n");
}

}  // namespace
}  // namespace platoon::analyzer
