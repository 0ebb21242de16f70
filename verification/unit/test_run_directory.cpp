// RunDirectory markers, atomic text files and summary.json (sph/io/run_directory.hpp,
// sph/io/summary_writer.hpp).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>
#include <stdexcept>
#include <string>

#include "sph/io/run_directory.hpp"
#include "sph/io/summary_writer.hpp"

namespace fs = std::filesystem;
using sph::io::RunDirectory;

namespace {

std::string read_all(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_file(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
}

// A fresh, empty scratch directory per test; kept after a failure for inspection.
class RunDirectoryTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    base_ = fs::temp_directory_path() /
            ("sph_test_run_directory_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(base_);
    fs::create_directories(base_);
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(base_);
  }
  fs::path base_;
};

}  // namespace

TEST_F(RunDirectoryTest, CreatesDirectoryWithParentsAndRunningMarker) {
  const fs::path path = base_ / "a" / "b" / "run";
  RunDirectory dir = RunDirectory::create(path.string());
  EXPECT_TRUE(fs::is_directory(path));
  EXPECT_EQ(dir.path(), path.string());
  EXPECT_EQ(dir.path_of("timeseries.csv"), (path / "timeseries.csv").string());
  ASSERT_TRUE(fs::exists(path / "RUNNING"));
  const std::string marker = read_all(path / "RUNNING");
  EXPECT_NE(marker.find("pid " + std::to_string(::getpid()) + "\n"), std::string::npos) << marker;
  EXPECT_TRUE(std::regex_search(
      marker, std::regex(R"(started \d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ\n)")))
      << marker;
  EXPECT_FALSE(fs::exists(path / "RUNNING.tmp"));
}

TEST_F(RunDirectoryTest, AcceptsExistingEmptyDirectory) {
  const fs::path path = base_ / "empty";
  fs::create_directories(path);
  RunDirectory dir = RunDirectory::create(path.string());
  EXPECT_TRUE(fs::exists(path / "RUNNING"));
}

TEST_F(RunDirectoryTest, RefusesNonEmptyDirectory) {
  const fs::path path = base_ / "old_run";
  fs::create_directories(path);
  write_file(path / "summary.json", "{}");
  try {
    (void)RunDirectory::create(path.string());
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path.string()), std::string::npos) << what;
    EXPECT_NE(what.find("-o"), std::string::npos) << what;
  }
  EXPECT_FALSE(fs::exists(path / "RUNNING"));  // the old run is left alone
  EXPECT_EQ(read_all(path / "summary.json"), "{}");
}

TEST_F(RunDirectoryTest, RefusesExistingFile) {
  const fs::path path = base_ / "a_file";
  write_file(path, "x");
  EXPECT_THROW((void)RunDirectory::create(path.string()), std::runtime_error);
}

TEST_F(RunDirectoryTest, SuccessRemovesRunningAndKeepsSummary) {
  const fs::path path = base_ / "run";
  RunDirectory dir = RunDirectory::create(path.string());
  write_file(path / "timeseries.csv", "t\n0\n");
  sph::io::write_summary_json(dir.path_of("summary.json"),
                              {{"peak_force_N", 123.5}, {"build", sph::io::build_info()}});
  EXPECT_FALSE(dir.finished());
  dir.finish_success();
  EXPECT_TRUE(dir.finished());
  EXPECT_TRUE(dir.succeeded());
  EXPECT_FALSE(fs::exists(path / "RUNNING"));
  EXPECT_FALSE(fs::exists(path / "FAILED"));
  EXPECT_TRUE(fs::exists(path / "timeseries.csv"));
  const std::string text = read_all(path / "summary.json");
  EXPECT_NE(text.find("\n  \"peak_force_N\": 123.5"), std::string::npos) << text;  // indent 2
  EXPECT_EQ(text.back(), '\n');
  const nlohmann::json back = nlohmann::json::parse(text);
  EXPECT_EQ(back.at("peak_force_N").get<double>(), 123.5);
  EXPECT_FALSE(fs::exists(path / "summary.json.tmp"));
}

TEST_F(RunDirectoryTest, FailureWritesFailedAndRenamesResults) {
  const fs::path path = base_ / "run";
  RunDirectory dir = RunDirectory::create(path.string());
  write_file(path / "timeseries.csv", "t\n0\n");
  write_file(path / "timeseries.h5", "h5");
  write_file(path / "snapshots.xdmf", "<Xdmf/>");
  fs::create_directories(path / "snapshots");
  write_file(path / "snapshots" / "snapshot_000000.h5", "s");
  dir.finish_failure("solver diverged at step 12");

  EXPECT_FALSE(fs::exists(path / "RUNNING"));
  ASSERT_TRUE(fs::exists(path / "FAILED"));
  const std::string failed = read_all(path / "FAILED");
  EXPECT_NE(failed.find("solver diverged at step 12\n"), std::string::npos) << failed;
  EXPECT_TRUE(std::regex_search(failed, std::regex(R"(failed \d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ)")))
      << failed;
  for (const char* name : {"timeseries.csv", "timeseries.h5", "snapshots.xdmf"}) {
    EXPECT_FALSE(fs::exists(path / name)) << name;
    EXPECT_TRUE(fs::exists(path / (std::string(name) + ".incomplete"))) << name;
  }
  EXPECT_EQ(read_all(path / "timeseries.csv.incomplete"), "t\n0\n");
  EXPECT_FALSE(fs::exists(path / "summary.json"));
  EXPECT_TRUE(fs::exists(path / "snapshots" / "snapshot_000000.h5"));  // complete on its own
}

TEST_F(RunDirectoryTest, FailureWithoutResultFilesAndStraySummary) {
  const fs::path path = base_ / "run";
  RunDirectory dir = RunDirectory::create(path.string());
  write_file(path / "summary.json", "{}");
  dir.finish_failure("out of memory");
  EXPECT_TRUE(fs::exists(path / "FAILED"));
  EXPECT_FALSE(fs::exists(path / "summary.json"));
  EXPECT_TRUE(fs::exists(path / "summary.json.incomplete"));
  EXPECT_FALSE(fs::exists(path / "timeseries.csv.incomplete"));
}

TEST_F(RunDirectoryTest, MovedFromCannotFinish) {
  RunDirectory dir = RunDirectory::create((base_ / "run").string());
  RunDirectory moved = std::move(dir);
  EXPECT_THROW(dir.finish_failure("x"), std::logic_error);  // NOLINT(bugprone-use-after-move)
  EXPECT_THROW(dir.finish_success(), std::logic_error);     // NOLINT(bugprone-use-after-move)
  EXPECT_FALSE(moved.finished());
  EXPECT_TRUE(fs::exists(base_ / "run" / "RUNNING"));
  moved.finish_success();
  EXPECT_TRUE(moved.succeeded());
}

// Catch blocks at several levels may each call finish_failure: only the first one counts.
TEST_F(RunDirectoryTest, RepeatedFailureKeepsFirstReason) {
  const fs::path path = base_ / "run";
  RunDirectory dir = RunDirectory::create(path.string());
  dir.finish_failure("first reason");
  EXPECT_NO_THROW(dir.finish_failure("second reason"));
  const std::string failed = read_all(path / "FAILED");
  EXPECT_NE(failed.find("first reason"), std::string::npos);
  EXPECT_EQ(failed.find("second reason"), std::string::npos);
  EXPECT_TRUE(dir.failed());
  EXPECT_THROW(dir.finish_success(), std::logic_error);  // a failed run never succeeds
  EXPECT_FALSE(fs::exists(path / "RUNNING"));
}

// A failure reported after success (something failed after finish_success) still wins.
TEST_F(RunDirectoryTest, FailureAfterSuccessMarksFailed) {
  const fs::path path = base_ / "run";
  RunDirectory dir = RunDirectory::create(path.string());
  sph::io::write_summary_json(dir.path_of("summary.json"), {{"ok", true}});
  dir.finish_success();
  EXPECT_NO_THROW(dir.finish_success());  // repeated success: no-op
  dir.finish_failure("failed while reporting");
  EXPECT_TRUE(dir.failed());
  EXPECT_TRUE(fs::exists(path / "FAILED"));
  EXPECT_FALSE(fs::exists(path / "summary.json"));
  EXPECT_TRUE(fs::exists(path / "summary.json.incomplete"));
}

TEST_F(RunDirectoryTest, UnfinishedRunKeepsRunningMarker) {
  { RunDirectory dir = RunDirectory::create((base_ / "run").string()); }
  EXPECT_TRUE(fs::exists(base_ / "run" / "RUNNING"));
}

TEST_F(RunDirectoryTest, AtomicWriteReplacesWholeFile) {
  const fs::path p = base_ / "scene.yaml";
  sph::io::write_text_file_atomically(p.string(), "first version, longer\n");
  sph::io::write_text_file_atomically(p.string(), "second\n");
  EXPECT_EQ(read_all(p), "second\n");
  EXPECT_FALSE(fs::exists(base_ / "scene.yaml.tmp"));
  EXPECT_THROW(sph::io::write_text_file_atomically((base_ / "missing" / "x").string(), "x"),
               std::runtime_error);
}

TEST(BuildInfo, HasAllFields) {
  const nlohmann::json info = sph::io::build_info();
  for (const char* key : {"version", "git_commit", "compiler", "build_type", "hostname"}) {
    ASSERT_TRUE(info.contains(key)) << key;
    EXPECT_TRUE(info.at(key).is_string()) << key;
    EXPECT_FALSE(info.at(key).get<std::string>().empty()) << key;
  }
  EXPECT_TRUE(info.at("assertions").is_boolean());
  EXPECT_GE(info.at("cxx_standard").get<long>(), 201703L);
}
