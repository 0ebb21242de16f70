// TimeSeriesWriter: CSV + HDF5 time series. See timeseries_writer.hpp for the file layout.
#include "sph/io/timeseries_writer.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <cstring>
#include <filesystem>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "h5_handle.hpp"

namespace sph::io {
namespace {

using detail::check;
using detail::check_id;

// Column names become CSV header fields and HDF5 link names, so they must survive both:
// no separators or quotes (CSV), no '/' (HDF5 path separator), no leading '#' (the header line
// would read as a comment), no control characters; units/descriptions must stay on one line.
void validate_columns(const std::vector<TimeSeriesColumn>& columns) {
  if (columns.empty()) throw std::invalid_argument("TimeSeriesWriter: no columns");
  std::set<std::string> seen;
  for (const TimeSeriesColumn& c : columns) {
    const std::string where = "TimeSeriesWriter: column '" + c.name + "'";
    if (c.name.empty()) throw std::invalid_argument("TimeSeriesWriter: empty column name");
    if (c.name == "." || c.name.front() == '#')
      throw std::invalid_argument(where + ": unusable name");
    for (const char ch : c.name) {
      if (ch == ',' || ch == '"' || ch == '/' || static_cast<unsigned char>(ch) < 0x20)
        throw std::invalid_argument(where + ": name may not contain ',', '\"', '/' or control "
                                            "characters");
    }
    for (const std::string* text : {&c.unit, &c.description}) {
      if (text->find_first_of("\r\n") != std::string::npos)
        throw std::invalid_argument(where + ": unit and description must be one line");
    }
    if (!seen.insert(c.name).second) throw std::invalid_argument(where + ": duplicate name");
  }
}

}  // namespace

struct TimeSeriesWriter::Impl {
  std::vector<TimeSeriesColumn> columns;
  std::string csv_path;
  std::string h5_path;
  std::FILE* csv = nullptr;
  detail::H5File file;
  detail::H5Group group;
  std::vector<detail::H5Dataset> datasets;
  std::vector<std::vector<double>> pending;  // per column, rows not yet in the HDF5 file
  hsize_t rows_in_h5 = 0;
  std::size_t rows = 0;
  bool open = false;

  ~Impl() {
    if (csv != nullptr) (void)std::fclose(csv);
  }

  [[noreturn]] void csv_error(const std::string& operation) const {
    throw std::runtime_error("cannot write '" + csv_path + "': " + operation + " failed: " +
                             std::strerror(errno));
  }

  void create_csv() {
    csv = std::fopen(csv_path.c_str(), "w");
    if (csv == nullptr) csv_error("open");
    std::string header;
    for (const TimeSeriesColumn& c : columns)
      header += "# " + c.name + " [" + c.unit + "]: " + c.description + "\n";
    for (std::size_t j = 0; j < columns.size(); ++j)
      header += (j == 0 ? "" : ",") + columns[j].name;
    header += "\n";
    if (std::fwrite(header.data(), 1, header.size(), csv) != header.size()) csv_error("write");
  }

  void create_h5() {
    detail::silence_hdf5_errors();
    const std::string& f = h5_path;
    // No file lock: readers may open the file while the run writes it (timeseries_writer.hpp).
    detail::H5PropList fapl(check_id(H5Pcreate(H5P_FILE_ACCESS), f, "create file access list"));
    check(H5Pset_file_locking(fapl.get(), false, true), f, "switch file locking off");
    file = detail::H5File(check_id(H5Fcreate(f.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.get()), f, "create file"));
    group = detail::H5Group(check_id(
        H5Gcreate2(file.get(), "timeseries", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), f,
        "create group /timeseries"));
    // Extendible datasets must be chunked; 1024 rows (8 KiB) keeps per-append cost low and
    // small runs small.
    const hsize_t initial[1] = {0};
    const hsize_t maximum[1] = {H5S_UNLIMITED};
    const hsize_t chunk[1] = {kChunkRows};
    detail::H5Dataspace space(
        check_id(H5Screate_simple(1, initial, maximum), f, "create dataspace"));
    detail::H5PropList dcpl(check_id(H5Pcreate(H5P_DATASET_CREATE), f, "create property list"));
    check(H5Pset_chunk(dcpl.get(), 1, chunk), f, "set chunk size");
    for (const TimeSeriesColumn& c : columns) {
      const std::string op = "create dataset /timeseries/" + c.name;
      datasets.emplace_back(check_id(H5Dcreate2(group.get(), c.name.c_str(), H5T_IEEE_F64LE,
                                                space.get(), H5P_DEFAULT, dcpl.get(), H5P_DEFAULT),
                                     f, op));
      detail::write_string_attribute(datasets.back().get(), "unit", c.unit, f);
      detail::write_string_attribute(datasets.back().get(), "description", c.description, f);
    }
    check(H5Fflush(file.get(), H5F_SCOPE_GLOBAL), f, "flush");
  }

  // Appends the pending rows to every dataset (extend, select the new tail, write).
  void write_pending() {
    const hsize_t count = pending.empty() ? 0 : pending.front().size();
    if (count == 0) return;
    const std::string& f = h5_path;
    const hsize_t new_size[1] = {rows_in_h5 + count};
    const hsize_t start[1] = {rows_in_h5};
    const hsize_t length[1] = {count};
    detail::H5Dataspace memory(check_id(H5Screate_simple(1, length, nullptr), f, "dataspace"));
    for (std::size_t j = 0; j < columns.size(); ++j) {
      const std::string op = "append to /timeseries/" + columns[j].name;
      const hid_t ds = datasets[j].get();
      check(H5Dset_extent(ds, new_size), f, op);
      detail::H5Dataspace target(check_id(H5Dget_space(ds), f, op));
      check(H5Sselect_hyperslab(target.get(), H5S_SELECT_SET, start, nullptr, length, nullptr), f,
            op);
      check(H5Dwrite(ds, H5T_NATIVE_DOUBLE, memory.get(), target.get(), H5P_DEFAULT,
                     pending[j].data()),
            f, op);
      pending[j].clear();
    }
    rows_in_h5 += count;
  }

  void flush() {
    write_pending();
    check(H5Fflush(file.get(), H5F_SCOPE_GLOBAL), h5_path, "flush");
    if (std::fflush(csv) != 0) csv_error("flush");
  }

  // Releases everything even if a step fails, then reports the first failure.
  void close() {
    if (!open) return;
    open = false;
    std::string error;
    try {
      write_pending();
    } catch (const std::exception& e) {
      error = e.what();
    }
    for (detail::H5Dataset& ds : datasets) (void)ds.close();
    datasets.clear();
    (void)group.close();
    // Closing the file writes its remaining metadata: this close's result matters.
    if (!file.close() && error.empty()) error = "HDF5 error in '" + h5_path + "': close failed";
    const int csv_status = std::fclose(csv);
    csv = nullptr;
    if (csv_status != 0 && error.empty())
      error = "cannot write '" + csv_path + "': close failed: " + std::strerror(errno);
    if (!error.empty()) throw std::runtime_error(error);
  }
};

TimeSeriesWriter::TimeSeriesWriter(const std::string& run_dir, std::vector<TimeSeriesColumn> columns)
    : TimeSeriesWriter(std::move(columns), (std::filesystem::path(run_dir) / "timeseries.csv").string(),
                       (std::filesystem::path(run_dir) / "timeseries.h5").string()) {}

TimeSeriesWriter::TimeSeriesWriter(std::vector<TimeSeriesColumn> columns, std::string csv_path, std::string h5_path)
    : impl_(std::make_unique<Impl>()) {
  validate_columns(columns);
  impl_->columns = std::move(columns);
  impl_->csv_path = std::move(csv_path);
  impl_->h5_path = std::move(h5_path);
  impl_->pending.resize(impl_->columns.size());
  for (std::vector<double>& p : impl_->pending) p.reserve(kChunkRows);
  impl_->create_csv();
  impl_->create_h5();  // on failure, Impl's members close what was opened
  impl_->open = true;
}

TimeSeriesWriter::~TimeSeriesWriter() {
  try {
    close();
  } catch (...) {
    // A destructor must not throw; callers who care about close errors call close().
  }
}

TimeSeriesWriter::TimeSeriesWriter(TimeSeriesWriter&&) noexcept = default;
TimeSeriesWriter& TimeSeriesWriter::operator=(TimeSeriesWriter&& other) noexcept {
  if (this != &other) {
    try {
      close();
    } catch (...) {
    }
    impl_ = std::move(other.impl_);
  }
  return *this;
}

void TimeSeriesWriter::append(const std::vector<double>& row) {
  if (!is_open()) throw std::logic_error("TimeSeriesWriter::append after close");
  Impl& m = *impl_;
  if (row.size() != m.columns.size())
    throw std::invalid_argument("TimeSeriesWriter::append: row has " + std::to_string(row.size()) +
                                " values, expected " + std::to_string(m.columns.size()));
  // %.17g: enough significant digits for any double to read back exactly.
  std::string line;
  char number[40];
  for (std::size_t j = 0; j < row.size(); ++j) {
    std::snprintf(number, sizeof number, "%.17g", row[j]);
    if (j > 0) line += ',';
    line += number;
  }
  line += '\n';
  if (std::fwrite(line.data(), 1, line.size(), m.csv) != line.size()) m.csv_error("write");
  for (std::size_t j = 0; j < row.size(); ++j) m.pending[j].push_back(row[j]);
  ++m.rows;
  if (m.pending.front().size() >= kChunkRows) m.write_pending();
}

void TimeSeriesWriter::flush() {
  if (is_open()) impl_->flush();
}

void TimeSeriesWriter::sync() {
  if (!is_open()) return;
  impl_->flush();
  if (::fsync(::fileno(impl_->csv)) != 0) impl_->csv_error("fsync");
}

TimeSeriesWriter::ResumePlan TimeSeriesWriter::plan_resume(const std::string& run_dir,
                                                         const std::vector<TimeSeriesColumn>& columns,
                                                         const std::string& step_column, double last_step,
                                                         std::size_t expected_rows) {
  namespace fs = std::filesystem;
  validate_columns(columns);
  const std::string csv = (fs::path(run_dir) / "timeseries.csv").string();
  std::string source;
  for (const std::string& candidate : {csv + ".before-restart", csv, csv + ".incomplete"}) {
    std::error_code ec;
    if (fs::exists(candidate, ec)) {
      source = candidate;
      break;
    }
  }
  if (source.empty())
    throw std::runtime_error("cannot continue the time series: '" + csv + "' (or its .incomplete copy) is missing");
  std::ifstream in(source, std::ios::binary);
  if (!in) throw std::runtime_error("cannot continue the time series: cannot read '" + source + "'");
  std::ostringstream text_stream;
  text_stream << in.rdbuf();
  if (in.bad()) throw std::runtime_error("cannot continue the time series: read error in '" + source + "'");
  const std::string text = text_stream.str();

  std::string header;
  for (std::size_t j = 0; j < columns.size(); ++j) header += (j == 0 ? "" : ",") + columns[j].name;
  std::size_t step_index = columns.size();
  for (std::size_t j = 0; j < columns.size(); ++j)
    if (columns[j].name == step_column) step_index = j;
  if (step_index == columns.size()) throw std::invalid_argument("TimeSeriesWriter::resume: no column " + step_column);

  ResumePlan plan;
  plan.source = source;
  bool header_seen = false;
  std::size_t line_number = 0;
  for (std::size_t pos = 0; pos < text.size();) {
    const std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) break;  // a last line without its newline was cut short: dropped
    const std::string line = text.substr(pos, end - pos);
    pos = end + 1;
    ++line_number;
    if (!header_seen) {
      if (!line.empty() && line[0] == '#') continue;
      if (line != header)
        throw std::runtime_error("cannot continue the time series: the columns of '" + source +
                                 "' are not the scene's (line " + std::to_string(line_number) + ")");
      header_seen = true;
      continue;
    }
    std::vector<double> row;
    const char* p = line.c_str();
    for (std::size_t j = 0; j < columns.size(); ++j) {
      char* next = nullptr;
      errno = 0;
      const double v = std::strtod(p, &next);
      if (next == p || (j + 1 < columns.size() ? *next != ',' : *next != '\0'))
        throw std::runtime_error("cannot continue the time series: line " + std::to_string(line_number) + " of '" +
                                 source + "' is not a row of " + std::to_string(columns.size()) + " numbers");
      row.push_back(v);
      p = next + 1;
    }
    if (row[step_index] > last_step) break;  // written after the checkpoint
    plan.rows.push_back(std::move(row));
  }
  if (!header_seen) throw std::runtime_error("cannot continue the time series: '" + source + "' has no header line");
  if (plan.rows.size() != expected_rows)
    throw std::runtime_error("cannot continue the time series: '" + source + "' holds " +
                             std::to_string(plan.rows.size()) + " rows up to step " +
                             std::to_string(static_cast<long long>(last_step)) + ", the checkpoint expects " +
                             std::to_string(expected_rows));
  return plan;
}

TimeSeriesWriter TimeSeriesWriter::resume(const std::string& run_dir, std::vector<TimeSeriesColumn> columns,
                                          const ResumePlan& plan) {
  namespace fs = std::filesystem;
  const std::string csv = (fs::path(run_dir) / "timeseries.csv").string();
  const std::string h5 = (fs::path(run_dir) / "timeseries.h5").string();
  std::error_code ec;
  TimeSeriesWriter writer(std::move(columns), csv + ".tmp", h5 + ".tmp");
  try {
    for (const std::vector<double>& row : plan.rows) writer.append(row);
    writer.commit_to(csv, h5);
  } catch (...) {
    writer.impl_->open = false;  // its files are temporaries: close them unflushed, then remove
    writer.impl_.reset();
    fs::remove(csv + ".tmp", ec);
    fs::remove(h5 + ".tmp", ec);
    throw;
  }
  for (const std::string& side : {csv + ".before-restart", csv + ".incomplete", h5 + ".incomplete"}) {
    fs::remove(side, ec);
    if (ec) throw std::runtime_error("cannot remove '" + side + "': " + ec.message());
  }
  return writer;
}

TimeSeriesWriter TimeSeriesWriter::resume(const std::string& run_dir, std::vector<TimeSeriesColumn> columns,
                                          const std::string& step_column, double last_step,
                                          std::size_t expected_rows) {
  const ResumePlan plan = plan_resume(run_dir, columns, step_column, last_step, expected_rows);
  return resume(run_dir, std::move(columns), plan);
}

void TimeSeriesWriter::commit_to(const std::string& csv_path, const std::string& h5_path) {
  sync();  // both files whole and durable under their temporary names
  Impl& m = *impl_;
  // timeseries.h5 first: should the process die between the two renames, the old CSV (the
  // source of a resume) still holds every row the new files hold.
  if (std::rename(m.h5_path.c_str(), h5_path.c_str()) != 0)
    throw std::runtime_error("cannot rename '" + m.h5_path + "' to '" + h5_path + "': " + std::strerror(errno));
  m.h5_path = h5_path;
  if (std::rename(m.csv_path.c_str(), csv_path.c_str()) != 0)
    throw std::runtime_error("cannot rename '" + m.csv_path + "' to '" + csv_path + "': " + std::strerror(errno));
  m.csv_path = csv_path;
  const std::string dir = std::filesystem::path(csv_path).parent_path().string();
  const int fd = ::open(dir.empty() ? "." : dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd >= 0) {
    (void)::fsync(fd);
    (void)::close(fd);
  }
}

void TimeSeriesWriter::close() {
  if (impl_) impl_->close();
}

const std::vector<TimeSeriesColumn>& TimeSeriesWriter::columns() const {
  static const std::vector<TimeSeriesColumn> none;
  return impl_ ? impl_->columns : none;
}

std::size_t TimeSeriesWriter::rows() const { return impl_ ? impl_->rows : 0; }

bool TimeSeriesWriter::is_open() const { return impl_ && impl_->open; }

}  // namespace sph::io
