#pragma once
/// @file
/// The record/resume machinery shared by the thread-pool and the MPI engines (internal).
///
/// DIR/records/<writer>.csv: a header line `# coop sweep records 2 <hash>` (SweepSpec::hash()),
/// then one line per (point, run): index,run,status,health,failed_at,reason,<metrics>,wall_time,
/// checksum; checksum is the FNV-1a 64 of the line before its last comma, in hex. Lines are
/// appended a point at a time with one write(), so a killed process loses no finished point;
/// the file is fdatasync()ed at most once per RecordWriter::kSyncPeriod and when closed, so a
/// crash of the machine loses at most that period's points. A torn last line fails its
/// checksum or has no newline, and is discarded (and cut off before the next append).

#include <chrono>
#include <cstddef>
#include <filesystem>
#include <map>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "coop/sweep/sweep_runner.hpp"

namespace coop::internal {

/// A CSV field: quoted (RFC 4180) when it holds a comma, a quote or a line break; line breaks
/// become spaces.
std::string csv_field(const std::string& text);

/// The fields of one CSV line (RFC 4180 quotes).
std::vector<std::string> split_csv(const std::string& line);

/// The record lines of one point's results, each ending in '\n'.
std::string record_lines(const std::vector<PointResult>& results);

struct Record {
  std::string result;  ///< status … metrics, as sweep.csv prints them
  std::string status;
  std::string health;
  std::string wall_time;
};

/// (index, run) -> record, from every records file of `spec` in dir/records.
/// @throws SweepFolderError if a records file belongs to another sweep.
std::map<std::pair<std::size_t, std::string>, Record> read_records(const std::filesystem::path& dir,
                                                                   const SweepSpec& spec);

/// Appends to one records file; thread-safe.
class RecordWriter {
 public:
  RecordWriter(const std::filesystem::path& path, std::uint64_t hash);
  ~RecordWriter();
  RecordWriter(const RecordWriter&) = delete;
  RecordWriter& operator=(const RecordWriter&) = delete;
  /// Longest time between two fdatasync() of the file.
  static constexpr std::chrono::milliseconds kSyncPeriod{1000};

  /// Writes `lines` with one write(); fdatasync()s the file when kSyncPeriod has passed since
  /// the last time.
  void append(const std::string& lines);

 private:
  std::filesystem::path path_;
  int fd_ = -1;
  std::mutex mutex_;
  std::chrono::steady_clock::time_point last_sync_{};
};

/// One invocation's view of a sweep folder: what is recorded, what is left, where to write.
class SweepSession {
 public:
  /// Checks the folder, reads its records, keeps a copy of the sweep and its scenario in
  /// dir/input and opens dir/records/<writer>.csv.
  SweepSession(const SweepSpec& spec, const std::filesystem::path& dir, const SweepOptions& options,
               const std::string& writer);

  /// Points of this shard not yet recorded, ascending.
  const std::vector<std::size_t>& pending() const { return pending_; }
  std::size_t total() const { return total_; }
  std::size_t resumed() const { return total_ - pending_.size(); }

  /// Records one point's lines (from record_lines()) and reports progress; thread-safe.
  void record(const std::string& lines);
  std::size_t ran() const;

 private:
  const SweepSpec& spec_;
  SweepOptions options_;
  std::vector<std::size_t> pending_;
  std::size_t total_ = 0;
  std::size_t ran_ = 0;
  mutable std::mutex mutex_;
  std::unique_ptr<RecordWriter> writer_;
};

/// Writes dir/sweep.csv, dir/timing.csv and dir/sweep.json if every (point, run) of the sweep
/// is recorded; returns the number of points still missing (nothing is written then).
std::size_t assemble(const SweepSpec& spec, const std::filesystem::path& dir,
                     std::size_t* first_missing = nullptr);

/// The writer name of an invocation: "main", or "shard-K-of-N".
std::string writer_name(const ShardSpec& shard);

}  // namespace coop::internal
