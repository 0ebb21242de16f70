#pragma once
// Time series of scalar run quantities (force, depth, energies, ...), one row per output time,
// written twice in the run directory:
//   timeseries.csv  for people and spreadsheets: a comment block "# name [unit]: description"
//                   (one line per column), one header line of the column names, then one row per
//                   append(), every value printed with %.17g so that it reads back bit-exact.
//   timeseries.h5   for scripts: group /timeseries, one extendible, chunked (1024) 1-D float64
//                   dataset per column, with string attributes `unit` and `description`.
// Both are flushed at every flush() so that a crashed run still leaves readable data up to the
// last flush. timeseries.h5 is written without HDF5's file lock, so that a reader (h5py,
// h5dump, ParaView) can open it while the run goes on: it sees the rows up to the last flush
// (every 64 steps and at each checkpoint); one that opens it in the middle of a flush may get an
// error and should open it again (docs/OUTPUTS.md). HDF5 is hidden behind a pimpl: this header
// does not need hdf5.h.
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

namespace sph::io {

struct TimeSeriesColumn {
  std::string name;         ///< CSV header and HDF5 dataset name: no ',', '/', quotes or newlines
  std::string unit;         ///< e.g. "s", "N", "m", "J", "1" for dimensionless
  std::string description;  ///< one line
};

class TimeSeriesWriter {
 public:
  /// Creates `<run_dir>/timeseries.csv` and `<run_dir>/timeseries.h5` (replacing any existing).
  /// Throws std::invalid_argument for an empty column list, an empty, duplicate or unusable
  /// name (see TimeSeriesColumn::name), and std::runtime_error if a file cannot be created.
  TimeSeriesWriter(const std::string& run_dir, std::vector<TimeSeriesColumn> columns);

  /// What a continued time series will hold (plan_resume), read before anything is written.
  struct ResumePlan {
    std::string source;                     ///< the CSV the rows were read from
    std::vector<std::vector<double>> rows;  ///< the complete rows up to the checkpoint's step
  };

  /// Reads the time series of an unfinished run (sph run --restart) and keeps the rows whose
  /// column `step_column` is at most `last_step` (the checkpoint's step): rows written after the
  /// checkpoint and a last line without its newline are dropped. The source is the first that
  /// exists of timeseries.csv.before-restart (left by an older sph's rebuild), timeseries.csv and
  /// timeseries.csv.incomplete (a failed run's): its %.17g values read back exactly. Writes
  /// nothing. Throws std::runtime_error naming the file if no source exists or it is unreadable,
  /// its columns are not `columns`, or it holds other than `expected_rows` complete rows up to
  /// last_step.
  static ResumePlan plan_resume(const std::string& run_dir, const std::vector<TimeSeriesColumn>& columns,
                                const std::string& step_column, double last_step, std::size_t expected_rows);

  /// Continues the time series with the plan's rows: both files are written whole under
  /// temporary names (timeseries.csv.tmp, timeseries.h5.tmp), made durable, and renamed over
  /// the old ones, so that a crash at any moment leaves a source for another resume, and a
  /// reader holding the old timeseries.h5 open keeps reading it. Then the side copies
  /// (.before-restart, .incomplete) are removed. Throws std::runtime_error naming the file.
  static TimeSeriesWriter resume(const std::string& run_dir, std::vector<TimeSeriesColumn> columns,
                                 const ResumePlan& plan);

  /// plan_resume() and resume() in one.
  static TimeSeriesWriter resume(const std::string& run_dir, std::vector<TimeSeriesColumn> columns,
                                 const std::string& step_column, double last_step, std::size_t expected_rows);
  ~TimeSeriesWriter();  ///< closes (errors on close are swallowed: call close() to see them)
  TimeSeriesWriter(TimeSeriesWriter&&) noexcept;
  TimeSeriesWriter& operator=(TimeSeriesWriter&&) noexcept;
  TimeSeriesWriter(const TimeSeriesWriter&) = delete;
  TimeSeriesWriter& operator=(const TimeSeriesWriter&) = delete;

  /// Adds one row (one value per column, in column order). Throws std::invalid_argument if
  /// row.size() differs from the number of columns, std::logic_error after close().
  /// The CSV row goes to the stdio buffer at once; HDF5 rows are buffered and written at
  /// flush(), close(), or whenever a full chunk (1024 rows) has accumulated.
  void append(const std::vector<double>& row);

  /// Writes buffered rows and flushes both files to the operating system. No-op after close().
  void flush();

  /// flush(), then fsync of the CSV (the source of resume()): its rows then survive a power
  /// loss, not only the end of the process. Called before each checkpoint. No-op after close().
  void sync();

  /// Flushes and closes both files. Idempotent. Throws std::runtime_error if a write fails.
  void close();

  const std::vector<TimeSeriesColumn>& columns() const;
  std::size_t rows() const;  ///< rows appended so far
  bool is_open() const;

  static constexpr std::size_t kChunkRows = 1024;

 private:
  struct Impl;
  /// Creates the two files at the given paths (the public constructor's, or temporaries).
  TimeSeriesWriter(std::vector<TimeSeriesColumn> columns, std::string csv_path, std::string h5_path);
  /// Gives the open files new names (rename(2): the open handles follow) and makes them durable.
  void commit_to(const std::string& csv_path, const std::string& h5_path);
  std::unique_ptr<Impl> impl_;
};

}  // namespace sph::io
