// Issue 5, parts 3 and 4 on the CPU engine: a run continued from a saved state (in memory and
// through a checkpoint file) is bit-identical to the uninterrupted one, whatever the thread
// count; the run driver continues an interrupted run to the same time series and summary; the
// watchdog stops at the first bad step naming the step and the particle.
#include <gtest/gtest.h>

#include <omp.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <unistd.h>
#include <utility>

#include "compare.hpp"
#include "sph/io/checkpoint_writer.hpp"
#include "sph/io/run_directory.hpp"
#include "sph/particles/generate.hpp"
#include "sph/reference/cpu_engine.hpp"
#include "sph/run/engine_state.hpp"
#include "sph/run/run_driver.hpp"
#include "sph/run/watchdog.hpp"
#include "sph/scene/scene_loader.hpp"
#include "test_scenes.hpp"

namespace fs = std::filesystem;

namespace {

using sph::test::same_bits;

/// An impact fast enough that the neighbour lists are rebuilt (and the particles re-sorted)
/// before and after the restart point.
sph::Scene restart_scene() {
  sph::Scene s = sph::test::small_impact(0.008, 0.07, sph::BodyMotion::free, {0.3, -0.2, -4.0});
  s.bodies[0].angular_velocity_rad_s = {0.0, 3.0, 10.0};
  s.bodies[0].initial_gap_m = 0.0;
  return s;
}

/// Every ParticleSet array, body state and diagnostic value equal bit for bit.
void expect_bit_identical(sph::reference::CpuEngine& a, sph::reference::CpuEngine& b) {
  const sph::ParticleSet& p = a.particles();
  const sph::ParticleSet& q = b.particles();
  EXPECT_TRUE(same_bits(p.x, q.x) && same_bits(p.y, q.y) && same_bits(p.z, q.z)) << "position";
  EXPECT_TRUE(same_bits(p.vx, q.vx) && same_bits(p.vy, q.vy) && same_bits(p.vz, q.vz)) << "velocity";
  EXPECT_TRUE(same_bits(p.density, q.density)) << "density";
  EXPECT_TRUE(same_bits(p.sxx, q.sxx) && same_bits(p.syy, q.syy) && same_bits(p.szz, q.szz) &&
              same_bits(p.sxy, q.sxy) && same_bits(p.syz, q.syz) && same_bits(p.sxz, q.sxz))
      << "stress";
  EXPECT_TRUE(same_bits(p.plastic_strain, q.plastic_strain)) << "plastic strain";
  EXPECT_TRUE(same_bits(p.mass, q.mass) && same_bits(p.kind, q.kind) && same_bits(p.body_id, q.body_id) &&
              same_bits(p.id, q.id))
      << "mass, kind, body, id (the order)";
  EXPECT_TRUE(same_bits(p.body_rx, q.body_rx) && same_bits(p.body_ry, q.body_ry) && same_bits(p.body_rz, q.body_rz))
      << "body-frame offsets";
  ASSERT_EQ(a.bodies().size(), b.bodies().size());
  for (std::size_t k = 0; k < a.bodies().size(); ++k) {
    const sph::BodyState s = sph::body_state(a.bodies()[k]), t = sph::body_state(b.bodies()[k]);
    EXPECT_EQ(std::memcmp(&s, &t, sizeof s), 0) << "body " << k << " state, force, torque, drive work";
  }
  EXPECT_EQ(a.time(), b.time());
  EXPECT_EQ(a.step_count(), b.step_count());
  const sph::StepDiagnostics d = a.diagnostics(), e = b.diagnostics();
  EXPECT_EQ(std::memcmp(&d.energy, &e.energy, sizeof d.energy), 0) << "energies";
  EXPECT_EQ(std::memcmp(&d.momentum, &e.momentum, sizeof d.momentum), 0) << "momentum";
  EXPECT_EQ(std::memcmp(&d.wall_impulse, &e.wall_impulse, sizeof d.wall_impulse), 0) << "wall impulse";
  EXPECT_EQ(std::memcmp(&d.gravity_impulse, &e.gravity_impulse, sizeof d.gravity_impulse), 0) << "gravity impulse";
  EXPECT_EQ(d.dt_s, e.dt_s);
}

/// Advances an engine by `steps` steps.
void advance(sph::Engine& engine, int steps) {
  for (int s = 0; s < steps; ++s) engine.step();
}

class TempDir : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    base_ = fs::temp_directory_path() /
            ("sph-restart-" + std::to_string(::getpid()) + "-" + info->test_suite_name() + "-" + info->name());
    fs::remove_all(base_);
    fs::create_directories(base_);
    sph::clear_stop_request();
  }
  void TearDown() override {
    sph::clear_stop_request();
    fs::remove_all(base_);
  }
  fs::path base_;
};

using CpuRestart = TempDir;

constexpr int kSteps = 60;

TEST_F(CpuRestart, ContinuedRunIsBitIdenticalToTheUninterruptedOne) {
  const sph::Scene scene = restart_scene();
  const sph::ParticleSet initial = sph::generate_particles(scene);
  sph::reference::CpuEngine straight(scene, initial);
  straight.release_bodies();
  advance(straight, kSteps);

  sph::reference::CpuEngine first(scene, initial);
  first.release_bodies();
  advance(first, kSteps / 2);
  const std::size_t builds_at_save = first.neighbour_list_builds();
  sph::EngineState saved;
  first.save_state(saved);

  // In memory.
  sph::reference::CpuEngine second(scene, initial);
  second.restore_state(saved);
  advance(second, kSteps / 2);
  {
    SCOPED_TRACE("restored from memory");
    expect_bit_identical(straight, second);
  }
  EXPECT_GT(builds_at_save, 1u) << "the lists must have been rebuilt (and re-sorted) before the save";
  EXPECT_GT(straight.neighbour_list_builds(), builds_at_save) << "and after it";

  // Through a checkpoint file.
  sph::io::Checkpoint c;
  c.scene_yaml = sph::resolved_scene_yaml(scene);
  c.engine = saved;
  c.driver.set_real("anything", 1.0);
  const std::string path = sph::io::write_checkpoint(base_.string(), c, 2);
  const sph::io::Checkpoint back = sph::io::read_checkpoint(path);
  EXPECT_EQ(back.scene_yaml, c.scene_yaml);
  sph::reference::CpuEngine third(scene, initial);
  third.restore_state(back.engine);
  advance(third, kSteps / 2);
  SCOPED_TRACE("restored from a checkpoint file");
  expect_bit_identical(straight, third);
}

TEST_F(CpuRestart, TheThreadCountDoesNotChangeABit) {
  // Sums go through fixed blocks added in block order (reference/src/block_sums.hpp): a run
  // continued with another --threads is still the same run.
  const sph::Scene scene = restart_scene();
  const sph::ParticleSet initial = sph::generate_particles(scene);
  const int threads = omp_get_max_threads();
  sph::reference::CpuEngineOptions one;
  one.threads = 1;
  sph::reference::CpuEngine a(scene, initial, one);
  a.release_bodies();
  advance(a, kSteps / 2);
  sph::EngineState saved;
  a.save_state(saved);
  advance(a, kSteps / 2);
  sph::reference::CpuEngineOptions three;
  three.threads = 3;  // more than the 2 cores of the build machine: uneven blocks per thread
  sph::reference::CpuEngine b(scene, initial, three);
  b.restore_state(saved);
  advance(b, kSteps / 2);
  omp_set_num_threads(threads);
  expect_bit_identical(a, b);
}

TEST_F(CpuRestart, RestoreRefusesAStateOfAnotherEngineOrScene) {
  const sph::Scene scene = restart_scene();
  sph::reference::CpuEngine engine(scene, sph::generate_particles(scene));
  sph::EngineState saved;
  engine.save_state(saved);
  sph::EngineState other = saved;
  other.engine = "gpu";
  other.precision = "float32";
  try {
    engine.restore_state(other);
    FAIL() << "a GPU state was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("saved by the gpu engine (float32)"), std::string::npos) << e.what();
  }
  sph::Scene bigger = scene;
  bigger.domain.bed_size_m[0] += 2 * scene.numerics.particle_spacing_m;
  sph::reference::CpuEngine big(bigger, sph::generate_particles(bigger));
  EXPECT_THROW(big.restore_state(saved), std::runtime_error);
  sph::EngineState cut = saved;
  cut.data.arrays.erase("x_built");
  try {
    engine.restore_state(cut);
    FAIL() << "a state without x_built was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("'x_built' is missing"), std::string::npos) << e.what();
  }
  sph::reference::CpuEngineOptions skin;
  skin.skin_ratio = 0.5;
  sph::reference::CpuEngine other_skin(scene, sph::generate_particles(scene), skin);
  EXPECT_THROW(other_skin.restore_state(saved), std::runtime_error);
}

// ---------------------------------------------------------------------------------------------
// Watchdog

using Watchdog = TempDir;

/// A bed without a body, small enough for a handful of steps.
sph::Scene watchdog_scene() { return sph::test::soil_box(0.08, 0.08, 0.05, 0.008); }

/// Index of the particle with generation id `id`.
std::size_t index_of(const sph::ParticleSet& p, std::int64_t id) {
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.id[i] == id) return i;
  return p.size();
}

/// A soil particle in the middle of the bed.
std::int64_t middle_soil_particle(const sph::ParticleSet& p, const sph::Scene& s) {
  std::int64_t best = -1;
  double best_d = 1e300;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] != static_cast<std::uint8_t>(sph::ParticleKind::soil)) continue;
    const double dx = p.x[i] - 0.5 * s.domain.bed_size_m[0], dy = p.y[i] - 0.5 * s.domain.bed_size_m[1],
                 dz = p.z[i] - 0.5 * s.domain.bed_size_m[2];
    const double d = dx * dx + dy * dy + dz * dz;
    if (d < best_d) best_d = d, best = p.id[i];
  }
  return best;
}

TEST_F(Watchdog, ABadInitialStateIsRefusedNamingTheParticle) {
  const sph::Scene scene = watchdog_scene();
  sph::ParticleSet p = sph::generate_particles(scene);
  const std::int64_t id = middle_soil_particle(p, scene);
  p.vz[index_of(p, id)] = std::numeric_limits<double>::quiet_NaN();
  try {
    sph::reference::CpuEngine engine(scene, p);
    FAIL() << "the NaN went unnoticed";
  } catch (const sph::SimulationUnstable& e) {
    EXPECT_EQ(e.report().step, 0);
    EXPECT_EQ(e.report().particle_id, id);
    EXPECT_EQ(e.report().problem, "its velocity is not finite");
    EXPECT_EQ(e.report().bad_particles, 1u);
  }
}

TEST_F(Watchdog, ANaNVelocityStopsTheNextStepNamingTheParticle) {
  // A NaN appearing mid-run (injected into a saved state, restored): the step that meets it is
  // the one that stops, and the particle it started from is the one named.
  const sph::Scene scene = watchdog_scene();
  const sph::ParticleSet p = sph::generate_particles(scene);
  const std::int64_t id = middle_soil_particle(p, scene);
  sph::reference::CpuEngine engine(scene, p);
  advance(engine, 3);
  sph::EngineState state;
  engine.save_state(state);
  std::vector<double> vz = state.data.array<double>("vz", p.size());
  std::vector<std::int64_t> ids = state.data.array<std::int64_t>("id", p.size());
  for (std::size_t i = 0; i < ids.size(); ++i)
    if (ids[i] == id) vz[i] = std::numeric_limits<double>::quiet_NaN();
  state.data.set_array("vz", vz);
  engine.restore_state(state);
  try {
    engine.step();
    FAIL() << "the NaN went unnoticed";
  } catch (const sph::SimulationUnstable& e) {
    const sph::InstabilityReport& r = e.report();
    EXPECT_EQ(r.step, 4);
    EXPECT_EQ(r.particle_id, id);
    EXPECT_EQ(r.problem, "its position is not finite");  // the drift spread the NaN to x
    EXPECT_GT(r.bad_particles, 1u) << "its neighbours' stresses and velocities are NaN too";
    const std::string m = e.what();
    EXPECT_NE(m.find("unstable at step 4 "), std::string::npos) << m;
    EXPECT_NE(m.find("soil particle " + std::to_string(id) + " (generation id)"), std::string::npos) << m;
    EXPECT_NE(m.find(" at ("), std::string::npos) << m;
  }
}

TEST_F(Watchdog, ANaNStressAndAnInfiniteDensityAreCaughtToo) {
  const sph::Scene scene = watchdog_scene();
  for (int which = 0; which < 2; ++which) {
    SCOPED_TRACE(which == 0 ? "stress" : "density");
    const sph::ParticleSet p = sph::generate_particles(scene);
    // A wall particle: it does not move, so only the stress and density tests can see it.
    sph::reference::CpuEngine engine(scene, p);
    sph::EngineState state;
    engine.save_state(state);
    std::vector<double> v = state.data.array<double>(which == 0 ? "sxy" : "density", p.size());
    const std::vector<std::uint8_t> kind = state.data.array<std::uint8_t>("kind", p.size());
    std::size_t wall = 0;
    while (kind[wall] != static_cast<std::uint8_t>(sph::ParticleKind::wall)) ++wall;
    v[wall] = which == 0 ? std::numeric_limits<double>::quiet_NaN() : std::numeric_limits<double>::infinity();
    state.data.set_array(which == 0 ? "sxy" : "density", v);
    engine.restore_state(state);
    EXPECT_THROW(engine.step(), sph::SimulationUnstable);
  }
}

TEST_F(Watchdog, ASpeedAboveTheRunawayBoundStops) {
  sph::Scene scene = watchdog_scene();
  scene.run.runaway_speed_m_s = 10.0;
  sph::ParticleSet p = sph::generate_particles(scene);
  const std::int64_t id = middle_soil_particle(p, scene);
  p.vx[index_of(p, id)] = 50.0;
  try {
    sph::reference::CpuEngine engine(scene, p);
    FAIL() << "50 m/s went unnoticed";
  } catch (const sph::SimulationUnstable& e) {
    EXPECT_EQ(e.report().particle_id, id);
    EXPECT_NE(std::string(e.what()).find("above the runaway bound 10 m/s"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("raise run.runaway_speed_m_s"), std::string::npos) << e.what();
  }
  // The bound resolves from the scene: 100 (c_s + the fastest body) when 0.
  sph::Scene impact = restart_scene();
  const double c = sph::p_wave_speed(sph::derived_material(impact), impact.material.density_kg_m3);
  EXPECT_DOUBLE_EQ(sph::resolved_runaway_speed(impact), 100.0 * (c + std::sqrt(0.09 + 0.04 + 16.0)));
}

TEST_F(Watchdog, ARunawayBodyStops) {
  sph::Scene scene = restart_scene();
  scene.run.runaway_speed_m_s = 3.0;  // the body starts at 4.0 m/s
  sph::reference::CpuEngine engine(scene, sph::generate_particles(scene));
  engine.release_bodies();
  try {
    engine.step();
    FAIL() << "the body's speed went unnoticed";
  } catch (const sph::SimulationUnstable& e) {
    EXPECT_EQ(e.report().body, 0);
    EXPECT_NE(std::string(e.what()).find("body 'pad'"), std::string::npos) << e.what();
  }
}

// ---------------------------------------------------------------------------------------------
// The run driver

/// Forwards to a CPU engine and requests a stop after `stop_after` steps, as a SIGINT would.
class StopAfter final : public sph::Engine {
 public:
  StopAfter(sph::Engine& inner, std::int64_t stop_after) : inner_(inner), stop_after_(stop_after) {}
  using sph::Engine::step;
  void step(double time_limit) override {
    inner_.step(time_limit);
    if (inner_.step_count() == stop_after_) sph::request_stop(2);
  }
  sph::StepDiagnostics diagnostics() override { return inner_.diagnostics(); }
  std::vector<sph::BodyDiagnostics> body_diagnostics() override { return inner_.body_diagnostics(); }
  void copy_particles(sph::ParticleSet& out) override { inner_.copy_particles(out); }
  void release_bodies() override { inner_.release_bodies(); }
  void hold_bodies() override { inner_.hold_bodies(); }
  void set_settling(bool on) override { inner_.set_settling(on); }
  void save_state(sph::EngineState& out) override { inner_.save_state(out); }
  void restore_state(const sph::EngineState& s) override { inner_.restore_state(s); }
  double time() const override { return inner_.time(); }
  std::int64_t step_count() const override { return inner_.step_count(); }
  std::size_t particle_count() const override { return inner_.particle_count(); }
  std::string name() const override { return inner_.name(); }
  std::string precision() const override { return inner_.precision(); }
  std::string device_description() const override { return inner_.device_description(); }

 private:
  sph::Engine& inner_;
  std::int64_t stop_after_;
};

std::string read_all(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// A short impact with settling first, so that a stop can fall before or after the release.
sph::Scene driver_scene() {
  sph::Scene s = restart_scene();
  s.initial_state.settling_duration_s = 2e-4;
  s.run.end_time_s = 1.2e-3;
  s.run.timeseries_every_steps = 3;
  s.run.snapshot_every_steps = 10;
  s.run.checkpoint_every_steps = 7;
  s.run.checkpoint_every_wall_seconds = 0;
  return s;
}

/// What each run-driver test starts from: a scene with its particle counts, its generated
/// particles and quiet options. run() runs it in `dir` on a new CPU engine, as `sph run` does:
/// from the start, or continued from the checkpoint `from` (`sph run --restart`), and with
/// `stop_after` stopped after that step as a SIGINT would.
struct DriverSetup {
  explicit DriverSetup(sph::Scene s)
      : scene(std::move(s)), counts(sph::count_particles(scene)), initial(sph::generate_particles(scene)) {
    options.quiet = true;
  }

  sph::RunResult run(sph::io::RunDirectory& dir, const sph::io::Checkpoint* from = nullptr,
                     std::optional<std::int64_t> stop_after = std::nullopt) const {
    sph::RunOptions o = options;
    o.resume_from = from;
    sph::reference::CpuEngine engine(scene, initial);
    if (!stop_after) return sph::run_simulation(scene, counts, engine, dir, o);
    StopAfter stopping(engine, *stop_after);
    return sph::run_simulation(scene, counts, stopping, dir, o);
  }

  const sph::Scene scene;
  const sph::ParticleCounts counts;
  const sph::ParticleSet initial;
  sph::RunOptions options;
};

using DriverRestart = TempDir;

TEST_F(DriverRestart, AnInterruptedRunContinuesToTheSameSeriesAndSummary) {
  const DriverSetup setup(driver_scene());
  const sph::Scene& scene = setup.scene;
  const fs::path straight_dir = base_ / "straight";
  {
    sph::io::RunDirectory dir = sph::io::RunDirectory::create(straight_dir.string());
    const sph::RunResult r = setup.run(dir);
    ASSERT_TRUE(r.completed) << r.message;
  }
  EXPECT_FALSE(fs::exists(straight_dir / "checkpoints")) << "a completed run keeps no checkpoint";
  const nlohmann::json expected = nlohmann::json::parse(read_all(straight_dir / "summary.json"));
  ASSERT_GT(expected["steps"]["total"].get<int>(), 30);

  // Stopped during settling (step 4, released at about step 9), then again after the release.
  for (const std::int64_t stop : {std::int64_t{4}, std::int64_t{23}}) {
    SCOPED_TRACE("stopped after step " + std::to_string(stop));
    sph::clear_stop_request();
    const fs::path run = base_ / ("stopped-" + std::to_string(stop));
    {
      sph::io::RunDirectory dir = sph::io::RunDirectory::create(run.string());
      const sph::RunResult r = setup.run(dir, nullptr, stop);
      ASSERT_EQ(r.status, sph::RunStatus::interrupted) << r.message;
      EXPECT_NE(r.message.find("interrupted by SIGINT after step " + std::to_string(stop)), std::string::npos)
          << r.message;
      EXPECT_NE(r.message.find("sph run --restart"), std::string::npos) << r.message;
    }
    EXPECT_TRUE(fs::exists(run / "INTERRUPTED"));
    EXPECT_FALSE(fs::exists(run / "RUNNING"));
    EXPECT_FALSE(fs::exists(run / "summary.json"));
    EXPECT_TRUE(fs::exists(run / "timeseries.csv")) << "an interrupted run keeps its files' names";
    const std::vector<std::string> checkpoints = sph::io::list_checkpoints(run.string());
    ASSERT_FALSE(checkpoints.empty());
    EXPECT_LE(checkpoints.size(), static_cast<std::size_t>(scene.run.checkpoints_kept));
    EXPECT_EQ(fs::path(checkpoints.back()).filename().string(),
              fs::path(sph::io::checkpoint_name(stop)).filename().string());
    // Rows written after the checkpoint by a run killed later, and a line cut short: dropped.
    {
      const std::string text = read_all(run / "timeseries.csv");
      const std::size_t last = text.rfind('\n', text.size() - 2) + 1;
      std::string row = text.substr(last, text.size() - 1 - last);
      std::vector<std::string> fields;
      std::stringstream split(row);
      for (std::string f; std::getline(split, f, ',');) fields.push_back(f);
      fields[2] = std::to_string(stop + 3);  // the step column
      row.clear();
      for (const std::string& f : fields) row += (row.empty() ? "" : ",") + f;
      std::ofstream csv(run / "timeseries.csv", std::ios::app);
      csv << row << "\n" << "0.5,0.5,";
    }
    sph::clear_stop_request();
    sph::io::RunDirectory dir = sph::io::RunDirectory::open_unfinished(run.string());
    const sph::io::Checkpoint c = sph::io::read_checkpoint(checkpoints.back());
    EXPECT_EQ(c.scene_yaml, sph::resolved_scene_yaml(scene));
    dir.resume();
    EXPECT_TRUE(fs::exists(run / "RUNNING"));
    EXPECT_FALSE(fs::exists(run / "INTERRUPTED"));
    const sph::RunResult r = setup.run(dir, &c);
    ASSERT_TRUE(r.completed) << r.message;
    EXPECT_EQ(read_all(run / "timeseries.csv"), read_all(straight_dir / "timeseries.csv"))
        << "the continued time series, row for row and bit for bit";
    EXPECT_EQ(read_all(run / "snapshots.xdmf"), read_all(straight_dir / "snapshots.xdmf"));
    const nlohmann::json got = nlohmann::json::parse(read_all(run / "summary.json"));
    EXPECT_EQ(got["bodies"], expected["bodies"]);
    EXPECT_EQ(got["energy"], expected["energy"]);
    EXPECT_EQ(got["steps"], expected["steps"]);
    EXPECT_EQ(got["time"], expected["time"]);
    EXPECT_EQ(got["scene"], expected["scene"]);
    EXPECT_EQ(got["restarts"]["from_steps"], nlohmann::json::array({stop}));
    EXPECT_FALSE(fs::exists(run / "checkpoints"));
  }
}

TEST_F(DriverRestart, AContinuationThatDoesNotMatchItsFilesLeavesTheRunResumable) {
  const DriverSetup setup(driver_scene());
  const fs::path run = base_ / "run";
  {
    sph::io::RunDirectory dir = sph::io::RunDirectory::create(run.string());
    ASSERT_EQ(setup.run(dir, nullptr, 14).status, sph::RunStatus::interrupted);
  }
  sph::clear_stop_request();
  const std::string csv = read_all(run / "timeseries.csv");
  {
    std::ofstream cut(run / "timeseries.csv", std::ios::binary);  // a row lost
    cut << csv.substr(0, csv.rfind('\n', csv.size() - 2) + 1);
  }
  const std::string cut_csv = read_all(run / "timeseries.csv");
  const sph::io::Checkpoint c = sph::io::read_checkpoint(sph::io::list_checkpoints(run.string()).back());
  const std::string interrupted = read_all(run / "INTERRUPTED"), h5 = read_all(run / "timeseries.h5"),
                    xdmf = read_all(run / "snapshots.xdmf");
  {
    // As sph run --restart passes it: opened, not resumed. The check fails before any write.
    sph::io::RunDirectory dir = sph::io::RunDirectory::open_unfinished(run.string());
    const sph::RunResult r = setup.run(dir, &c);
    EXPECT_EQ(r.status, sph::RunStatus::refused);
    EXPECT_NE(r.message.find("the checkpoint expects"), std::string::npos) << r.message;
    EXPECT_TRUE(dir.untouched());
  }
  EXPECT_FALSE(fs::exists(run / "RUNNING"));
  EXPECT_FALSE(fs::exists(run / "FAILED"));
  EXPECT_EQ(read_all(run / "INTERRUPTED"), interrupted) << "the files are left as they were";
  EXPECT_EQ(read_all(run / "timeseries.csv"), cut_csv);
  EXPECT_EQ(read_all(run / "timeseries.h5"), h5);
  EXPECT_EQ(read_all(run / "snapshots.xdmf"), xdmf);
  {
    // A caller that resumed the directory first gets it back INTERRUPTED.
    sph::io::RunDirectory dir = sph::io::RunDirectory::open_unfinished(run.string());
    dir.resume();
    EXPECT_EQ(setup.run(dir, &c).status, sph::RunStatus::refused);
    EXPECT_TRUE(dir.interrupted());
  }
  EXPECT_TRUE(fs::exists(run / "INTERRUPTED"));
  EXPECT_EQ(read_all(run / "timeseries.csv"), cut_csv);
  {
    std::ofstream fixed(run / "timeseries.csv", std::ios::binary);
    fixed << csv;
  }
  sph::io::RunDirectory dir = sph::io::RunDirectory::open_unfinished(run.string());
  EXPECT_TRUE(setup.run(dir, &c).completed);
}

TEST_F(DriverRestart, AWatchdogStopMarksTheRunFailedAndNamesTheLastGoodCheckpoint) {
  sph::Scene scene = driver_scene();
  scene.initial_state.settling_duration_s = 0;
  scene.run.runaway_speed_m_s = 4.1;  // the pad starts at 4.0 m/s and pushes soil faster than that
  const DriverSetup setup(std::move(scene));
  sph::io::RunDirectory dir = sph::io::RunDirectory::create((base_ / "run").string());
  const sph::RunResult r = setup.run(dir);
  ASSERT_EQ(r.status, sph::RunStatus::unstable) << r.message;
  EXPECT_NE(r.message.find("unstable at step "), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("particle "), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("Last good state: the checkpoint checkpoints/checkpoint_"), std::string::npos) << r.message;
  EXPECT_TRUE(fs::exists(base_ / "run" / "FAILED"));
  EXPECT_FALSE(fs::exists(base_ / "run" / "summary.json"));
  EXPECT_FALSE(sph::io::list_checkpoints((base_ / "run").string()).empty()) << "the last good state is kept";
  EXPECT_NE(read_all(base_ / "run" / "FAILED").find("unstable at step"), std::string::npos);
}

}  // namespace
