// Loss profiles switched at step boundaries: injected (apply_profile) and
// scheduled in the scenario; validation of injected payloads.
#include <gtest/gtest.h>

#include <fstream>

#include "platoon/core/channel_world.hpp"
#include "platoon_config.pb.h"

namespace platoon::core {
namespace {

Scenario ideal_scenario(const std::string& extra = "") {
  return parse_scenario("name: \"s\" vehicles: 5 duration_s: 10 seed: 3 desired_gap_m: 25 " +
                            extra + " channel { ideal {} }",
                        "switch.textproto");
}

std::vector<std::optional<BsmInfo>> in_formation(std::uint32_t k) {
  std::vector<std::optional<BsmInfo>> bsms;
  for (unsigned i = 0; i < 5; ++i) bsms.push_back(BsmInfo{i, k, -25.0 * i, 20.0, 0.0});
  return bsms;
}

ChannelUpdate lose_everything() {
  return ChannelUpdate{IidModel{1.0}, std::nullopt};
}

TEST(ProfileSwitch, TakesEffectAtTheStepBoundaryOnTheTargetedLinkOnly) {
  const Scenario s = ideal_scenario();
  ChannelWorld world(s);
  for (std::uint32_t k = 0; k < 3; ++k) world.step(k, in_formation(k));
  ProfileTarget t;
  t.scope = ProfileTarget::Scope::Link;
  t.sender = 1;
  t.receiver = 4;
  const SwitchResult r = world.apply_profile(t, lose_everything(), 3);
  ASSERT_TRUE(r.accepted) << r.reason;
  EXPECT_EQ(r.profile_id, 1u);
  EXPECT_EQ(r.effective_step, 3u);
  EXPECT_EQ(r.links, 1u);
  for (std::uint32_t k = 3; k < 6; ++k) {
    for (const LinkRow& e : world.step(k, in_formation(k)).events) {
      const bool switched = e.sender == 1 && e.receiver == 4;
      EXPECT_EQ(e.profile_id, switched ? 1u : 0u);
      EXPECT_EQ(e.outcome, switched ? LinkOutcome::Erased : LinkOutcome::Delivered);
    }
  }
  const ChannelCounters& c = world.counters();
  EXPECT_EQ(c.tx, 6u * 6u);
  EXPECT_EQ(c.tx, c.delivered + c.erased + c.unmodeled) << "nothing lost or double counted";
  EXPECT_EQ(c.erased, 3u);
}

TEST(ProfileSwitch, EveryScopeSelectsItsLinks) {
  const Scenario s = ideal_scenario();
  const auto switched_links = [&](ProfileTarget t) {
    ChannelWorld world(s);
    world.step(0, in_formation(0));
    EXPECT_TRUE(world.apply_profile(t, lose_everything(), 1).accepted);
    std::vector<std::pair<unsigned, unsigned>> out;
    for (const LinkRow& e : world.step(1, in_formation(1)).events) {
      if (e.profile_id != 0) out.emplace_back(e.sender, e.receiver);
    }
    return out;
  };
  using V = std::vector<std::pair<unsigned, unsigned>>;
  ProfileTarget all;
  EXPECT_EQ(switched_links(all).size(), 6u);
  ProfileTarget from0{ProfileTarget::Scope::Sender, 0, 0, 0, 0};
  EXPECT_EQ(switched_links(from0), (V{{0, 2}, {0, 3}, {0, 4}}));
  ProfileTarget to3{ProfileTarget::Scope::Receiver, 0, 3, 0, 0};
  EXPECT_EQ(switched_links(to3), (V{{0, 3}, {1, 3}}));
  ProfileTarget band{ProfileTarget::Scope::Distance, 0, 0, 60.0, 80.0};  // 75 m links
  EXPECT_EQ(switched_links(band), (V{{0, 3}, {1, 4}}));
}

TEST(ProfileSwitch, RejectedRequestsChangeNothing) {
  const Scenario s = ideal_scenario();
  ChannelWorld world(s);
  world.step(0, in_formation(0));
  const auto reject = [&](ProfileTarget t, const ChannelUpdate& u, const std::string& why) {
    const SwitchResult r = world.apply_profile(t, u, 1);
    EXPECT_FALSE(r.accepted);
    EXPECT_NE(r.reason.find(why), std::string::npos) << r.reason;
  };
  reject({ProfileTarget::Scope::Link, 3, 1, 0, 0}, lose_everything(), "3->1 is not a comm link");
  reject({ProfileTarget::Scope::Link, 0, 1, 0, 0}, lose_everything(), "0->1 is not a comm link");
  reject({ProfileTarget::Scope::Sender, 9, 0, 0, 0}, lose_everything(), "vehicle 9 is not in");
  reject({ProfileTarget::Scope::Sender, 4, 0, 0, 0}, lose_everything(), "sends on no comm link");
  reject({ProfileTarget::Scope::Distance, 0, 0, 200.0, 300.0}, lose_everything(),
         "no comm link matches");
  CongestionControl cc;
  cc.enabled = true;
  IpgProfile profile;
  profile.tables.push_back(IpgTable{0.0, Eigen::MatrixXd::Constant(10, 10, 0.1), {}});
  reject(ProfileTarget{}, ChannelUpdate{IpgMarkovModel{profile}, cc}, "congestion control");
  for (const LinkRow& e : world.step(1, in_formation(1)).events) {
    EXPECT_EQ(e.profile_id, 0u);
    EXPECT_EQ(e.outcome, LinkOutcome::Delivered);
  }
  EXPECT_EQ(world.apply_profile(ProfileTarget{}, lose_everything(), 2).profile_id, 1u)
      << "rejections consume no profile id";
}

TEST(ProfileSwitch, ScheduleSwitchesAndRevertsInTheReferenceRun) {
  const Scenario s = ideal_scenario(
      "schedule { from_s: 2 until_s: 4 target { receiver: 4 } channel { iid { loss_probability: "
      "1 } } }");
  ASSERT_EQ(s.schedule.size(), 1u);
  const RunRecord run = simulate_in_process(s);
  for (const LinkRow& e : run.links) {
    const bool window = e.step >= 20 && e.step < 40;
    if (e.receiver == 4) {
      EXPECT_EQ(e.outcome, window ? LinkOutcome::Erased : LinkOutcome::Delivered) << e.step;
      EXPECT_EQ(e.profile_id, e.step < 20 ? 0u : (window ? 1u : 2u)) << e.step;
    } else {
      EXPECT_EQ(e.outcome, LinkOutcome::Delivered);
      EXPECT_EQ(e.profile_id, 0u);
    }
  }
}

TEST(ProfileSwitch, ScheduleEntriesAreValidatedWithTheirPath) {
  const auto error_of = [](const std::string& extra) {
    try {
      ideal_scenario(extra);
    } catch (const ConfigError& e) {
      return e.field() + ": " + e.reason();
    }
    return std::string("accepted");
  };
  EXPECT_EQ(error_of("schedule { from_s: 1 target { link { sender: 2 receiver: 1 } } channel { "
                     "ideal {} } }")
                .rfind("schedule[0].target: 2->1 is not a comm link", 0),
            0u);
  EXPECT_EQ(error_of("schedule { from_s: 20 channel { ideal {} } }").rfind("schedule[0].from_s", 0),
            0u);
  EXPECT_EQ(error_of("schedule { from_s: 1 until_s: 0.5 channel { ideal {} } }")
                .rfind("schedule[0].until_s", 0),
            0u);
  EXPECT_EQ(error_of("schedule { from_s: 1 channel { ideal {} } } schedule { from_s: 1 channel { "
                     "iid { loss_probability: 2 } } }")
                .rfind("schedule[1].channel.iid.loss_probability", 0),
            0u);
}

TEST(ChannelUpdatePayload, LossProfileBytesBecomeAnIpgModelAndBadOnesNameTheField) {
  const Scenario s = ideal_scenario();
  const auto [format, bytes] =
      encode_profile_file(PLATOON_SOURCE_DIR "/profiles/high-cc.textproto");
  EXPECT_EQ(format, ProfileFormat::LossProfile);
  const ChannelUpdate u = parse_channel_update(format, bytes, "inject cmd-1", s);
  ASSERT_TRUE(std::holds_alternative<IpgMarkovModel>(u.model));
  EXPECT_TRUE(std::get<IpgMarkovModel>(u.model).profile.congestion_control);

  platoon::config::LossProfile bad;
  auto* table = bad.add_table();
  for (int r = 0; r < 10; ++r) {
    auto* row = table->add_row();
    for (int c = 0; c < 10; ++c) row->add_p(r == 3 ? 0.09 : 0.1);
  }
  try {
    parse_channel_update(ProfileFormat::LossProfile, bad.SerializeAsString(), "inject cmd-2", s);
    FAIL() << "accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), "inject cmd-2");
    EXPECT_EQ(e.field(), "channel.ipg_markov.profile.table[0].row[3]");
  }
  platoon::config::Channel trace;
  trace.mutable_trace_replay()->set_trace_file("x.csv");
  EXPECT_THROW(parse_channel_update(ProfileFormat::Channel, trace.SerializeAsString(), "c", s),
               ConfigError);
  EXPECT_THROW(parse_channel_update(ProfileFormat::Channel, "\xff\xff\xff", "c", s), ConfigError);
}

TEST(ChannelUpdatePayload, EncodesChannelTextAndRefusesNeither) {
  const std::string dir = ::testing::TempDir();
  std::ofstream(dir + "/ge.textproto")
      << "gilbert_elliott { p_good_to_bad: 0.1 p_bad_to_good: 0.5 loss_in_bad: 0.9 }\n"
         "congestion_control { enabled: true background_density_veh_per_m: 0.3 }\n";
  const auto [format, bytes] = encode_profile_file(dir + "/ge.textproto");
  EXPECT_EQ(format, ProfileFormat::Channel);
  const ChannelUpdate u = parse_channel_update(format, bytes, "ge", ideal_scenario());
  EXPECT_TRUE(std::holds_alternative<GilbertElliottModel>(u.model));
  ASSERT_TRUE(u.congestion_control);
  EXPECT_DOUBLE_EQ(u.congestion_control->background_density_veh_per_m, 0.3);
  std::ofstream(dir + "/junk.textproto") << "hello: world\n";
  try {
    encode_profile_file(dir + "/junk.textproto");
    FAIL() << "accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(e.reason().find("neither a LossProfile"), std::string::npos) << e.reason();
  }
}

}  // namespace
}  // namespace platoon::core
