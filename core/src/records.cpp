#include "platoon/core/records.hpp"

#include <fmt/compile.h>
#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <tuple>

#include "platoon/core/config_error.hpp"

namespace platoon::core {
namespace {

constexpr const char* kStatesHeader = "step,vehicle,x,v,a,u";
constexpr const char* kLinksHeader =
    "step,sender,receiver,seq,outcome,reason,ipg_state,distance_m,itt_ms,profile";
constexpr std::string_view kStateColumns[] = {"step", "vehicle", "x", "v", "a", "u"};
constexpr std::string_view kLinkColumns[] = {"step",    "sender", "receiver",  "seq",
                                             "outcome", "reason", "ipg_state", "distance_m",
                                             "itt_ms",  "profile"};

void write_file(const std::filesystem::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  if (!out) throw ConfigError(file.string(), "", "cannot open for writing");
  out << text;
  out.flush();
  if (!out) throw ConfigError(file.string(), "", "write failed");
}

// The lines of a CSV file (without line terminators; a final newline does not
// make an extra empty line).
std::vector<std::string> read_lines(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw ConfigError(file.string(), "", "cannot open");
  std::vector<std::string> lines;
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    lines.push_back(line);
  }
  return lines;
}

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> fields;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    if (comma == std::string_view::npos) {
      fields.push_back(line.substr(start));
      return fields;
    }
    fields.push_back(line.substr(start, comma - start));
    start = comma + 1;
  }
}

// Parser of one data line that names the file, line and column on errors.
class LineParser {
 public:
  LineParser(const std::filesystem::path& file, std::size_t line_number,
             std::span<const std::string_view> columns, std::string_view line)
      : file_(file), line_(line_number), columns_(columns), fields_(split(line)) {
    if (fields_.size() != columns_.size())
      throw ConfigError(file_.string(), fmt::format("line {}", line_),
                        fmt::format("has {} fields, expected {}", fields_.size(), columns_.size()));
  }

  template <typename T>
  T unsigned_field(std::size_t column, T max = std::numeric_limits<T>::max()) const {
    const std::string_view text = fields_[column];
    unsigned long long value = 0;
    const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (text.empty() || ec != std::errc() || ptr != text.data() + text.size())
      fail(column, fmt::format("'{}' is not a non-negative integer", text));
    if (value > static_cast<unsigned long long>(max))
      fail(column,
           fmt::format("{} is out of range (max {})", value, static_cast<unsigned long long>(max)));
    return static_cast<T>(value);
  }

  double double_field(std::size_t column) const {
    const std::string_view text = fields_[column];
    double value = 0.0;
    const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (text.empty() || ec != std::errc() || ptr != text.data() + text.size())
      fail(column, fmt::format("'{}' is not a number", text));
    if (!std::isfinite(value)) fail(column, fmt::format("'{}' is not finite", text));
    return value;
  }

  template <typename E, std::size_t N>
  E enum_field(std::size_t column, const EnumNames<E, N>& names) const {
    const std::string_view text = fields_[column];
    if (const std::optional<E> value = names.parse(text)) return *value;
    fail(column, fmt::format("unknown value '{}' (one of {})", text, names.choices()));
  }

  [[noreturn]] void fail(std::size_t column, std::string reason) const {
    throw ConfigError(file_.string(), fmt::format("line {} column {}", line_, columns_[column]),
                      std::move(reason));
  }

 private:
  const std::filesystem::path& file_;
  std::size_t line_;
  std::span<const std::string_view> columns_;
  std::vector<std::string_view> fields_;
};

template <typename Row, typename Parse>
std::vector<Row> read_csv(const std::filesystem::path& file, const char* header, Parse parse) {
  const std::vector<std::string> lines = read_lines(file);
  if (lines.empty()) throw ConfigError(file.string(), "line 1", "empty file, expected header");
  if (lines[0] != header)
    throw ConfigError(file.string(), "line 1",
                      fmt::format("header is '{}', expected '{}'", lines[0], header));
  std::vector<Row> rows;
  rows.reserve(lines.size() - 1);
  for (std::size_t i = 1; i < lines.size(); ++i) {
    if (lines[i].empty())
      throw ConfigError(file.string(), fmt::format("line {}", i + 1), "empty line");
    rows.push_back(parse(i + 1, lines[i]));
  }
  return rows;
}

}  // namespace

std::string states_csv_header() {
  return kStatesHeader;
}
std::string links_csv_header() {
  return kLinksHeader;
}

// FMT_COMPILE parses each format once, at compile time; the rows are the
// same bytes as fmt::format gives.
void append_state_line(std::string& out, const StateRow& row) {
  fmt::format_to(std::back_inserter(out), FMT_COMPILE("{},{},{:.6f},{:.6f},{:.6f},{:.6f}\n"),
                 row.step, row.vehicle, row.x_m, row.v_mps, row.a_mps2, row.u_mps2);
}

void append_link_line(std::string& out, const LinkRow& row) {
  fmt::format_to(std::back_inserter(out), FMT_COMPILE("{},{},{},{},{},{},{},{:.6f},{},{}\n"),
                 row.step, row.sender, row.receiver, row.seq, to_string(row.outcome),
                 to_string(row.reason), static_cast<unsigned>(row.ipg_state), row.distance_m,
                 row.itt_ms, row.profile_id);
}

namespace {
// One line without its '\n'.
template <class Row>
std::string line_of(void (*append)(std::string&, const Row&), const Row& row) {
  std::string line;
  append(line, row);
  line.pop_back();
  return line;
}
}  // namespace

std::string format_state_row(const StateRow& row) {
  return line_of(append_state_line, row);
}
std::string format_link_row(const LinkRow& row) {
  return line_of(append_link_line, row);
}

void write_states_csv(const std::filesystem::path& file, std::vector<StateRow> rows) {
  std::stable_sort(rows.begin(), rows.end(), [](const StateRow& a, const StateRow& b) {
    return std::tie(a.step, a.vehicle) < std::tie(b.step, b.vehicle);
  });
  std::string text = states_csv_header() + "\n";
  for (const StateRow& row : rows) append_state_line(text, row);
  write_file(file, text);
}

void write_links_csv(const std::filesystem::path& file, std::vector<LinkRow> rows) {
  std::stable_sort(rows.begin(), rows.end(), [](const LinkRow& a, const LinkRow& b) {
    return std::tie(a.step, a.receiver, a.sender) < std::tie(b.step, b.receiver, b.sender);
  });
  std::string text = links_csv_header() + "\n";
  for (const LinkRow& row : rows) append_link_line(text, row);
  write_file(file, text);
}

std::vector<StateRow> read_states_csv(const std::filesystem::path& file) {
  return read_csv<StateRow>(file, kStatesHeader, [&](std::size_t n, const std::string& line) {
    const LineParser p(file, n, kStateColumns, line);
    StateRow row{};
    row.step = p.unsigned_field<std::uint32_t>(0);
    row.vehicle = p.unsigned_field<unsigned>(1);
    row.x_m = p.double_field(2);
    row.v_mps = p.double_field(3);
    row.a_mps2 = p.double_field(4);
    row.u_mps2 = p.double_field(5);
    return row;
  });
}

std::vector<LinkRow> read_links_csv(const std::filesystem::path& file) {
  return read_csv<LinkRow>(file, kLinksHeader, [&](std::size_t n, const std::string& line) {
    const LineParser p(file, n, kLinkColumns, line);
    LinkRow row{};
    row.step = p.unsigned_field<std::uint32_t>(0);
    row.sender = p.unsigned_field<unsigned>(1);
    row.receiver = p.unsigned_field<unsigned>(2);
    row.seq = p.unsigned_field<std::uint32_t>(3);
    row.outcome = p.enum_field(4, kLinkOutcomeNames);
    row.reason = p.enum_field(5, kLossReasonNames);
    row.ipg_state = p.unsigned_field<std::uint8_t>(6);
    row.distance_m = p.double_field(7);
    row.itt_ms = p.unsigned_field<std::uint16_t>(8);
    row.profile_id = p.unsigned_field<std::uint32_t>(9);
    return row;
  });
}

MetricsAccumulator::MetricsAccumulator(unsigned vehicles, double desired_gap_m)
    : MetricsAccumulator(MetricsSetup{vehicles, desired_gap_m, 0.1, ControllerParams{}}) {}

MetricsAccumulator::MetricsAccumulator(const MetricsSetup& setup)
    : setup_(setup), followers_(setup.vehicles > 0 ? setup.vehicles - 1 : 0) {
  if (setup.vehicles == 0) throw std::invalid_argument("compute_metrics: no vehicles");
  neighbour_of_.assign(std::size_t{setup.vehicles} * setup.vehicles, kNoLink);
  for (const LinkId& link : comm_links(setup.controller.topology, setup.vehicles)) {
    neighbour_of_[std::size_t{link.sender} * setup.vehicles + link.receiver] =
        static_cast<std::uint32_t>(neighbours_.size());
    neighbours_.push_back(Neighbour{link, std::nullopt, 0});
  }
}

void MetricsAccumulator::add_links(std::span<const LinkRow> step_links) {
  links_added_ = true;
  const unsigned vehicles = setup_.vehicles;
  for (const LinkRow& row : step_links) {
    if (row.outcome != LinkOutcome::Delivered || row.sender >= vehicles || row.receiver >= vehicles)
      continue;
    const std::uint32_t at = neighbour_of_[std::size_t{row.sender} * vehicles + row.receiver];
    if (at == kNoLink) continue;
    Neighbour& n = neighbours_[at];
    if (!n.last_delivered || row.step > *n.last_delivered)
      n.last_delivered = row.step;  // the channel delivers a BSM in the step it was sent
  }
}

bool MetricsAccumulator::usable(const Neighbour& n, std::uint32_t step) const {
  // As NeighborTable::estimate: a BSM of this step always, an older one only
  // when extrapolated and not yet obsolete.
  if (!n.last_delivered || *n.last_delivered > step) return false;
  const std::uint32_t age = step - *n.last_delivered;
  if (age == 0) return true;
  if (setup_.controller.stale_policy == StalePolicy::Drop) return false;
  return static_cast<double>(age) * setup_.step_s <=
         setup_.controller.obsolete_after_s + kBsmAgeEpsilonS;
}

void MetricsAccumulator::add(std::span<const StateRow> step) {
  const unsigned vehicles = setup_.vehicles;
  if (step.size() != vehicles)
    throw std::invalid_argument(
        fmt::format("compute_metrics: {} rows at a step, expected {}", step.size(), vehicles));
  const std::uint32_t k = step[0].step;
  double v_min = step[0].v_mps, v_max = v_min, a_min = step[0].a_mps2, a_max = a_min;
  for (unsigned i = 1; i < vehicles; ++i) {
    const double e = std::abs(step[i - 1].x_m - step[i].x_m - setup_.desired_gap_m);
    spacing_sum_ += e;
    ++spacing_count_;
    max_spacing_ = std::max(max_spacing_, e);
    v_min = std::min(v_min, step[i].v_mps);
    v_max = std::max(v_max, step[i].v_mps);
    a_min = std::min(a_min, step[i].a_mps2);
    a_max = std::max(a_max, step[i].a_mps2);

    Follower& f = followers_[i - 1];
    f.spacing_sum += e;
    f.max_spacing = std::max(f.max_spacing, e);
    f.max_accel_diff = std::max(f.max_accel_diff, std::abs(step[i].a_mps2 - step[0].a_mps2));
    // Jerk between consecutive steps only (a step left out breaks the pair).
    if (f.last_a && f.last_step && *f.last_step + 1 == k) {
      const double jerk = (step[i].a_mps2 - *f.last_a) / setup_.step_s;
      f.jerk_square_sum += jerk * jerk;
      ++f.jerk_count;
    }
    f.last_a = step[i].a_mps2;
    f.last_step = k;
  }
  for (Neighbour& n : neighbours_)
    if (!usable(n, k)) ++n.steps_without;
  speed_sum_ += v_max - v_min;
  accel_sum_ += a_max - a_min;
  ++steps_;
}

PlatoonMetrics MetricsAccumulator::metrics() const {
  PlatoonMetrics m;
  if (steps_ == 0) return m;
  const auto steps = static_cast<double>(steps_);
  if (spacing_count_ > 0)
    m.mean_abs_spacing_error_m = spacing_sum_ / static_cast<double>(spacing_count_);
  m.max_abs_spacing_error_m = max_spacing_;
  m.mean_speed_diff_mps = speed_sum_ / steps;
  m.mean_accel_diff_mps2 = accel_sum_ / steps;
  for (std::size_t f = 0; f < followers_.size(); ++f) {
    const Follower& in = followers_[f];
    FollowerMetrics out;
    out.vehicle = static_cast<unsigned>(f + 1);
    out.mean_abs_spacing_error_m = in.spacing_sum / steps;
    out.max_abs_spacing_error_m = in.max_spacing;
    out.max_abs_accel_diff_to_leader_mps2 = in.max_accel_diff;
    out.rms_jerk_mps3 = in.jerk_count > 0
                            ? std::sqrt(in.jerk_square_sum / static_cast<double>(in.jerk_count))
                            : 0.0;
    out.outages_measured = links_added_;
    if (links_added_)
      for (const Neighbour& n : neighbours_)
        if (n.link.receiver == out.vehicle)
          out.without.push_back({n.link.sender, static_cast<double>(n.steps_without) / steps});
    m.followers.push_back(std::move(out));
  }
  return m;
}

namespace {

// Every vehicle's row at each step, in step order; throws for a missing or
// doubled row.
template <class Visit>
void for_each_complete_step(const std::vector<StateRow>& rows, unsigned vehicles, Visit visit) {
  std::map<std::uint32_t, std::vector<std::optional<StateRow>>> by_step;
  for (const StateRow& row : rows) {
    if (row.vehicle >= vehicles)
      throw std::invalid_argument(fmt::format("compute_metrics: vehicle {} at step {} >= {}",
                                              row.vehicle, row.step, vehicles));
    auto& slots = by_step[row.step];
    if (slots.empty()) slots.resize(vehicles);
    if (slots[row.vehicle])
      throw std::invalid_argument(
          fmt::format("compute_metrics: vehicle {} twice at step {}", row.vehicle, row.step));
    slots[row.vehicle] = row;
  }
  std::vector<StateRow> step_rows;
  for (const auto& [step, slots] : by_step) {
    step_rows.clear();
    for (unsigned i = 0; i < vehicles; ++i) {
      if (!slots[i])
        throw std::invalid_argument(
            fmt::format("compute_metrics: vehicle {} missing at step {}", i, step));
      step_rows.push_back(*slots[i]);
    }
    visit(step, std::span<const StateRow>(step_rows));
  }
}

}  // namespace

PlatoonMetrics compute_metrics(const std::vector<StateRow>& rows, unsigned vehicles,
                               double desired_gap_m) {
  MetricsAccumulator metrics(vehicles, desired_gap_m);
  for_each_complete_step(rows, vehicles,
                         [&](std::uint32_t, std::span<const StateRow> step) { metrics.add(step); });
  return metrics.metrics();
}

PlatoonMetrics compute_metrics(const std::vector<StateRow>& rows, const std::vector<LinkRow>& links,
                               const MetricsSetup& setup) {
  MetricsAccumulator metrics(setup);
  metrics.add_links({});  // the links are known, even if there are none
  std::map<std::uint32_t, std::vector<LinkRow>> links_by_step;
  for (const LinkRow& row : links) links_by_step[row.step].push_back(row);
  auto next = links_by_step.begin();
  for_each_complete_step(rows, setup.vehicles,
                         [&](std::uint32_t step, std::span<const StateRow> states) {
                           for (; next != links_by_step.end() && next->first <= step; ++next)
                             metrics.add_links(next->second);
                           metrics.add(states);
                         });
  return metrics.metrics();
}

}  // namespace platoon::core
