// TimeSeriesWriter: CSV and HDF5 read back exactly (sph/io/timeseries_writer.hpp).
#include <gtest/gtest.h>
#include <hdf5.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "sph/io/timeseries_writer.hpp"

namespace fs = std::filesystem;
using sph::io::TimeSeriesColumn;
using sph::io::TimeSeriesWriter;

namespace {

// Closes any HDF5 id with the close call its type needs.
class Id {
 public:
  explicit Id(hid_t id) : id_(id) {}
  ~Id() {
    if (id_ < 0) return;
    switch (H5Iget_type(id_)) {
      case H5I_FILE: H5Fclose(id_); break;
      case H5I_GROUP: H5Gclose(id_); break;
      case H5I_DATASET: H5Dclose(id_); break;
      case H5I_DATASPACE: H5Sclose(id_); break;
      case H5I_DATATYPE: H5Tclose(id_); break;
      case H5I_ATTR: H5Aclose(id_); break;
      case H5I_GENPROP_LST: H5Pclose(id_); break;
      default: break;
    }
  }
  Id(const Id&) = delete;
  Id& operator=(const Id&) = delete;
  operator hid_t() const { return id_; }  // NOLINT(google-explicit-constructor)
 private:
  hid_t id_;
};

std::string read_string_attribute(hid_t object, const char* name) {
  Id attr(H5Aopen(object, name, H5P_DEFAULT));
  if (attr < 0) return "<missing>";
  Id type(H5Aget_type(attr));
  if (H5Tis_variable_str(type) <= 0) return "<not a variable-length string>";
  char* text = nullptr;
  if (H5Aread(attr, type, &text) < 0 || text == nullptr) return "<unreadable>";
  std::string out(text);
  H5free_memory(text);
  return out;
}

std::vector<double> read_column(hid_t file, const std::string& name) {
  Id ds(H5Dopen2(file, ("/timeseries/" + name).c_str(), H5P_DEFAULT));
  if (ds < 0) return {};
  Id space(H5Dget_space(ds));
  hsize_t n = 0;
  H5Sget_simple_extent_dims(space, &n, nullptr);
  std::vector<double> out(n);
  if (n > 0) H5Dread(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data());
  return out;
}

struct Csv {
  std::vector<std::string> comments;
  std::string header;
  std::vector<std::vector<double>> rows;
};

Csv read_csv(const fs::path& p) {
  Csv csv;
  std::ifstream in(p);
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty() && line[0] == '#') {
      csv.comments.push_back(line);
    } else if (csv.header.empty()) {
      csv.header = line;
    } else {
      std::vector<double> row;
      std::stringstream fields(line);
      std::string field;
      while (std::getline(fields, field, ',')) row.push_back(std::strtod(field.c_str(), nullptr));
      csv.rows.push_back(row);
    }
  }
  return csv;
}

std::vector<TimeSeriesColumn> columns() {
  return {{"time_s", "s", "Simulated time"},
          {"force_z", "N", "Axial force of the soil on the body"},
          {"depth", "m", "Penetration depth below the undisturbed surface"}};
}

class TimeSeriesWriterTest : public ::testing::Test {
 protected:
  void SetUp() override {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("sph_test_timeseries_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }
  fs::path dir_;
};

}  // namespace

TEST_F(TimeSeriesWriterTest, RoundTripIsExact) {
  // Values whose shortest decimal form needs all 17 digits, plus extremes.
  std::vector<std::vector<double>> expected = {
      {0.0, 0.1, 1.0 / 3.0},
      {std::numeric_limits<double>::denorm_min(), -std::numeric_limits<double>::max(),
       3.141592653589793},
      {1e-300, -2.5e17, std::nextafter(1.0, 2.0)}};
  for (int i = 0; i < 2500; ++i)  // more than two 1024-row chunks
    expected.push_back({i * 1e-5, std::sin(0.01 * i) * 1234.5678, std::exp(-i / 777.0)});

  {
    TimeSeriesWriter writer(dir_.string(), columns());
    for (std::size_t i = 0; i < expected.size(); ++i) {
      writer.append(expected[i]);
      if (i % 500 == 0) writer.flush();
    }
    EXPECT_EQ(writer.rows(), expected.size());
    writer.close();
    writer.close();  // idempotent
    EXPECT_FALSE(writer.is_open());
  }

  const Csv csv = read_csv(dir_ / "timeseries.csv");
  ASSERT_EQ(csv.comments.size(), 3u);
  EXPECT_EQ(csv.comments[0], "# time_s [s]: Simulated time");
  EXPECT_EQ(csv.comments[1], "# force_z [N]: Axial force of the soil on the body");
  EXPECT_EQ(csv.comments[2], "# depth [m]: Penetration depth below the undisturbed surface");
  EXPECT_EQ(csv.header, "time_s,force_z,depth");
  ASSERT_EQ(csv.rows.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    ASSERT_EQ(csv.rows[i].size(), 3u) << "row " << i;
    for (std::size_t j = 0; j < 3; ++j) EXPECT_EQ(csv.rows[i][j], expected[i][j]) << i << "," << j;
  }

  Id file(H5Fopen((dir_ / "timeseries.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  ASSERT_GE(file, 0);
  const auto cols = columns();
  for (std::size_t j = 0; j < cols.size(); ++j) {
    const std::vector<double> values = read_column(file, cols[j].name);
    ASSERT_EQ(values.size(), expected.size()) << cols[j].name;
    for (std::size_t i = 0; i < expected.size(); ++i)
      ASSERT_EQ(values[i], expected[i][j]) << cols[j].name << " row " << i;

    Id ds(H5Dopen2(file, ("/timeseries/" + cols[j].name).c_str(), H5P_DEFAULT));
    EXPECT_EQ(read_string_attribute(ds, "unit"), cols[j].unit);
    EXPECT_EQ(read_string_attribute(ds, "description"), cols[j].description);
    Id type(H5Dget_type(ds));
    EXPECT_GT(H5Tequal(type, H5T_IEEE_F64LE), 0);
    Id dcpl(H5Dget_create_plist(ds));
    hsize_t chunk = 0;
    EXPECT_EQ(H5Pget_chunk(dcpl, 1, &chunk), 1);
    EXPECT_EQ(chunk, TimeSeriesWriter::kChunkRows);
    Id space(H5Dget_space(ds));
    hsize_t dims = 0, maxdims = 0;
    H5Sget_simple_extent_dims(space, &dims, &maxdims);
    EXPECT_EQ(maxdims, H5S_UNLIMITED);
  }
}

TEST_F(TimeSeriesWriterTest, WrongRowSizeThrows) {
  TimeSeriesWriter writer(dir_.string(), columns());
  writer.append({1, 2, 3});
  EXPECT_THROW(writer.append({1, 2}), std::invalid_argument);
  EXPECT_THROW(writer.append({1, 2, 3, 4}), std::invalid_argument);
  EXPECT_THROW(writer.append({}), std::invalid_argument);
  writer.append({4, 5, 6});
  EXPECT_EQ(writer.rows(), 2u);
  writer.close();
  EXPECT_THROW(writer.append({1, 2, 3}), std::logic_error);
  writer.flush();  // no-op after close
  EXPECT_EQ(read_csv(dir_ / "timeseries.csv").rows.size(), 2u);
}

TEST_F(TimeSeriesWriterTest, InvalidColumnsThrow) {
  const std::string d = dir_.string();
  EXPECT_THROW(TimeSeriesWriter(d, {}), std::invalid_argument);
  EXPECT_THROW(TimeSeriesWriter(d, {{"a", "s", ""}, {"a", "s", ""}}), std::invalid_argument);
  EXPECT_THROW(TimeSeriesWriter(d, {{"a,b", "s", ""}}), std::invalid_argument);
  EXPECT_THROW(TimeSeriesWriter(d, {{"a/b", "s", ""}}), std::invalid_argument);
  EXPECT_THROW(TimeSeriesWriter(d, {{"#a", "s", ""}}), std::invalid_argument);
  EXPECT_THROW(TimeSeriesWriter(d, {{"", "s", ""}}), std::invalid_argument);
  EXPECT_THROW(TimeSeriesWriter(d, {{"a", "s", "two\nlines"}}), std::invalid_argument);
  EXPECT_THROW(TimeSeriesWriter((dir_ / "no" / "such").string(), columns()), std::runtime_error);
}

TEST_F(TimeSeriesWriterTest, MoveKeepsWriting) {
  TimeSeriesWriter a(dir_.string(), columns());
  a.append({1, 2, 3});
  TimeSeriesWriter b = std::move(a);
  b.append({4, 5, 6});
  EXPECT_FALSE(a.is_open());  // NOLINT(bugprone-use-after-move)
  b.close();
  EXPECT_EQ(read_csv(dir_ / "timeseries.csv").rows.size(), 2u);
}

// A process that dies without closing (here: _exit, which skips all destructors and HDF5's
// atexit handler) must leave both files readable up to its last flush().
TEST_F(TimeSeriesWriterTest, FlushedRowsSurviveACrash) {
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    try {
      auto* writer = new TimeSeriesWriter(dir_.string(), columns());  // never deleted
      for (int i = 0; i < 10; ++i) writer->append({i * 1.0, i * 2.0, i * 3.0});
      writer->flush();
      for (int i = 10; i < 15; ++i) writer->append({i * 1.0, i * 2.0, i * 3.0});
    } catch (...) {
      ::_exit(2);
    }
    ::_exit(0);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status));
  ASSERT_EQ(WEXITSTATUS(status), 0);

  const Csv csv = read_csv(dir_ / "timeseries.csv");
  ASSERT_GE(csv.rows.size(), 10u);
  for (std::size_t i = 0; i < 10; ++i) EXPECT_EQ(csv.rows[i][2], 3.0 * static_cast<double>(i));

  Id file(H5Fopen((dir_ / "timeseries.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  ASSERT_GE(file, 0) << "timeseries.h5 unreadable after a crash";
  const std::vector<double> force = read_column(file, "force_z");
  ASSERT_EQ(force.size(), 10u);
  for (std::size_t i = 0; i < 10; ++i) EXPECT_EQ(force[i], 2.0 * static_cast<double>(i));
}
