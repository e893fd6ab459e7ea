#pragma once
// Rows of the run files the launcher writes (states.csv, links.csv) and the
// Section V metrics of the paper computed from them.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "platoon/core/controller.hpp"
#include "platoon/core/enum_names.hpp"
#include "platoon/core/link_model.hpp"
#include "platoon/core/topology.hpp"

namespace platoon::core {

// Absent: the sender's process was gone (declared absent by the emulator), so
// its BSM was never transmitted; counted apart from unmodeled losses.
enum class LinkOutcome { Delivered, Erased, Unmodeled, Absent };
// The names links.csv uses in its `outcome` column.
inline constexpr EnumNames<LinkOutcome, 4> kLinkOutcomeNames{{{
    {LinkOutcome::Delivered, "delivered"},
    {LinkOutcome::Erased, "erased"},
    {LinkOutcome::Unmodeled, "unmodeled"},
    {LinkOutcome::Absent, "absent"},
}}};
inline const char* to_string(LinkOutcome outcome) {
  return kLinkOutcomeNames.c_str(outcome);
}

struct StateRow {
  std::uint32_t step;
  unsigned vehicle;
  double x_m, v_mps, a_mps2, u_mps2;
};

struct LinkRow {
  std::uint32_t step;
  unsigned sender, receiver;
  std::uint32_t seq;
  LinkOutcome outcome;
  LossReason reason;
  std::uint8_t ipg_state;
  double distance_m;
  std::uint16_t itt_ms = 100;    // sender's inter-transmit time (step when CC is off)
  std::uint32_t profile_id = 0;  // 0: the scenario's channel; n: the n-th switch
};

// Header + rows, sorted by (step, vehicle) / (step, receiver, sender) so that
// the same run always gives the same bytes. Numbers with 6 decimals.
// The header and format_* functions return one line without its '\n'.
std::string states_csv_header();
std::string format_state_row(const StateRow& row);
std::string links_csv_header();
std::string format_link_row(const LinkRow& row);
// The same line and its '\n' appended to `out`: the recorder's hot path,
// a thousand rows a step at N = 50, with no string of its own per row.
void append_state_line(std::string& out, const StateRow& row);
void append_link_line(std::string& out, const LinkRow& row);
void write_states_csv(const std::filesystem::path& file, std::vector<StateRow> rows);
void write_links_csv(const std::filesystem::path& file, std::vector<LinkRow> rows);

// Readers; throw ConfigError naming file, line and column on bad input.
std::vector<StateRow> read_states_csv(const std::filesystem::path& file);
std::vector<LinkRow> read_links_csv(const std::filesystem::path& file);

// One follower over a run: its part of the Section V metrics, and what the
// channel did to it (how often its controller ran without each neighbour).
struct NeighbourOutage {
  unsigned sender = 0;          // a comm sender of the follower (not its radar predecessor)
  double share_of_steps = 0.0;  // steps its controller had no usable state of `sender`
};
struct FollowerMetrics {
  unsigned vehicle = 0;
  double mean_abs_spacing_error_m = 0.0;  // |x_{i-1} - x_i - r|
  double max_abs_spacing_error_m = 0.0;
  double max_abs_accel_diff_to_leader_mps2 = 0.0;  // max |a_i - a_0|
  double rms_jerk_mps3 = 0.0;  // sqrt(mean ((a_i(k) - a_i(k-1)) / T)^2) over consecutive steps
  // One entry per comm sender, ascending; empty for a radar-only follower.
  // Not measured (no link rows were added): `outages_measured` is false.
  std::vector<NeighbourOutage> without;
  bool outages_measured = false;
};

// Paper Section V metrics, averaged over all steps (followers for spacing).
struct PlatoonMetrics {
  double mean_abs_spacing_error_m = 0.0;  // |x_{i-1} - x_i - r| over followers
  double mean_speed_diff_mps = 0.0;       // max_i v - min_i v per step
  double mean_accel_diff_mps2 = 0.0;      // max_i a - min_i a per step
  double max_abs_spacing_error_m = 0.0;
  std::vector<FollowerMetrics> followers;  // vehicles 1..N-1
};

// What the metrics need to know of the run: the formation, the step (jerk),
// and the controller (who listens to whom; when a neighbour's BSM no longer
// counts: the drop policy needs one of this step, extrapolation one no older
// than obsolete_after_s).
struct MetricsSetup {
  unsigned vehicles = 0;
  double desired_gap_m = 0.0;
  double step_s = 0.1;
  ControllerParams controller;
};

// The metrics one step at a time, in constant memory (a recorder streaming a
// long run): add_links() each step's link rows (every step, also one with a
// vehicle missing), then add() the step's states when they are complete (one
// row per vehicle, by id), in step order. compute_metrics() is this over a
// whole run, so both give the same bits.
class MetricsAccumulator {
 public:
  MetricsAccumulator(unsigned vehicles, double desired_gap_m);
  explicit MetricsAccumulator(const MetricsSetup& setup);
  // The link rows of one step (any order; rows of other links are ignored).
  void add_links(std::span<const LinkRow> step_links);
  // `step_rows[i]` is vehicle i at one step; throws std::invalid_argument
  // when there are not exactly `vehicles` rows.
  void add(std::span<const StateRow> step_rows);
  PlatoonMetrics metrics() const;
  std::size_t steps() const { return steps_; }
  unsigned vehicles() const { return setup_.vehicles; }

 private:
  struct Follower {
    double spacing_sum = 0.0, max_spacing = 0.0, max_accel_diff = 0.0;
    double jerk_square_sum = 0.0;
    std::size_t jerk_count = 0;
    std::optional<double> last_a;
    std::optional<std::uint32_t> last_step;
  };
  struct Neighbour {
    LinkId link;
    std::optional<std::uint32_t> last_delivered;  // generation step of the newest BSM
    std::size_t steps_without = 0;
  };
  bool usable(const Neighbour& n, std::uint32_t step) const;

  MetricsSetup setup_;
  double spacing_sum_ = 0.0, speed_sum_ = 0.0, accel_sum_ = 0.0, max_spacing_ = 0.0;
  std::size_t spacing_count_ = 0, steps_ = 0;
  std::vector<Follower> followers_;    // index i - 1
  std::vector<Neighbour> neighbours_;  // comm links in bit order
  // sender * vehicles + receiver -> its index in neighbours_ (or kNoLink):
  // a step of APLF at N = 100 has 4851 rows for 4851 links, and a search of
  // the links for each row was most of a recorder's CPU.
  static constexpr std::uint32_t kNoLink = UINT32_MAX;
  std::vector<std::uint32_t> neighbour_of_;
  bool links_added_ = false;
};

// `rows` must hold every vehicle at every step it covers.
PlatoonMetrics compute_metrics(const std::vector<StateRow>& rows, unsigned vehicles,
                               double desired_gap_m);
// The same with the neighbour outages from the run's link rows.
PlatoonMetrics compute_metrics(const std::vector<StateRow>& rows, const std::vector<LinkRow>& links,
                               const MetricsSetup& setup);

}  // namespace platoon::core
