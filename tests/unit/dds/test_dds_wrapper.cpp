// The RAII wrapper over the Cyclone C API, against the real library on a
// loopback-only configuration (domain ids 150-159 are this file's).
#include <gtest/gtest.h>

#include <atomic>
#include <thread>
#include <vector>

#include "platoon/dds/convert.hpp"
#include "platoon/dds/wire.hpp"

namespace platoon::dds {
namespace {

using namespace std::chrono_literals;

// Discovery inside one process still takes a moment: up to a second for the
// writer to match its reader.
template <class T>
void wait_until_matched(const Writer<T>& writer) {
  for (int i = 0; i < 200 && writer.matched() < 1; ++i) std::this_thread::sleep_for(5ms);
}

TEST(DdsCheck, PassesValidCodesAndThrowsWithContextOnErrors) {
  EXPECT_EQ(check(5, "anything"), 5);
  try {
    check(DDS_RETCODE_BAD_PARAMETER, "dds_create_thing for vehicle 3");
    FAIL() << "no exception";
  } catch (const DdsError& e) {
    EXPECT_EQ(e.code(), DDS_RETCODE_BAD_PARAMETER);
    EXPECT_NE(std::string(e.what()).find("dds_create_thing for vehicle 3"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("Bad Parameter"), std::string::npos) << e.what();
  }
}

TEST(DdsEntity, DeletesItsHandleOnceAndMovesOwnership) {
  const std::string xml = loopback_config_xml();
  Participant participant(150, xml);
  dds_entity_t raw = 0;
  {
    Entity topic(check(
        dds_create_topic(participant.get(), &platoon_wire_Bsm_desc, "t/owned", nullptr, nullptr),
        "create"));
    raw = topic.get();
    Entity moved(std::move(topic));
    EXPECT_FALSE(topic);
    EXPECT_EQ(moved.get(), raw);
    // Still alive while owned.
    EXPECT_GE(dds_get_parent(raw), 0);
  }
  EXPECT_LT(dds_get_parent(raw), 0) << "the handle must be deleted by the owner";
}

TEST(DdsParticipant, RefusesAMalformedConfiguration) {
  EXPECT_THROW(Participant(151,
                           "<CycloneDDS><Domain><General><NoSuchElement/></General>"
                           "</Domain></CycloneDDS>"),
               DdsError);
}

TEST(DdsParticipant, SecondParticipantOnTheSameDomainReusesIt) {
  const std::string xml = loopback_config_xml();
  Participant a(152, xml);
  Participant b(152, xml);
  EXPECT_NE(a.get(), b.get());
}

TEST(DdsTyped, WriterToReaderRoundTripWithWaitSet) {
  Participant participant(153, loopback_config_xml());
  Topic<platoon_wire_RxFrame> topic(participant, topics::RxFrame::name(3));
  Reader<platoon_wire_RxFrame> reader(participant, topic, Qos::lossless());
  Writer<platoon_wire_RxFrame> writer(participant, topic, Qos::lossless());
  WaitSet waitset(participant);
  waitset.attach(reader);
  wait_until_matched(writer);
  ASSERT_EQ(writer.matched(), 1u);
  ASSERT_EQ(reader.matched(), 1u);

  EXPECT_EQ(waitset.wait(20ms), 0) << "nothing written yet: times out";

  core::RxContent content;
  content.step = 42;
  content.radar = core::RadarMeasurement{24.5, -0.25};
  content.delivered.push_back(core::BsmInfo{0, 42, 100.0, 20.0, 0.5});
  content.delivered.push_back(core::BsmInfo{1, 42, 75.0, 19.5, -0.5});
  std::vector<platoon_wire_DeliveredBsm> storage;
  ASSERT_EQ(writer.write(to_wire(3, content, 0.1, storage)), DDS_RETCODE_OK);
  EXPECT_GT(waitset.wait(2s), 0);

  std::vector<core::RxContent> got;
  EXPECT_EQ(reader.take_each([&](const platoon_wire_RxFrame& f) {
    EXPECT_EQ(f.receiver, 3);
    EXPECT_EQ(f.delivered._buffer[1].generation_time_ns, 4'200'000'000LL);
    got.push_back(from_wire(f));
  }),
            1);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].step, 42u);
  ASSERT_TRUE(got[0].radar);
  EXPECT_DOUBLE_EQ(got[0].radar->gap_m, 24.5);
  ASSERT_EQ(got[0].delivered.size(), 2u);
  EXPECT_EQ(got[0].delivered[1].sender, 1u);
  EXPECT_DOUBLE_EQ(got[0].delivered[1].a_mps2, -0.5);
  EXPECT_EQ(reader.take_each([](const platoon_wire_RxFrame&) {}), 0) << "taken means gone";
}

TEST(DdsTyped, TakeEachDrainsMoreThanOneBatch) {
  Participant participant(154, loopback_config_xml());
  Topic<platoon_wire_Bsm> topic(participant, topics::Bsm::name());
  Reader<platoon_wire_Bsm> reader(participant, topic, Qos::lossless());
  Writer<platoon_wire_Bsm> writer(participant, topic, Qos::lossless());
  wait_until_matched(writer);
  for (std::uint32_t k = 0; k < 150; ++k) {
    ASSERT_EQ(writer.write(to_wire(core::BsmInfo{7, k, 1.0 * k, 2.0, 0.0}, 0.1)), DDS_RETCODE_OK);
  }
  std::vector<std::uint32_t> seqs;
  for (int i = 0; i < 100 && seqs.size() < 150; ++i) {
    ASSERT_GE(reader.take_each([&](const platoon_wire_Bsm& b) { seqs.push_back(b.seq); }), 0);
    if (seqs.size() < 150) std::this_thread::sleep_for(5ms);
  }
  ASSERT_EQ(seqs.size(), 150u) << "keep-all reliable: nothing dropped";
  for (std::uint32_t k = 0; k < 150; ++k) EXPECT_EQ(seqs[k], k) << "in order";
}

TEST(DdsTyped, TransientLocalGivesTheLastSampleToALateReader) {
  Participant participant(155, loopback_config_xml());
  Topic<platoon_wire_RunStatus> topic(participant, topics::RunStatus::name());
  Writer<platoon_wire_RunStatus> writer(participant, topic, Qos::latest_state());
  ASSERT_EQ(writer.write(platoon_wire_RunStatus{
                platoon_wire_PHASE_RUNNING, 1, 0, 0, 0, 0, 0, 0, 0, {}, 0, 0, 1}),
            DDS_RETCODE_OK);
  ASSERT_EQ(writer.write(platoon_wire_RunStatus{
                platoon_wire_PHASE_FINISHED, 9, 6, 5, 1, 0, 0, 0, 0, {}, 0, 0, 1}),
            DDS_RETCODE_OK);
  Reader<platoon_wire_RunStatus> late(participant, topic, Qos::latest_state());
  std::optional<platoon_wire_RunStatus> got;
  for (int i = 0; i < 200 && !got; ++i) {
    ASSERT_GE(late.take_each([&](const platoon_wire_RunStatus& s) { got = s; }), 0);
    if (!got) std::this_thread::sleep_for(5ms);
  }
  ASSERT_TRUE(got);
  EXPECT_EQ(got->phase, platoon_wire_PHASE_FINISHED);
  EXPECT_EQ(got->step, 9u);
}

// What vehicle-agent relies on: a listener installed on a reader that
// already exists is called for data written after it, and once removed it
// is not called again.
TEST(DdsTyped, ListenerSetOnAnExistingReaderSeesNewDataUntilRemoved) {
  Participant participant(156, loopback_config_xml());
  Topic<platoon_wire_Bsm> topic(participant, topics::Bsm::name());
  Reader<platoon_wire_Bsm> reader(participant, topic, Qos::lossless());
  Writer<platoon_wire_Bsm> writer(participant, topic, Qos::lossless());
  wait_until_matched(writer);
  ASSERT_EQ(writer.matched(), 1u);

  struct Seen {
    explicit Seen(Reader<platoon_wire_Bsm>& r) : reader(r) {}
    Reader<platoon_wire_Bsm>& reader;
    std::atomic<int> calls{0};
    std::vector<std::uint32_t> seqs;  // written by the callback only
  } seen(reader);
  Listener listener(&seen);
  listener.on_data_available([](dds_entity_t, void* arg) {
    Seen& s = *static_cast<Seen*>(arg);
    (void)s.reader.take_each([&](const platoon_wire_Bsm& b) { s.seqs.push_back(b.seq); });
    ++s.calls;
  });
  reader.set_listener(&listener);
  const auto write = [&](std::uint32_t k) {
    ASSERT_EQ(writer.write(to_wire(core::BsmInfo{2, k, 1.0, 2.0, 0.0}, 0.1)), DDS_RETCODE_OK);
  };
  write(1);
  write(2);
  for (int i = 0; i < 200 && seen.calls < 2; ++i) std::this_thread::sleep_for(5ms);
  ASSERT_GE(seen.calls.load(), 1);
  reader.set_listener(nullptr);  // returns once no callback runs
  EXPECT_EQ(seen.seqs, (std::vector<std::uint32_t>{1, 2})) << "taken in the callback, in order";

  const int calls = seen.calls;
  write(3);
  std::this_thread::sleep_for(50ms);
  EXPECT_EQ(seen.calls.load(), calls) << "no callback after the listener was removed";
  std::vector<std::uint32_t> left;
  EXPECT_EQ(reader.take_each([&](const platoon_wire_Bsm& b) { left.push_back(b.seq); }), 1);
  EXPECT_EQ(left, (std::vector<std::uint32_t>{3})) << "the sample waits in the reader";
}

TEST(DdsConvert, LinkAndStateRowsRoundTrip) {
  const core::LinkRow row{12, 1,     4, 12, core::LinkOutcome::Erased, core::LossReason::IpgGap,
                          3,  350.25};
  const core::LinkRow back = from_wire(to_wire(row));
  EXPECT_EQ(back.step, row.step);
  EXPECT_EQ(back.sender, row.sender);
  EXPECT_EQ(back.receiver, row.receiver);
  EXPECT_EQ(back.outcome, row.outcome);
  EXPECT_EQ(back.reason, row.reason);
  EXPECT_EQ(back.ipg_state, row.ipg_state);
  EXPECT_DOUBLE_EQ(back.distance_m, row.distance_m);
  const core::StateRow s{5, 2, -50.0, 20.0, 0.1, -0.2};
  const core::StateRow sb = from_wire(to_wire(s));
  EXPECT_EQ(sb.vehicle, 2u);
  EXPECT_DOUBLE_EQ(sb.u_mps2, -0.2);
}

TEST(DdsConvert, WireEnumsMatchTheCoreEnums) {
  // The conversion casts between the IDL enums and the core enums.
  EXPECT_EQ(static_cast<int>(core::LinkOutcome::Unmodeled), platoon_wire_OUTCOME_UNMODELED);
  EXPECT_EQ(static_cast<int>(core::LossReason::DdsGap), platoon_wire_REASON_DDS_GAP);
  EXPECT_EQ(static_cast<int>(core::LossReason::NotScheduled), platoon_wire_REASON_NOT_SCHEDULED);
  EXPECT_EQ(static_cast<int>(core::LossReason::GeBad), platoon_wire_REASON_GE_BAD);
}

}  // namespace
}  // namespace platoon::dds

namespace platoon::dds {
namespace {

TEST(DdsConvert, ProfileTargetsRoundTripForEveryScope) {
  using Scope = core::ProfileTarget::Scope;
  for (Scope scope : {Scope::All, Scope::Link, Scope::Sender, Scope::Receiver, Scope::Distance}) {
    const core::ProfileTarget t{scope, 2, 4, 50.0, 150.0};
    platoon_wire_ProfileCommand command{};
    set_target(command, t);
    const core::ProfileTarget back = target_of(command);
    EXPECT_EQ(back.scope, scope);
    EXPECT_EQ(back.sender, 2u);
    EXPECT_EQ(back.receiver, 4u);
    EXPECT_DOUBLE_EQ(back.max_m, 150.0);
  }
}

}  // namespace
}  // namespace platoon::dds
