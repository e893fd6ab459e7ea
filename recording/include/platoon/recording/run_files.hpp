#pragma once
// A run's files, written as the run goes: states.csv and links.csv get each
// step's rows once the step is final (in the order the files are sorted in,
// so the bytes are those of core::write_states_csv / write_links_csv), and
// what summary.json needs (accounting, metrics, inter-transmit times) is kept
// in constant memory. The rows wait in memory until flush() (the recorder
// flushes once a second, add_step once kPendingBytes wait), which writes
// them in one write(2) per file, so a recorder killed at any moment leaves
// files that end with whole steps: the steps of its last flush, at least
// as many as its last checkpoint summary names. (Linux
// can stop a write to a file at a page boundary when a fatal signal arrives
// during the call itself; that window is the length of one syscall.)
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <span>
#include <string>

#include "platoon/core/records.hpp"
#include "platoon/core/scenario.hpp"

namespace platoon::recording {

struct LinkAccounting {
  std::uint64_t tx = 0, delivered = 0, erased = 0, unmodeled = 0, absent = 0;
  void add(const core::LinkRow& row);
};

// Mean, min and max of one sender's inter-transmit time over its link rows.
struct IttStats {
  double sum = 0.0, min = 0.0, max = 0.0;
  std::uint64_t count = 0;
  void add(double itt_ms);
};

class RunFiles {
 public:
  // Creates `out_dir` and both files with their headers. Throws ConfigError
  // naming the file when it cannot.
  RunFiles(const std::filesystem::path& out_dir, const core::Scenario& scenario);

  // One step, in step order: its states sorted by vehicle (all of them, or
  // fewer when some are missing: then the step is left out of the metrics,
  // which need every vehicle), its link rows in comm-link bit order.
  void add_step(std::span<const core::StateRow> states, std::span<const core::LinkRow> links);
  // To the kernel; throws ConfigError naming the file on a write error.
  void flush();
  // add_step flushes once the rows waiting hold this much. A second of rows
  // at N = 50 APLF is 17 MB: growing a buffer that size, its page faults and
  // its copies were a third of `platoon simulate`'s CPU there (643 -> 421 ms
  // for 600 steps) and doubled the recorder's peak RSS; this much stays in
  // the cache.
  static constexpr std::size_t kPendingBytes = 256 * 1024;

  const std::filesystem::path& dir() const { return dir_; }
  std::uint64_t state_rows() const { return state_rows_; }
  std::uint64_t link_rows() const { return accounting_.tx; }
  std::uint32_t steps() const { return steps_; }
  const LinkAccounting& accounting() const { return accounting_; }
  core::PlatoonMetrics metrics() const { return metrics_.metrics(); }
  const std::map<unsigned, IttStats>& itt() const { return itt_; }

 private:
  void check(std::ofstream& out, const std::filesystem::path& file) const;
  void write_pending(std::ofstream& out, std::string& pending, const std::filesystem::path& file);

  std::filesystem::path dir_, states_file_, links_file_;
  std::ofstream states_, links_;
  // Whole steps not yet written (the recorder flushes once a second, and
  // add_step once they hold kPendingBytes).
  std::string pending_states_, pending_links_;
  std::uint64_t state_rows_ = 0;
  std::uint32_t steps_ = 0;
  LinkAccounting accounting_;
  core::MetricsAccumulator metrics_;
  std::map<unsigned, IttStats> itt_;
};

}  // namespace platoon::recording
