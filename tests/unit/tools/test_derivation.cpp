// Unit tests of the profile derivation (tools/derive-profiles/derivation.*):
// the published-data fit, congestion control, the hidden link model and the
// exact IPG laws it implies.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <stdexcept>

#include "derivation.hpp"

namespace platoon::profiles {
namespace {

// DESIGN.md section 4 (Gonzalez-Martin et al. 2019), the reference the
// derivation must reproduce; an independent copy of the library's table.
struct Reference {
  Density density;
  std::array<double, 6> pdr;  // 50, 100, 200, 300, 400, 500 m
};
constexpr std::array<Reference, 3> kDesignTable{{
    {Density::Low, {0.986, 0.980, 0.968, 0.916, 0.715, 0.331}},
    {Density::Medium, {0.962, 0.945, 0.906, 0.784, 0.558, 0.247}},
    {Density::High, {0.949, 0.924, 0.844, 0.673, 0.451, 0.197}},
}};
constexpr std::array<double, 6> kDesignDistances{50, 100, 200, 300, 400, 500};

LinkHmm hmm_at(Density density, bool cc, double distance_m, const ModelParameters& params = {}) {
  const int itt = cc ? congestion_itt_ms(sensed_vehicles(density, params), params) : kSlotMs;
  return build_link_hmm(loss_breakdown(density, distance_m, itt, params), itt, params);
}

double row_sum(const Eigen::MatrixXd& m, Eigen::Index r) {
  return m.row(r).sum();
}

// ------------------------------------------------------ congestion control --

TEST(CongestionControl, IttIs100_160_240ForTheThreeDensities) {
  const ModelParameters params;
  EXPECT_DOUBLE_EQ(sensed_vehicles(Density::Low, params), 20.0);
  EXPECT_DOUBLE_EQ(sensed_vehicles(Density::Medium, params), 40.0);
  EXPECT_DOUBLE_EQ(sensed_vehicles(Density::High, params), 60.0);
  EXPECT_EQ(congestion_itt_ms(sensed_vehicles(Density::Low, params), params), 100);
  EXPECT_EQ(congestion_itt_ms(sensed_vehicles(Density::Medium, params), params), 160);
  EXPECT_EQ(congestion_itt_ms(sensed_vehicles(Density::High, params), params), 240);
  // The J2945/1 formula's clamps.
  EXPECT_EQ(congestion_itt_ms(0.0, params), 100);
  EXPECT_EQ(congestion_itt_ms(25.0, params), 100);
  EXPECT_EQ(congestion_itt_ms(150.0, params), 600);
  EXPECT_EQ(congestion_itt_ms(1000.0, params), 600);
}

TEST(CongestionControl, TransmitPatternQuantisesTheIttToSlots) {
  EXPECT_EQ(transmit_pattern(100), std::vector<bool>({true}));
  // 160 ms: 5 transmissions in 8 slots, gaps 2,1,2,1,2 (1.6 slots on average).
  EXPECT_EQ(transmit_pattern(160),
            std::vector<bool>({false, true, false, true, true, false, true, true}));
  // 240 ms: 5 transmissions in 12 slots, gaps of 2 or 3 (2.4 on average).
  const auto p240 = transmit_pattern(240);
  ASSERT_EQ(p240.size(), 12u);
  EXPECT_EQ(std::count(p240.begin(), p240.end(), true), 5);
  for (std::size_t k = 0; k < p240.size(); ++k)
    if (p240[k]) {
      EXPECT_FALSE(p240[(k + 1) % p240.size()]) << "gap of one slot at " << k;
    }
  EXPECT_EQ(transmit_pattern(600).size(), 6u);
  EXPECT_THROW(transmit_pattern(50), std::invalid_argument);
}

// ---------------------------------------------------------- loss breakdown --

TEST(LossBreakdown, LowDensityMatchesTheDesignBreakdown) {
  const ModelParameters params;
  // Half duplex 0.8 % everywhere; collisions 0.6 % at 50 m, 2.4 % at 200 m;
  // below sensing 0 up to 300 m, 16.9 % at 400 m, 59.4 % at 500 m.
  for (const double d : {25.0, 50.0, 200.0, 300.0, 400.0, 500.0, 700.0})
    EXPECT_DOUBLE_EQ(loss_breakdown(Density::Low, d, 100, params).half_duplex, 0.008);
  EXPECT_NEAR(loss_breakdown(Density::Low, 50, 100, params).collision, 0.006, 1e-12);
  EXPECT_NEAR(loss_breakdown(Density::Low, 200, 100, params).collision, 0.024, 1e-12);
  // DESIGN.md rounds to 7.0 %; the remainder to PDR 0.916 is assigned to collisions.
  EXPECT_NEAR(loss_breakdown(Density::Low, 300, 100, params).collision, 0.076, 1e-12);
  for (const double d : {25.0, 50.0, 100.0, 200.0, 300.0})
    EXPECT_EQ(loss_breakdown(Density::Low, d, 100, params).below_sensing, 0.0);
  EXPECT_NEAR(loss_breakdown(Density::Low, 400, 100, params).below_sensing, 0.169, 1e-12);
  EXPECT_NEAR(loss_breakdown(Density::Low, 500, 100, params).below_sensing, 0.594, 1e-12);
}

TEST(LossBreakdown, BelowSensingDoesNotDependOnDensityAndCausesSumToLoss) {
  const ModelParameters params;
  for (double d = 25; d <= 700; d += 25) {
    const double s = loss_breakdown(Density::Low, d, 100, params).below_sensing;
    for (const auto& ref : kDesignTable) {
      const LossBreakdown loss = loss_breakdown(ref.density, d, 100, params);
      EXPECT_DOUBLE_EQ(loss.below_sensing, s);
      EXPECT_GE(loss.collision, 0.0);
      EXPECT_NEAR(loss.pdr(), interpolated_pdr(ref.density, d), 1e-12) << d;
    }
  }
}

TEST(LossBreakdown, CongestionControlScalesOnlyCollisionsByLoad) {
  const ModelParameters params;
  const LossBreakdown base = loss_breakdown(Density::High, 175, 100, params);
  const LossBreakdown cc = loss_breakdown(Density::High, 175, 240, params);
  EXPECT_NEAR(cc.collision, base.collision * 100.0 / 240.0, 1e-15);
  EXPECT_DOUBLE_EQ(cc.half_duplex, base.half_duplex);
  EXPECT_DOUBLE_EQ(cc.below_sensing, base.below_sensing);
}

TEST(Pdr, InterpolationAndExtrapolationRules) {
  for (const auto& ref : kDesignTable) {
    for (std::size_t i = 0; i < kDesignDistances.size(); ++i)
      EXPECT_NEAR(interpolated_pdr(ref.density, kDesignDistances[i]), ref.pdr[i], 1e-15);
    EXPECT_EQ(interpolated_pdr(ref.density, 25), ref.pdr[0]);
    EXPECT_NEAR(interpolated_pdr(ref.density, 150), 0.5 * (ref.pdr[1] + ref.pdr[2]), 1e-15);
    const double ratio = ref.pdr[5] / ref.pdr[4];
    EXPECT_NEAR(interpolated_pdr(ref.density, 600), ref.pdr[5] * ratio, 1e-15);
    EXPECT_NEAR(interpolated_pdr(ref.density, 700), ref.pdr[5] * ratio * ratio, 1e-15);
  }
}

// -------------------------------------------------------- the link model --

TEST(LinkHmm, BasePerPacketPdrEqualsTheDesignTable) {
  for (const auto& ref : kDesignTable)
    for (std::size_t i = 0; i < 4; ++i) {  // 50 ... 300 m
      const LinkHmm hmm = hmm_at(ref.density, false, kDesignDistances[i]);
      EXPECT_NEAR(hmm.per_packet_pdr, ref.pdr[i], 0.005);
      EXPECT_NEAR(hmm.per_packet_pdr, ref.pdr[i], 1e-12);  // built from it
      EXPECT_NEAR(hmm.per_slot_delivery, ref.pdr[i], 1e-12);
    }
}

TEST(LinkHmm, IsStochasticAndStationaryWithTheIntendedConflictShare) {
  const ModelParameters params;
  for (const Density density : kDensities)
    for (const bool cc : {false, true})
      for (const double d : {25.0, 175.0, 400.0, 700.0}) {
        const LinkHmm hmm = hmm_at(density, cc, d);
        for (Eigen::Index r = 0; r < hmm.transition.rows(); ++r)
          EXPECT_NEAR(row_sum(hmm.transition, r), 1.0, 1e-14);
        const Eigen::VectorXd moved = (hmm.stationary.transpose() * hmm.transition).transpose();
        EXPECT_LT((moved - hmm.stationary).cwiseAbs().maxCoeff(), 1e-15);
        const int itt = cc ? congestion_itt_ms(sensed_vehicles(density, params), params) : 100;
        const LossBreakdown loss = loss_breakdown(density, d, itt, params);
        EXPECT_NEAR(hmm.conflict_share, loss.conflict() / params.conflict_loss, 1e-15);
        EXPECT_NEAR(hmm.per_packet_pdr, loss.pdr(), 1e-12);
        // Per slot = transmissions per slot x per packet.
        EXPECT_NEAR(hmm.per_slot_delivery,
                    hmm.per_packet_pdr * hmm.transmissions_per_period / hmm.period_slots, 1e-12);
      }
}

TEST(LinkHmm, ConflictEpisodesLastTheMeanReselectionPeriod) {
  const LinkHmm hmm = hmm_at(Density::High, false, 175);
  // Base: one hidden step per transmission; conflict (index 1) exits w.p. 1/10.
  EXPECT_NEAR(hmm.transition(1, 0), 0.1, 1e-15);
  EXPECT_NEAR(1.0 / hmm.transition(1, 0), 10.0, 1e-12);
}

TEST(LinkHmm, RejectsInfeasibleParameters) {
  ModelParameters params;
  params.conflict_loss = 0.3;  // high density, 400 m: (h + c)/0.3 > 1
  EXPECT_THROW(hmm_at(Density::High, false, 400, params), std::invalid_argument);
  params = {};
  params.mean_conflict_tx = 0.5;
  EXPECT_THROW(validate(params), std::invalid_argument);
}

// ------------------------------------------------------------- IPG laws --

// Pr(G > 10) small enough that the paper's truncation is immaterial.
constexpr double kNegligibleTail = 1e-3;

TEST(GapLaw, UntruncatedMeanGapIsTheInverseDeliveryRatio) {
  // Palm inversion: the mean gap between deliveries is 1 / (deliveries per
  // slot), exactly, for Base and CC alike -- checked two independent ways.
  for (const Density density : kDensities)
    for (const bool cc : {false, true})
      for (double d = 25; d <= 700; d += 75) {
        const LinkHmm hmm = hmm_at(density, cc, d);
        const double expected = 1.0 / hmm.per_slot_delivery;
        EXPECT_NEAR(mean_gap_untruncated(hmm), expected, 1e-9 * expected);
        // Series sum_g g Pr(G = g) over a horizon long enough for the tail.
        const Eigen::VectorXd law = gap_marginal(hmm, 6000);
        EXPECT_NEAR(law.sum(), 1.0, 1e-9);
        EXPECT_NEAR(mean_gap(law), expected, 1e-9 * expected) << d;
      }
}

TEST(GapLaw, PairLawHasTheMarginalAsBothMarginals) {
  // Stationarity of the un-truncated gap chain: summing Pr(g, g') over g
  // (or g') gives Pr(G = g'), so its stationary law is the marginal and
  // 1/E[g] equals the delivery ratio before the >10 truncation.
  for (const bool cc : {false, true}) {
    const LinkHmm hmm = hmm_at(Density::High, cc, 300);
    const int n = 400;
    const Eigen::MatrixXd joint = gap_pair_law(hmm, n);
    const Eigen::VectorXd marginal = gap_marginal(hmm, n);
    for (int g = 0; g < 10; ++g) {
      EXPECT_NEAR(joint.row(g).sum(), marginal(g), 1e-12);
      EXPECT_NEAR(joint.col(g).sum(), marginal(g), 1e-12);
    }
  }
}

TEST(GapLaw, TruncationEffectIsSmallWhenLongGapsAreRareAndAlwaysRaisesDelivery) {
  for (const Density density : kDensities)
    for (const bool cc : {false, true})
      for (double d = 25; d <= 700; d += 25) {
        const LinkHmm hmm = hmm_at(density, cc, d);
        const DerivedTpm tpm = derive_tpm(hmm);
        const double table_ratio = 1.0 / mean_gap(stationary_law(tpm.tpm));
        // Omitting gaps above 1000 ms can only shorten the gaps.
        EXPECT_GE(table_ratio, hmm.per_slot_delivery * (1.0 - 1e-12)) << d;
        // Where the published PDR is used for validation (Base, <= 300 m)
        // long gaps are rare, so the truncation is immaterial there.
        if (!cc && d <= 300) {
          EXPECT_LE(tpm.tail_mass, kNegligibleTail) << d;
        }
        if (tpm.tail_mass <= kNegligibleTail) {
          EXPECT_NEAR(table_ratio, hmm.per_slot_delivery, 0.005) << d;
        }
      }
}

TEST(Tpm, RowsStochasticWithUniqueStationaryLaw) {
  for (const Density density : kDensities)
    for (const bool cc : {false, true})
      for (double d = 25; d <= 700; d += 25) {
        const DerivedTpm tpm = derive_tpm(hmm_at(density, cc, d));
        ASSERT_EQ(tpm.tpm.rows(), kGapStates);
        ASSERT_EQ(tpm.tpm.cols(), kGapStates);
        for (Eigen::Index r = 0; r < kGapStates; ++r) {
          EXPECT_NEAR(row_sum(tpm.tpm, r), 1.0, 1e-12);
          EXPECT_GE(tpm.tpm.row(r).minCoeff(), 0.0);
        }
        EXPECT_EQ(closed_class_count(tpm.tpm), 1);
      }
}

TEST(Tpm, ImpossibleGapStatesGetTheMarginalLaw) {
  // ITT 240 ms: gaps of 1 and 6 slots cannot occur (pattern gaps 2,3,2,2,3).
  const DerivedTpm tpm = derive_tpm(hmm_at(Density::High, true, 175));
  EXPECT_FALSE(tpm.occurs[0]);
  EXPECT_FALSE(tpm.occurs[5]);
  for (const int g : {1, 2, 3, 4, 6, 7, 8, 9}) EXPECT_TRUE(tpm.occurs[static_cast<std::size_t>(g)]);
  EXPECT_LT((tpm.tpm.row(0).transpose() - tpm.marginal).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_EQ(tpm.tpm.col(0).maxCoeff(), 0.0);  // never entered
  const Eigen::VectorXd mu = stationary_law(tpm.tpm);
  EXPECT_EQ(mu(0), 0.0);
  EXPECT_EQ(mu(5), 0.0);
}

// Margin for "the rows differ": 20 times the 0.005 to which the tables must
// reproduce the published PDR, so the difference is a property of the model
// and not of rounding or fitting error. (An i.i.d. model gives exactly 0.)
constexpr double kRowDifferenceMargin = 0.1;

TEST(TimeCorrelation, HighDensityRowsDifferWhileIidRowsAreIdentical) {
  const ModelParameters params;
  for (double d = 25; d <= 300; d += 25) {
    const LinkHmm hmm = hmm_at(Density::High, false, d);
    const DerivedTpm tpm = derive_tpm(hmm);
    EXPECT_GT(tpm.tpm(0, 0) - tpm.tpm(4, 0), kRowDifferenceMargin) << d;

    // i.i.d. losses with the same PDR: every row is the same geometric law.
    LossBreakdown iid;
    iid.below_sensing = 1.0 - hmm.per_packet_pdr;
    const DerivedTpm flat = derive_tpm(build_link_hmm(iid, 100, params));
    for (Eigen::Index r = 1; r < kGapStates; ++r)
      EXPECT_LT((flat.tpm.row(r) - flat.tpm.row(0)).cwiseAbs().maxCoeff(), 1e-12);
    // ... the geometric law truncated to 1..10: p / (1 - (1-p)^10).
    const double p = hmm.per_packet_pdr;
    EXPECT_NEAR(flat.tpm(0, 0), p / (1.0 - std::pow(1.0 - p, kGapStates)), 1e-12);
  }
}

TEST(TimeCorrelation, LossFreeConflictWouldMakeBaseGapsARenewalProcess) {
  // With conflict_loss = 1 a delivery reveals the clear state, so the next
  // gap does not depend on the last one: this is why conflict_loss < 1.
  ModelParameters params;
  params.conflict_loss = 1.0;
  const DerivedTpm tpm = derive_tpm(hmm_at(Density::High, false, 175, params));
  for (Eigen::Index r = 1; r < kGapStates; ++r)
    EXPECT_LT((tpm.tpm.row(r) - tpm.tpm.row(0)).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(TimeCorrelation, LongGapsAreFollowedByLongGaps) {
  // Positive correlation: after a gap of 5 a gap of >= 2 is likelier than
  // after a gap of 1 (Base, every density, up to 300 m).
  for (const Density density : kDensities)
    for (double d = 25; d <= 300; d += 25) {
      const DerivedTpm tpm = derive_tpm(hmm_at(density, false, d));
      EXPECT_GT(1.0 - tpm.tpm(4, 0), 1.0 - tpm.tpm(0, 0));
    }
}

// ------------------------------------------------------------ qualitative --

TEST(Qualitative, PerPacketPdrDecreasesWithDistanceAndBaseWithDensity) {
  for (const Density density : kDensities)
    for (const bool cc : {false, true}) {
      double previous = 1.0;
      for (double d = 25; d <= 700; d += 25) {
        const double pdr = hmm_at(density, cc, d).per_packet_pdr;
        if (d <= 50) {
          EXPECT_LE(pdr, previous);
        } else {
          EXPECT_LT(pdr, previous) << d;
        }
        previous = pdr;
      }
    }
  for (double d = 25; d <= 700; d += 25) {
    EXPECT_GT(hmm_at(Density::Low, false, d).per_packet_pdr,
              hmm_at(Density::Medium, false, d).per_packet_pdr);
    EXPECT_GT(hmm_at(Density::Medium, false, d).per_packet_pdr,
              hmm_at(Density::High, false, d).per_packet_pdr);
    // Under CC deliveries per step still fall with density (longer ITT).
    EXPECT_GT(hmm_at(Density::Low, true, d).per_slot_delivery,
              hmm_at(Density::Medium, true, d).per_slot_delivery);
    EXPECT_GT(hmm_at(Density::Medium, true, d).per_slot_delivery,
              hmm_at(Density::High, true, d).per_slot_delivery);
  }
}

TEST(ChainUtilities, StationaryLawAndClasses) {
  Eigen::MatrixXd p(3, 3);
  p << 0.5, 0.5, 0.0, 0.25, 0.5, 0.25, 0.0, 0.5, 0.5;
  const Eigen::VectorXd mu = stationary_law(p);
  EXPECT_NEAR(mu(0), 0.25, 1e-15);
  EXPECT_NEAR(mu(1), 0.5, 1e-15);
  EXPECT_NEAR(mu(2), 0.25, 1e-15);
  EXPECT_EQ(closed_class_count(p), 1);
  Eigen::MatrixXd two = Eigen::MatrixXd::Identity(3, 3);
  EXPECT_EQ(closed_class_count(two), 3);
  EXPECT_THROW(stationary_law(two), std::invalid_argument);
  EXPECT_DOUBLE_EQ(mean_gap(mu), 2.0);
}

}  // namespace
}  // namespace platoon::profiles
