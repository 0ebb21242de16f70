// Checkpoints and the restart's file handling (issue 5, part 4): checkpoint files round-trip
// every value bit for bit and refuse what is not one; only the newest K are kept; the time
// series and snapshots are cut back to a checkpoint; the run directory's lock and INTERRUPTED
// marker, and the restart's refusals.
#include <gtest/gtest.h>
#include <hdf5.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <functional>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "sph/io/checkpoint_writer.hpp"
#include "sph/io/run_directory.hpp"
#include "sph/io/snapshot_writer.hpp"
#include "sph/io/summary_writer.hpp"
#include "sph/io/timeseries_writer.hpp"

namespace fs = std::filesystem;

namespace {

class CheckpointTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    base_ = fs::temp_directory_path() /
            ("sph-ckpt-" + std::to_string(::getpid()) + "-" + info->test_suite_name() + "-" + info->name());
    fs::remove_all(base_);
    fs::create_directories(base_);
  }
  void TearDown() override { fs::remove_all(base_); }
  fs::path base_;
};

std::string read_all(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void write_all(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
}

/// A checkpoint with every kind of entry and awkward values.
sph::io::Checkpoint sample_checkpoint(std::int64_t step) {
  sph::io::Checkpoint c;
  c.scene_yaml = "name: test\n# \xc3\xa9t\xc3\xa9\nrun: {end_time_s: 1.0}\n";
  sph::EngineState& e = c.engine;
  e.engine = "cpu-reference";
  e.precision = "float64";
  e.particle_count = 3;
  e.step = step;
  e.time_s = 1.0 / 3.0;
  e.dt_s = 1e-310;  // subnormal
  e.settling = true;
  e.accumulated.plastic_dissipated = -0.0;
  e.accumulated.viscous_dissipated = 0.1;
  e.accumulated.drive_work = 12.5;
  e.wall_force = {1, -2, 3};
  e.gravity_impulse = {0, 0, -9.81};
  for (int b = 0; b < 2; ++b) {
    sph::BodyState s;
    s.position = {0.1 * b, 0.2, 0.3};
    s.orientation = {std::sqrt(0.5), 0, std::sqrt(0.5), 0};
    s.velocity = {0, 0, -4};
    s.angular_velocity = {1e-20, 0, 5};
    s.motion = b == 0 ? sph::BodyMotion::free : sph::BodyMotion::prescribed;
    s.force = {0, 0, 1234.5};
    s.torque = {1, 2, 3};
    s.drive_work = b;
    e.bodies.push_back(s);
  }
  sph::StateRecord& r = e.data;
  r.set_array("f64", std::vector<double>{std::numeric_limits<double>::quiet_NaN(), -0.0,
                                         std::numeric_limits<double>::infinity(), 4.9e-324});
  const std::vector<float> f32 = {1.5f, -2.25f, 3e-40f, 7.0f, 8.0f, 9.0f, 10.0f, 11.0f};
  r.set_array("f32_2x4", f32.data(), 2, 4);
  r.set_array("i64", std::vector<std::int64_t>{std::numeric_limits<std::int64_t>::min(), -1, 0, 1});
  r.set_array("i32", std::vector<std::int32_t>{-7, 7});
  r.set_array("u32", std::vector<std::uint32_t>{0xFFFFFFFFu, 0});
  r.set_array("u8", std::vector<std::uint8_t>{0, 1, 2, 255});
  r.set_array("empty", std::vector<double>{});
  r.set_array("empty_2d", static_cast<const double*>(nullptr), 0, 5);
  r.set_real("pi", 3.141592653589793);
  r.set_real("minus_inf", -std::numeric_limits<double>::infinity());
  r.set_integer("big", std::numeric_limits<std::int64_t>::max());
  r.set_text("text", "a\nb");
  c.driver.set_real("peak", 2081.1838);
  c.driver.set_array("restarted_from_steps", std::vector<std::int64_t>{5, 10});
  return c;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void expect_same_record(const sph::StateRecord& a, const sph::StateRecord& b) {
  ASSERT_EQ(a.reals.size(), b.reals.size());
  for (const auto& [k, v] : a.reals) EXPECT_TRUE(same_bits(v, b.real(k))) << k;
  EXPECT_EQ(a.integers, b.integers);
  EXPECT_EQ(a.texts, b.texts);
  ASSERT_EQ(a.arrays.size(), b.arrays.size());
  for (const auto& [k, v] : a.arrays) {
    const sph::StateArray& w = b.arrays.at(k);
    EXPECT_EQ(v.type, w.type) << k;
    EXPECT_EQ(v.rows, w.rows) << k;
    EXPECT_EQ(v.columns, w.columns) << k;
    EXPECT_EQ(v.bytes, w.bytes) << k;
  }
}

using CheckpointFile = CheckpointTest;

TEST_F(CheckpointFile, RoundTripsEveryValueBitForBit) {
  const sph::io::Checkpoint c = sample_checkpoint(42);
  const std::string path = sph::io::write_checkpoint(base_.string(), c, 2);
  EXPECT_EQ(path, (base_ / "checkpoints" / "checkpoint_000000000042.h5").string());
  EXPECT_EQ(sph::io::checkpoint_name(42), "checkpoints/checkpoint_000000000042.h5");
  EXPECT_FALSE(fs::exists(path + ".tmp"));
  const sph::io::Checkpoint b = sph::io::read_checkpoint(path);
  EXPECT_EQ(b.path, path);
  EXPECT_EQ(b.scene_yaml, c.scene_yaml);
  EXPECT_EQ(b.scene_hash, sph::io::text_hash(c.scene_yaml));
  EXPECT_FALSE(b.written_utc.empty());
  EXPECT_EQ(b.build_commit, sph::io::build_commit());
  const sph::EngineState& e = b.engine;
  EXPECT_EQ(e.engine, "cpu-reference");
  EXPECT_EQ(e.precision, "float64");
  EXPECT_EQ(e.particle_count, 3u);
  EXPECT_EQ(e.step, 42);
  EXPECT_TRUE(same_bits(e.time_s, c.engine.time_s));
  EXPECT_TRUE(same_bits(e.dt_s, 1e-310));
  EXPECT_TRUE(e.settling);
  EXPECT_EQ(std::memcmp(&e.accumulated, &c.engine.accumulated, sizeof e.accumulated), 0);
  EXPECT_EQ(std::memcmp(&e.wall_force, &c.engine.wall_force, sizeof e.wall_force), 0);
  EXPECT_EQ(std::memcmp(&e.gravity_impulse, &c.engine.gravity_impulse, sizeof e.gravity_impulse), 0);
  ASSERT_EQ(e.bodies.size(), 2u);
  for (int k = 0; k < 2; ++k) EXPECT_EQ(std::memcmp(&e.bodies[k], &c.engine.bodies[k], sizeof e.bodies[k]), 0) << k;
  {
    SCOPED_TRACE("engine data");
    expect_same_record(c.engine.data, e.data);
  }
  SCOPED_TRACE("driver");
  expect_same_record(c.driver, b.driver);
}

TEST_F(CheckpointFile, KeepsOnlyTheNewestAndListsByStep) {
  for (const std::int64_t step : {5, 100, 20, 1000, 7}) sph::io::write_checkpoint(base_.string(), sample_checkpoint(step), 3);
  write_all(base_ / "checkpoints" / "checkpoint_000000009999.h5.tmp", "partial");
  write_all(base_ / "checkpoints" / "notes.txt", "x");
  const std::vector<std::string> all = sph::io::list_checkpoints(base_.string());
  ASSERT_EQ(all.size(), 3u);
  // Each write removes the oldest by step beyond 3: after 5, 100, 20, 1000 -> {20, 100, 1000};
  // 7 is then the oldest of four and goes at once.
  EXPECT_EQ(fs::path(all[0]).filename(), "checkpoint_000000000020.h5");
  EXPECT_EQ(fs::path(all[1]).filename(), "checkpoint_000000000100.h5");
  EXPECT_EQ(fs::path(all[2]).filename(), "checkpoint_000000001000.h5");
  EXPECT_TRUE(sph::io::list_checkpoints((base_ / "nothing").string()).empty());
}

TEST_F(CheckpointFile, RefusesWhatIsNotAReadableCheckpoint) {
  auto refused = [](const std::string& path, const std::string& wanted) {
    try {
      (void)sph::io::read_checkpoint(path);
      ADD_FAILURE() << path << " was read";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(wanted), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << "names the file: " << e.what();
    }
  };
  refused((base_ / "missing.h5").string(), "does not exist");
  write_all(base_ / "text.h5", "this is not HDF5");
  refused((base_ / "text.h5").string(), "not an HDF5 file or damaged");
  // An HDF5 file that is not a checkpoint.
  {
    const hid_t f = H5Fcreate((base_ / "other.h5").c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    H5Fclose(f);
  }
  refused((base_ / "other.h5").string(), "is not a footpad-sph checkpoint");
  // Cut short (a copy of half a checkpoint: what no atomic write leaves, but a disk could).
  const std::string good = sph::io::write_checkpoint(base_.string(), sample_checkpoint(3), 2);
  const std::string bytes = read_all(good);
  write_all(base_ / "half.h5", bytes.substr(0, bytes.size() / 2));
  EXPECT_THROW((void)sph::io::read_checkpoint((base_ / "half.h5").string()), std::runtime_error);
  // Another format version.
  {
    const hid_t f = H5Fopen(good.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    const hid_t a = H5Aopen(f, "format_version", H5P_DEFAULT);
    const std::int64_t v = 99;
    H5Awrite(a, H5T_NATIVE_INT64, &v);
    H5Aclose(a);
    H5Fclose(f);
  }
  refused(good, "has format version 99; this sph reads versions 1 and 2");
  // A missing group.
  const std::string other = sph::io::write_checkpoint(base_.string(), sample_checkpoint(4), 2);
  {
    const hid_t f = H5Fopen(other.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    H5Ldelete(f, "driver", H5P_DEFAULT);
    H5Fclose(f);
  }
  refused(other, "group /driver is missing");
}

/// `path` with the byte at `offset` flipped (every bit).
void flip_byte(const std::string& path, std::size_t offset) {
  std::string bytes = read_all(path);
  ASSERT_LT(offset, bytes.size());
  bytes[offset] = static_cast<char>(~bytes[offset]);
  write_all(path, bytes);
}

/// Where the bytes of `value` first appear in `path`.
template <class T>
std::size_t offset_of(const std::string& path, const T& value) {
  const std::string bytes = read_all(path);
  const std::size_t at = bytes.find(std::string(reinterpret_cast<const char*>(&value), sizeof value));
  EXPECT_NE(at, std::string::npos) << "test bug: the value is not in the file";
  return at == std::string::npos ? 0 : at;
}

TEST_F(CheckpointFile, OneFlippedByteAnywhereIsCaught) {
  // A byte of an array's data, of an attribute of a group, of a root attribute, of the scene
  // text: each read fails naming the file as damaged, where the flip used to be read silently.
  struct Place {
    const char* what;
    std::function<std::size_t(const std::string&)> offset;
    const char* message;
  };
  const double pi = 3.141592653589793, peak = 2081.1838, time = 1.0 / 3.0;
  const float f32[4] = {1.5f, -2.25f, 3e-40f, 7.0f};  // the first row of sample_checkpoint's f32_2x4
  const std::vector<Place> places = {
      {"an array", [&](const std::string& p) { return offset_of(p, f32) + 9; }, "the data of /engine_data/f32_2x4"},
      {"a real of the engine's own record", [&](const std::string& p) { return offset_of(p, pi) + 7; },
       "the attributes of /engine_data"},
      {"a real of the driver's record", [&](const std::string& p) { return offset_of(p, peak); },
       "the attributes of /driver"},
      {"the time (root and /engine)", [&](const std::string& p) { return offset_of(p, time) + 3; }, "is damaged"},
      {"the scene text", [&](const std::string& p) { return read_all(p).find("scene: yes") + 7; }, "is damaged"},
  };
  int step = 10;
  for (const Place& place : places) {
    sph::io::Checkpoint c = sample_checkpoint(step++);
    c.scene_yaml = "scene: yes\n";
    const std::string path = sph::io::write_checkpoint((base_ / "flip").string(), c, 10);
    ASSERT_NO_THROW((void)sph::io::read_checkpoint(path)) << place.what;
    flip_byte(path, place.offset(path));
    try {
      (void)sph::io::read_checkpoint(path);
      ADD_FAILURE() << "a flipped byte in " << place.what << " was read";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(place.message), std::string::npos) << place.what << ": " << e.what();
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
  }
}

TEST_F(CheckpointFile, VersionOneFilesWithoutChecksumsAreStillRead) {
  const std::string path = sph::io::write_checkpoint(base_.string(), sample_checkpoint(5), 2);
  {
    // What an sph before checksums wrote: version 1, no checksum attributes.
    const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    const hid_t a = H5Aopen(f, "format_version", H5P_DEFAULT);
    const std::int64_t v = 1;
    H5Awrite(a, H5T_NATIVE_INT64, &v);
    H5Aclose(a);
    H5Adelete(f, "checksum_fnv1a64");
    for (const char* group : {"engine", "engine_data", "driver"}) {
      const hid_t g = H5Gopen2(f, group, H5P_DEFAULT);
      H5Adelete(g, "checksum_fnv1a64");
      H5Gclose(g);
    }
    const hid_t d = H5Dopen2(f, "engine_data/u8", H5P_DEFAULT);
    H5Adelete(d, "checksum_fnv1a64");
    H5Dclose(d);
    H5Fclose(f);
  }
  const sph::io::Checkpoint back = sph::io::read_checkpoint(path);
  expect_same_record(back.engine.data, sample_checkpoint(5).engine.data);
  // A version 2 file that lost a dataset's checksum is damaged.
  const std::string v2 = sph::io::write_checkpoint(base_.string(), sample_checkpoint(6), 2);
  {
    const hid_t f = H5Fopen(v2.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    const hid_t d = H5Dopen2(f, "engine_data/u8", H5P_DEFAULT);
    H5Adelete(d, "checksum_fnv1a64");
    H5Dclose(d);
    H5Fclose(f);
  }
  EXPECT_THROW((void)sph::io::read_checkpoint(v2), std::runtime_error);
}

TEST(StateRecord, GettersNameTheMissingOrMismatchedEntry) {
  sph::StateRecord r;
  r.source = "file.h5:/engine_data";
  r.set_array("x", std::vector<double>{1, 2, 3});
  try {
    (void)r.array<double>("x", 4);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "file.h5:/engine_data: array 'x' is 3 x 1 float64, expected 4 x 1 float64");
  }
  EXPECT_THROW((void)r.array<float>("x", 3), std::runtime_error);
  try {
    (void)r.real("dt_s");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "file.h5:/engine_data: value 'dt_s' is missing");
  }
}

// ---------------------------------------------------------------------------------------------
// The time series and snapshots cut back to a checkpoint

using Resume = CheckpointTest;

std::vector<sph::io::TimeSeriesColumn> columns() {
  return {{"time_s", "s", "time"}, {"step", "1", "step"}, {"value", "J", "a value"}};
}

TEST_F(Resume, TheTimeSeriesKeepsTheRowsUpToTheCheckpointStep) {
  const std::string dir = base_.string();
  std::string expected;
  {
    sph::io::TimeSeriesWriter w(dir, columns());
    for (int s = 0; s <= 10; s += 2) {
      w.append({s * 1e-5, static_cast<double>(s), 1.0 / (s + 3)});
      if (s == 6) {
        w.sync();
        expected = read_all(base_ / "timeseries.csv");
      }
    }
    w.close();
  }
  {
    std::ofstream csv(base_ / "timeseries.csv", std::ios::app);
    csv << "1e-4,12,0.1";  // a last line cut short by a kill
  }
  {
    sph::io::TimeSeriesWriter w = sph::io::TimeSeriesWriter::resume(dir, columns(), "step", 6, 4);
    EXPECT_EQ(w.rows(), 4u);
    EXPECT_EQ(read_all(base_ / "timeseries.csv"), expected);
    EXPECT_FALSE(fs::exists(base_ / "timeseries.csv.before-restart"));
    w.append({8e-5, 8.0, 1.0 / 11});
    w.close();
  }
  // The HDF5 copy holds the kept rows and the new one.
  const hid_t f = H5Fopen((base_ / "timeseries.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  const hid_t d = H5Dopen2(f, "/timeseries/step", H5P_DEFAULT);
  const hid_t space = H5Dget_space(d);
  hsize_t n = 0;
  H5Sget_simple_extent_dims(space, &n, nullptr);
  std::vector<double> steps(n);
  H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, steps.data());
  H5Sclose(space);
  H5Dclose(d);
  H5Fclose(f);
  EXPECT_EQ(steps, (std::vector<double>{0, 2, 4, 6, 8}));
}

TEST_F(Resume, TheTimeSeriesRefusesRowsThatDoNotMatchTheCheckpoint) {
  const std::string dir = base_.string();
  {
    sph::io::TimeSeriesWriter w(dir, columns());
    for (int s = 0; s <= 4; ++s) w.append({0.0, static_cast<double>(s), 0.0});
  }
  const std::string before = read_all(base_ / "timeseries.csv");
  try {
    (void)sph::io::TimeSeriesWriter::resume(dir, columns(), "step", 3, 7);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("holds 4 rows up to step 3, the checkpoint expects 7"), std::string::npos)
        << e.what();
  }
  EXPECT_EQ(read_all(base_ / "timeseries.csv"), before) << "a refused resume changes nothing";
  auto other = columns();
  other[2].name = "other";
  EXPECT_THROW((void)sph::io::TimeSeriesWriter::resume(dir, other, "step", 3, 4), std::runtime_error);
  fs::remove(base_ / "timeseries.csv");
  EXPECT_THROW((void)sph::io::TimeSeriesWriter::resume(dir, columns(), "step", 3, 4), std::runtime_error);
}

TEST_F(Resume, AnEarlierRebuildCutShortIsTakenUpFromItsSideCopy) {
  const std::string dir = base_.string();
  {
    sph::io::TimeSeriesWriter w(dir, columns());
    for (int s = 0; s <= 4; ++s) w.append({0.0, static_cast<double>(s), 0.5});
  }
  const std::string full = read_all(base_ / "timeseries.csv");
  // A resume that was killed after renaming the CSV and while rewriting it.
  fs::rename(base_ / "timeseries.csv", base_ / "timeseries.csv.before-restart");
  write_all(base_ / "timeseries.csv", full.substr(0, full.size() / 2));
  sph::io::TimeSeriesWriter w = sph::io::TimeSeriesWriter::resume(dir, columns(), "step", 4, 5);
  EXPECT_EQ(read_all(base_ / "timeseries.csv"), full);
  EXPECT_FALSE(fs::exists(base_ / "timeseries.csv.before-restart"));
}

TEST_F(Resume, SnapshotsAfterTheCheckpointAreDeletedAndTheIndexRewritten) {
  const std::string dir = base_.string();
  const double x[2] = {0.1, 0.2}, y[2] = {0, 0}, z[2] = {1, 2};
  const std::uint8_t kind[2] = {0, 1};
  const std::int64_t id[2] = {0, 1};
  std::string xdmf_after_two;
  {
    sph::io::SnapshotWriter w(dir);
    for (int k = 0; k < 3; ++k) {
      sph::SnapshotView v;
      v.time_s = 0.001 * k;
      v.step = 10 * k;
      v.count = 2;
      v.position[0] = x;
      v.position[1] = y;
      v.position[2] = z;
      v.density = z;
      v.kind = kind;
      v.particle_id = id;
      w.write(v);
      if (k == 1) xdmf_after_two = read_all(base_ / "snapshots.xdmf");
    }
  }
  write_all(base_ / "snapshots" / "snapshot_000003.h5.tmp", "partial");
  sph::io::SnapshotWriter w = sph::io::SnapshotWriter::resume(dir, 2);
  EXPECT_EQ(w.snapshot_count(), 2u);
  EXPECT_TRUE(fs::exists(base_ / "snapshots" / "snapshot_000001.h5"));
  EXPECT_FALSE(fs::exists(base_ / "snapshots" / "snapshot_000002.h5"));
  EXPECT_FALSE(fs::exists(base_ / "snapshots" / "snapshot_000003.h5.tmp"));
  EXPECT_EQ(read_all(base_ / "snapshots.xdmf"), xdmf_after_two) << "the index as it was at the checkpoint";
  fs::remove(base_ / "snapshots" / "snapshot_000001.h5");
  EXPECT_THROW((void)sph::io::SnapshotWriter::resume(dir, 2), std::runtime_error);
}

// ---------------------------------------------------------------------------------------------
// The run directory of a restart

using RestartDirectory = CheckpointTest;

std::string refusal(const std::string& path) {
  try {
    sph::io::RunDirectory::open_unfinished(path);
  } catch (const sph::io::RestartRefused& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST_F(RestartDirectory, InterruptedRunsResumeAndLiveOnesAreRefused) {
  const std::string path = (base_ / "run").string();
  {
    sph::io::RunDirectory live = sph::io::RunDirectory::create(path);
    // The lock is held while the RunDirectory lives (here: by this very process).
    EXPECT_NE(refusal(path).find("the run is still going (pid " + std::to_string(::getpid()) + ")"),
              std::string::npos)
        << refusal(path);
    live.finish_interrupted("interrupted by SIGINT after step 7");
    EXPECT_TRUE(live.interrupted());
    EXPECT_THROW(live.finish_success(), std::logic_error);
  }
  EXPECT_TRUE(fs::exists(base_ / "run" / "INTERRUPTED"));
  EXPECT_FALSE(fs::exists(base_ / "run" / "RUNNING"));
  EXPECT_NE(read_all(base_ / "run" / "INTERRUPTED").find("after step 7\nstop_reason interrupted\ninterrupted 20"),
            std::string::npos);
  {
    sph::io::RunDirectory dir = sph::io::RunDirectory::open_unfinished(path);
    EXPECT_TRUE(fs::exists(base_ / "run" / "INTERRUPTED")) << "nothing changes before resume()";
    EXPECT_THROW(dir.finish_failure("x"), std::logic_error) << "an untouched run is not marked failed";
    dir.resume();
    EXPECT_FALSE(fs::exists(base_ / "run" / "INTERRUPTED"));
    EXPECT_NE(read_all(base_ / "run" / "RUNNING").find("pid " + std::to_string(::getpid()) + "\n"), std::string::npos);
  }
  // Left RUNNING (as a killed run leaves it): resumable once its process is gone.
  EXPECT_EQ(refusal(path), "(accepted)");
}

TEST_F(RestartDirectory, CompletedFailedAndForeignDirectoriesAreRefused) {
  EXPECT_NE(refusal((base_ / "nowhere").string()).find("no such run directory"), std::string::npos);
  const std::string done = (base_ / "done").string();
  {
    sph::io::RunDirectory d = sph::io::RunDirectory::create(done);
    sph::io::write_summary_json(d.path_of("summary.json"), {{"ok", true}});
    d.finish_success();
  }
  EXPECT_NE(refusal(done).find("the run has completed"), std::string::npos) << refusal(done);
  const std::string failed = (base_ / "failed").string();
  {
    sph::io::RunDirectory d = sph::io::RunDirectory::create(failed);
    d.finish_failure("the disk is full");
  }
  // A failed run without a checkpoint has nothing to continue from ...
  EXPECT_NE(refusal(failed).find("the run failed (FAILED: the disk is full) before its first checkpoint"),
            std::string::npos)
      << refusal(failed);
  EXPECT_NE(read_all(base_ / "failed" / "FAILED").find("the disk is full\nstop_reason failed\nfailed 20"),
            std::string::npos);
  // ... one with a checkpoint continues (a full disk, a lost node), and resume() takes FAILED away.
  fs::create_directories(base_ / "failed" / "checkpoints");
  write_all(base_ / "failed" / "checkpoints" / "checkpoint_000000000004.h5", "x");
  write_all(base_ / "failed" / "summary.json.incomplete", "{}");
  {
    sph::io::RunDirectory d = sph::io::RunDirectory::open_unfinished(failed);
    EXPECT_EQ(d.stopped(), sph::io::RunDirectory::Stopped::failed);
    EXPECT_TRUE(d.untouched());
    EXPECT_TRUE(fs::exists(base_ / "failed" / "FAILED")) << "nothing changes before resume()";
    d.resume();
    EXPECT_FALSE(fs::exists(base_ / "failed" / "FAILED"));
    EXPECT_FALSE(fs::exists(base_ / "failed" / "summary.json.incomplete"));
    EXPECT_TRUE(fs::exists(base_ / "failed" / "RUNNING"));
  }
  fs::create_directories(base_ / "foreign");
  EXPECT_NE(refusal((base_ / "foreign").string()).find("none of RUNNING, INTERRUPTED or FAILED"), std::string::npos);
}

}  // namespace
