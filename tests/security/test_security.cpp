// DDS Security with real processes on real Cyclone DDS (the Debian security
// plugins) on loopback, with a throwaway PKI from scripts/make-pki.sh
// (domains 180-187 are this file's):
//  - a secure lockstep run gives the very traces of the plain run;
//  - a plain participant on the domain of a secure run receives nothing,
//    while an authenticated monitor receives everything;
//  - the gateway forwards a vehicle's commands only from that vehicle's agent
//    identity: a plain participant's never arrive, another agent's are
//    refused and counted, an identity without the permission cannot even
//    create the writer;
//  - `platoon run --dashboard` on a secure run: the dashboard joins as its
//    own identity and shows the run; without that identity the run fails at
//    setup;
//  - a broken PKI fails at setup, exit 2, naming the file.
// The gateway runs in this process (GatewayApp over a recording bus: the
// machines have no SocketCAN, docs/can.md) with its own secure participant;
// everybody else is a process of its own.
#include <gtest/gtest.h>
#include <sys/eventfd.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <regex>
#include <thread>

#include "../integration/process_support.hpp"
#include "platoon/can/codec.hpp"
#include "platoon/core/scenario.hpp"
#include "platoon/dds/participant.hpp"
#include "platoon/dds/security.hpp"
#include "platoon/gateway/gateway_app.hpp"
#include "platoon/launcher/child_process.hpp"
// Last: cpp-httplib pulls in <resolv.h>, whose _res macro breaks Eigen.
#include <httplib.h>

namespace platoon::test {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

// One PKI for the whole test program (making it takes about a second),
// removed when the program ends.
fs::path pki_dir() {
  return fs::temp_directory_path() / ("platoon-test-pki-" + std::to_string(getpid()));
}
const fs::path& pki() {
  static const fs::path dir = [] {
    const fs::path d = pki_dir();
    fs::remove_all(d);
    const CommandResult r = run_command(
        {(kSourceDir / "scripts" / "make-pki.sh").string(), d.string(), "--vehicles", "5"}, 60s,
        d.string() + ".log");
    EXPECT_EQ(r.exit_code, 0) << r.output;
    return d;
  }();
  return dir;
}
struct PkiCleanup : ::testing::Environment {
  void TearDown() override {
    fs::remove_all(pki_dir());
    fs::remove(pki_dir().string() + ".log");
  }
};
[[maybe_unused]] ::testing::Environment* const kPkiCleanup =
    ::testing::AddGlobalTestEnvironment(new PkiCleanup);

// A copy of the PKI to break.
fs::path pki_copy(const fs::path& where) {
  fs::copy(pki(), where, fs::copy_options::recursive);
  return where;
}

fs::path scenario(const std::string& name) {
  return kSourceDir / "scenarios" / (name + ".textproto");
}

// The security runs all use the best case.
CommandResult run_best(const fs::path& out, int domain, std::vector<std::string> extra = {}) {
  return platoon_run(scenario("best"), out, domain, extra);
}

std::vector<std::string> probe(int domain, std::vector<std::string> identity,
                               std::vector<std::string> command) {
  std::vector<std::string> argv = {(kBinDir / "security-probe").string(), "--domain",
                                   std::to_string(domain)};
  argv.insert(argv.end(), identity.begin(), identity.end());
  argv.insert(argv.end(), command.begin(), command.end());
  return argv;
}
std::vector<std::string> as(const std::string& identity) {
  return {"--secure", pki().string(), "--identity", identity};
}
const std::vector<std::string> kPlain = {};

template <class P>
bool eventually(P pred, std::chrono::milliseconds timeout = 20s) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    if (pred()) return true;
    std::this_thread::sleep_for(10ms);
  }
  return pred();
}

// A `security-probe listen` process: started before a run, stopped after it;
// its counts per topic.
class Listener {
 public:
  Listener(const std::string& name, int domain, std::vector<std::string> identity,
           const fs::path& dir)
      : log_(dir / (name + ".log")),
        child_(name, probe(domain, std::move(identity), {"listen"}), log_) {
    EXPECT_TRUE(eventually([&] { return read_file(log_).find("listening") != std::string::npos; }))
        << name << ": " << read_file(log_);
  }
  // Stops the listener; samples it took per topic.
  std::map<std::string, unsigned long> stop() {
    child_.terminate();
    std::map<std::string, unsigned long> samples;
    const std::string text = read_file(log_);
    const std::regex line(R"(topic (\S+) readers (\d) matched \d+ samples (\d+))");
    for (std::sregex_iterator it(text.begin(), text.end(), line), end; it != end; ++it) {
      EXPECT_EQ((*it)[2], "1") << "the listener's reader for " << (*it)[1] << " was refused";
      samples[(*it)[1]] = std::stoul((*it)[3]);
    }
    EXPECT_EQ(samples.size(), 8u) << text;  // Bsm, AccelCommand, VehicleState, RxFrame/0..4
    return samples;
  }

 private:
  fs::path log_;
  launcher::ChildProcess child_;
};

TEST(SecureRun, GivesTheTracesOfThePlainRun) {
  TempDir dir("secure-traces");
  const CommandResult plain = run_best(dir.path() / "plain", 180);
  ASSERT_EQ(plain.exit_code, 0) << plain.output;
  const CommandResult secure = run_best(dir.path() / "secure", 181, {"--secure", pki().string()});
  ASSERT_EQ(secure.exit_code, 0) << secure.output;
  EXPECT_EQ(read_file(dir.path() / "secure" / "states.csv"),
            read_file(dir.path() / "plain" / "states.csv"));
  EXPECT_EQ(read_file(dir.path() / "secure" / "links.csv"),
            read_file(dir.path() / "plain" / "links.csv"));
  // Each child ran as its own identity.
  for (const auto& [log, identity] : {std::pair{"channel-emulator.log", "emulator"},
                                      std::pair{"vehicle-agent-3.log", "agent-3"}}) {
    EXPECT_NE(read_file(dir.path() / "secure" / "logs" / log)
                  .find(std::string("DDS Security on: identity ") + identity + " of "),
              std::string::npos)
        << log;
  }
}

// The best case on the realtime clock for `seconds`, written into `dir`.
// A listener that was there before the run is found by the agents only at
// its next announcement (SPDPInterval 1 s: the agents announce to the hubs
// alone, dds/participant.hpp), and a lockstep run of the best case is over
// in well under a second; on the wall clock every listener hears seconds of
// the run whatever the load.
fs::path realtime_best(const fs::path& dir, int seconds) {
  std::string text = read_file(scenario("best"));
  const auto replace = [&](const std::string& from, const std::string& to) {
    const auto at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
  };
  replace("duration_s: 60", "duration_s: " + std::to_string(seconds));
  replace("clock: LOCKSTEP", "clock: REALTIME");
  replace("\"../profiles/", "\"" + (kSourceDir / "profiles").string() + "/");
  fs::create_directories(dir);
  const fs::path file = dir / "best-realtime.textproto";
  std::ofstream(file) << text;
  return file;
}

TEST(SecureRun, APlainParticipantOnItsDomainReceivesNothing) {
  TempDir dir("secure-eavesdrop");
  const fs::path best = realtime_best(dir.path(), 4);
  // Control: on a plain run the same plain listener hears everything.
  {
    Listener plain("plain-on-plain", 182, kPlain, dir.path());
    const CommandResult r = platoon_run(best, dir.path() / "plain", 182);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    for (const auto& [topic, n] : plain.stop()) EXPECT_GT(n, 0u) << topic;
  }
  Listener eavesdropper("plain-on-secure", 183, kPlain, dir.path());
  Listener monitor("analyzer-on-secure", 183, as("analyzer"), dir.path());
  const CommandResult r =
      platoon_run(best, dir.path() / "secure", 183, {"--secure", pki().string()});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const auto& [topic, n] : eavesdropper.stop()) EXPECT_EQ(n, 0u) << topic;
  // The authenticated monitor (read access to every topic) was on the same
  // domain at the same time and heard the run.
  for (const auto& [topic, n] : monitor.stop()) EXPECT_GT(n, 0u) << topic;
}

// `platoon run --dashboard 0 --secure PKI`: the dashboard is one more
// participant of the secure domain, as the PKI's "dashboard" identity (read
// every topic, write ProfileCommand). Its page's data comes over that domain:
// the snapshot the page polls follows the run's steps.
TEST(SecureRun, TheDashboardJoinsAsItsOwnIdentityAndShowsTheRun) {
  TempDir dir("secure-dashboard");
  const fs::path best = realtime_best(dir.path(), 6);
  const fs::path log = dir.path() / "platoon.log";
  launcher::ChildProcess run(
      "platoon",
      {(kBinDir / "platoon").string(), "run", best.string(), "--out", (dir.path() / "out").string(),
       "--domain", "187", "--secure", pki().string(), "--dashboard", "0"},
      log);
  std::smatch url;
  const std::regex url_line(R"(dashboard: http://127\.0\.0\.1:(\d+)/#token=)");
  std::string text;
  ASSERT_TRUE(eventually([&] {
    text = read_file(log);
    return std::regex_search(text, url, url_line);
  })) << text;
  httplib::Client client("127.0.0.1", std::stoi(url[1]));
  std::uint64_t newest = 0;
  const bool follows = eventually([&] {
    const auto res = client.Get("/api/snapshot");
    if (!res || res->status != 200) return false;
    const auto status = nlohmann::json::parse(res->body)["status"];
    if (!status["newest_step"].is_number()) return false;
    newest = status["newest_step"].get<std::uint64_t>();
    return newest >= 10;
  });
  EXPECT_TRUE(follows) << "newest step on the page " << newest;
  ASSERT_TRUE(eventually([&] { return run.poll().has_value(); }, 60s)) << read_file(log);
  EXPECT_EQ(WEXITSTATUS(*run.poll()), 0) << read_file(log);
  const std::string dashboard_log = read_file(dir.path() / "out" / "logs" / "dashboard.log");
  EXPECT_NE(dashboard_log.find("DDS Security on: identity dashboard of " + pki().string()),
            std::string::npos)
      << dashboard_log;
}

// The gateway's bus: every frame written, nothing to read.
class RecordingBus final : public can::CanBus {
 public:
  explicit RecordingBus(std::vector<can::Frame>& frames, std::mutex& mutex)
      : frames_(frames), mutex_(mutex), fd_(::eventfd(0, EFD_NONBLOCK)) {}
  ~RecordingBus() override { ::close(fd_); }
  int fd() const override { return fd_; }
  can::IoStatus write(const can::Frame& f) override {
    std::lock_guard lock(mutex_);
    frames_.push_back(f);
    return can::IoStatus::Ok;
  }
  can::IoStatus read(can::Frame&) override { return can::IoStatus::WouldBlock; }
  int last_errno() const override { return 0; }

 private:
  std::vector<can::Frame>& frames_;
  std::mutex& mutex_;
  int fd_;
};

class SecureGateway : public ::testing::Test {
 protected:
  static constexpr int kDomain = 184;
  void SetUp() override {
    gateway::GatewayConfig config;
    config.vehicles = {0, 1};
    config.dds.domain_id = kDomain;
    config.dds_config_xml = dds::secure_config_xml(dds::loopback_config_xml(), {pki(), "gateway"});
    for (unsigned v : config.vehicles) {
      config.commanders[v] = dds::identity_prefix(
          dds::identity_files({pki(), "agent-" + std::to_string(v)}).certificate);
    }
    config.envelope.watchdog_timeout = 60s;  // only the commands' frames on the bus
    config.bus_factory = [this](std::string&) -> std::unique_ptr<can::CanBus> {
      return std::make_unique<RecordingBus>(frames_, mutex_);
    };
    app_ = std::make_unique<gateway::GatewayApp>(config);
    loop_ = std::thread([this] { EXPECT_EQ(app_->run(), 0); });
  }
  void TearDown() override {
    app_->request_stop();
    loop_.join();
  }
  // Command frames on the bus for `vehicle` whose step is in [from, to).
  std::size_t frames_for(unsigned vehicle, std::uint16_t from, std::uint16_t to) {
    std::lock_guard lock(mutex_);
    std::size_t n = 0;
    for (const can::Frame& f : frames_) {
      if (f.id != can::frame_id(can::MessageKind::Command, vehicle)) continue;
      const auto d = can::decode_command(f);
      if (d && !d.value->safe_stop && d.value->step >= from && d.value->step < to) ++n;
    }
    return n;
  }
  CommandResult command(const std::vector<std::string>& identity, unsigned vehicle,
                        unsigned first_seq, const std::string& name) {
    return run_command(probe(kDomain, identity,
                             {"command", "--vehicle", std::to_string(vehicle), "--count", "10",
                              "--first-seq", std::to_string(first_seq)}),
                       60s, dir_.path() / (name + ".log"));
  }
  const gateway::GatewayCounters& counters() const { return app_->counters(); }

  TempDir dir_{"secure-gateway"};
  std::mutex mutex_;
  std::vector<can::Frame> frames_;
  std::unique_ptr<gateway::GatewayApp> app_;
  std::thread loop_;
};

TEST_F(SecureGateway, ForwardsAVehiclesCommandsOnlyFromItsOwnAgent) {
  // agent-0 commands vehicle 0: forwarded.
  CommandResult r = command(as("agent-0"), 0, 0, "agent-0");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("matched 1 published 10"), std::string::npos) << r.output;
  ASSERT_TRUE(eventually([&] { return frames_for(0, 0, 10) == 10; })) << frames_for(0, 0, 10);

  // agent-1 is authenticated and may write AccelCommand, but not vehicle 0's.
  r = command(as("agent-1"), 0, 100, "agent-1-as-0");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ASSERT_TRUE(eventually([&] { return counters().rejected_identity == 10; }))
      << counters().summary();
  // ... its own vehicle's commands go through.
  r = command(as("agent-1"), 1, 0, "agent-1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ASSERT_TRUE(eventually([&] { return frames_for(1, 0, 10) == 10; })) << frames_for(1, 0, 10);

  // A plain participant: never matched, nothing arrives.
  const std::uint64_t in_before = counters().commands_in;
  r = command(kPlain, 0, 200, "plain");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("matched 0 published 10"), std::string::npos) << r.output;

  // The analyzer identity has no write permission on AccelCommand at all.
  r = command(as("analyzer"), 0, 300, "analyzer");
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("Not Allowed By Security"), std::string::npos) << r.output;

  std::this_thread::sleep_for(500ms);  // anything in flight would have arrived by now
  EXPECT_EQ(counters().commands_in, in_before) << counters().summary();
  EXPECT_EQ(frames_for(0, 100, 400), 0u) << "a forged command reached the bus";
  EXPECT_EQ(counters().commands_forwarded, 20u) << counters().summary();
  EXPECT_EQ(counters().rejected_identity, 10u) << counters().summary();
}

TEST(SecureIdentity, AParticipantsGuidCarriesItsCertificatesPrefix) {
  dds::Participant participant(
      185, dds::secure_config_xml(dds::loopback_config_xml(), {pki(), "agent-2"}));
  dds_guid_t guid{};
  ASSERT_EQ(dds_get_guid(participant.get(), &guid), DDS_RETCODE_OK);
  const auto prefix_of = [](const std::string& name) {
    return dds::identity_prefix(dds::identity_files({pki(), name}).certificate);
  };
  EXPECT_TRUE(dds::has_identity(guid, prefix_of("agent-2")));
  EXPECT_FALSE(dds::has_identity(guid, prefix_of("agent-1")));
  EXPECT_FALSE(dds::has_identity(guid, prefix_of("emulator")));
}

// A process started on a broken PKI: exit 2, the message names the file.
void expect_setup_error(const std::vector<std::string>& argv, const fs::path& file,
                        const std::string& problem, const fs::path& log) {
  const CommandResult r = run_command(argv, 60s, log);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(file.string()), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(problem), std::string::npos) << r.output;
}

TEST(SecureSetup, ABrokenPkiFailsAtSetupNamingTheFile) {
  TempDir dir("secure-setup");
  const fs::path bad = pki_copy(dir.path() / "pki");
  const fs::path missing_cert = bad / "identities" / "agent-2" / "cert.pem";
  fs::remove(missing_cert);
  const fs::path unsigned_permissions = bad / "identities" / "emulator" / "permissions.p7s";
  fs::copy_file(bad / "identities" / "emulator" / "permissions.xml", unsigned_permissions,
                fs::copy_options::overwrite_existing);
  const std::string scenario_file = scenario("best").string();
  const std::vector<std::string> secure = {"--domain", "186", "--secure", bad.string()};
  auto with = [&](std::vector<std::string> argv) {
    argv.insert(argv.end(), secure.begin(), secure.end());
    return argv;
  };

  expect_setup_error(
      with({(kBinDir / "vehicle-agent").string(), "--scenario", scenario_file, "--id", "2"}),
      missing_cert, "identity certificate: missing", dir.path() / "agent.log");
  expect_setup_error(with({(kBinDir / "channel-emulator").string(), "--scenario", scenario_file}),
                     unsigned_permissions, "permissions: not an S/MIME signed document",
                     dir.path() / "emulator.log");
  // The gateway needs the certificate of every agent it takes commands from.
  expect_setup_error(with({(kBinDir / "can-gateway").string(), "--vehicle", "2"}), missing_cert,
                     "identity certificate: missing", dir.path() / "gateway.log");
  // platoon run checks every identity before it starts a process.
  const CommandResult r = run_best(dir.path() / "out", 186, {"--secure", bad.string()});
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(unsigned_permissions.string()), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir.path() / "out" / "logs")) << "children were started";

  // --dashboard needs the dashboard's identity too, checked before anything
  // starts.
  const fs::path no_dashboard = dir.path() / "pki-without-dashboard";
  fs::copy(pki(), no_dashboard, fs::copy_options::recursive);
  const fs::path dashboard_cert = no_dashboard / "identities" / "dashboard" / "cert.pem";
  fs::remove(dashboard_cert);
  const CommandResult d = run_best(dir.path() / "out-dashboard", 186,
                                   {"--secure", no_dashboard.string(), "--dashboard", "0"});
  EXPECT_EQ(d.exit_code, 2) << d.output;
  EXPECT_NE(d.output.find(dashboard_cert.string()), std::string::npos) << d.output;
  EXPECT_FALSE(fs::exists(dir.path() / "out-dashboard" / "logs")) << "children were started";
}

}  // namespace
}  // namespace platoon::test
