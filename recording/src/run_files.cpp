#include "platoon/recording/run_files.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>

namespace platoon::recording {

void LinkAccounting::add(const core::LinkRow& row) {
  ++tx;
  switch (row.outcome) {
    case core::LinkOutcome::Delivered:
      ++delivered;
      break;
    case core::LinkOutcome::Erased:
      ++erased;
      break;
    case core::LinkOutcome::Unmodeled:
      ++unmodeled;
      break;
    case core::LinkOutcome::Absent:
      ++absent;
      break;
  }
}

void IttStats::add(double itt_ms) {
  min = count == 0 ? itt_ms : std::min(min, itt_ms);
  max = count == 0 ? itt_ms : std::max(max, itt_ms);
  sum += itt_ms;
  ++count;
}

RunFiles::RunFiles(const std::filesystem::path& out_dir, const core::Scenario& scenario)
    : dir_(out_dir),
      states_file_(out_dir / "states.csv"),
      links_file_(out_dir / "links.csv"),
      metrics_(scenario.metrics_setup()) {
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec) throw core::ConfigError(out_dir.string(), "", "cannot create: " + ec.message());
  for (auto [out, file] : {std::pair{&states_, &states_file_}, std::pair{&links_, &links_file_}}) {
    // Unbuffered: the stream's own buffer would go to the kernel whenever it
    // is full, in the middle of a line; the pending text below goes in whole
    // steps, one write each, at flush().
    out->rdbuf()->pubsetbuf(nullptr, 0);
    out->open(*file, std::ios::binary | std::ios::trunc);
    if (!*out)
      throw core::ConfigError(file->string(), "",
                              std::string("cannot open for writing: ") + std::strerror(errno));
  }
  pending_states_ = core::states_csv_header() + '\n';
  pending_links_ = core::links_csv_header() + '\n';
  flush();
}

void RunFiles::add_step(std::span<const core::StateRow> states,
                        std::span<const core::LinkRow> links) {
  for (const core::StateRow& row : states) core::append_state_line(pending_states_, row);
  for (const core::LinkRow& row : links) {
    core::append_link_line(pending_links_, row);
    accounting_.add(row);
    itt_[row.sender].add(row.itt_ms);
  }
  state_rows_ += states.size();
  metrics_.add_links(links);
  if (states.size() == metrics_.vehicles()) metrics_.add(states);
  ++steps_;
  if (pending_states_.size() + pending_links_.size() >= kPendingBytes) flush();
}

void RunFiles::check(std::ofstream& out, const std::filesystem::path& file) const {
  if (!out) throw core::ConfigError(file.string(), "", "write failed");
}

void RunFiles::write_pending(std::ofstream& out, std::string& pending,
                             const std::filesystem::path& file) {
  out.write(pending.data(), static_cast<std::streamsize>(pending.size()));
  out.flush();
  check(out, file);
  pending.clear();
}

void RunFiles::flush() {
  write_pending(states_, pending_states_, states_file_);
  write_pending(links_, pending_links_, links_file_);
}

}  // namespace platoon::recording
