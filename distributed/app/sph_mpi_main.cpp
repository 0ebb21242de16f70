// sph-mpi: `sph run` on several MPI ranks (distributed/README.md).
//   mpirun -np N sph-mpi run SCENE [-o DIR] [--engine cpu|gpu] [--precision float32|float64]
//                        [--threads T] [-q] [--rebalance-threshold X] [--rebalance-every-builds K]
//   mpirun -np N sph-mpi run --restart DIR [SCENE] [--precision P] [--threads T] [-q]
//                        (N: the ranks that wrote it)
//
// Every rank reads the scene and generates the particles, keeps its slab and runs the CPU
// engine on it, or the GPU engine on one of the host's GPUs (local rank mod GPUs: ranks may
// share one), in float32 unless --precision float64 is given (the CPU engine is float64 only,
// and a restart continues in its checkpoint's precision, as with `sph run`). Rank 0 writes the
// run directory (markers, scene.resolved.yaml, time series, summary.json, the snapshot index),
// every rank its snapshot pieces. Exit status as `sph run` (docs/OUTPUTS.md), the same on every
// rank: 0 done; 1 failed; 2 bad input or a refused restart (nothing run); 4 interrupted after a
// checkpoint (resumable); 5 stopped by the watchdog. Bad input is reported once (by rank 0,
// naming the rank whose input it was if another) and every rank exits without waiting for
// another.

#include <cstdio>
#include <memory>
#include <string>
#include <thread>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "sph/distributed/gpu_rank_memory.hpp"
#include "sph/distributed/mpi_domain.hpp"
#include "sph/distributed/mpi_run_group.hpp"
#include "sph/distributed/mpi_session.hpp"
#include "sph/io/checkpoint_writer.hpp"
#include "sph/io/run_directory.hpp"
#include "sph/particles/generate.hpp"
#include "sph/reference/cpu_engine.hpp"
#include "sph/run/run_driver.hpp"
#include "sph/run/watchdog.hpp"
#include "sph/run/command_line.hpp"
#include "sph/run/restart_checks.hpp"
#include "sph/scene/scene_loader.hpp"
#include "sph/solver/gpu_engine.hpp"

namespace {

using sph::available_memory_bytes;
using sph::default_output_directory;
constexpr int kExitFailed = sph::exit_status::failed, kExitBadInput = sph::exit_status::bad_input,
              kExitInterrupted = sph::exit_status::interrupted, kExitUnstable = sph::exit_status::unstable;

/// Every rank's (status, message) → the same status on every rank (the worst), and rank 0
/// prints the message of the lowest rank that has one. Returns the status.
int agree(sph::distributed::MpiRunGroup& group, int status, const std::string& message) {
  int worst = status;
  MPI_Allreduce(MPI_IN_PLACE, &worst, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  if (worst != 0) {
    const std::string text = group.first_error(status != 0 ? message : "");
    if (group.rank() == 0 && !text.empty()) std::fprintf(stderr, "%s\n", text.c_str());
  }
  return worst;
}

struct Arguments {
  std::string scene_path, output, restart;
  std::string engine;  ///< cpu or gpu; empty: cpu for a new run, the checkpoint's for --restart
  std::string precision;  ///< float32 or float64 (CLI11 checks); empty: the engine's (the checkpoint's)
  int threads = 0;
  bool quiet = false;
  sph::distributed::DecompositionOptions decomposition;
};

/// Memory of this host for the run: every rank generates the whole bed once (about 2
/// ParticleSets of 170 bytes a particle while it takes its slab), then holds its slab and halo
/// in the engine. Throws SceneError over budget.
void check_host_memory(const sph::Scene& scene, const sph::distributed::MpiSession& mpi, bool gpu,
                       sph::solver::GpuPrecision precision) {
  if (gpu)
    if (const std::string unsupported = sph::solver::gpu_unsupported(scene); !unsupported.empty())
      throw std::runtime_error(scene.source_path + ": " + unsupported);
  // A GPU rank holds its slab on the device, and a host copy of it at each sort.
  const double engine_share =
      (gpu ? sph::solver::gpu_bytes_per_particle(precision)
           : sph::reference::CpuEngine::bytes_per_particle(scene.numerics.smoothing_length_ratio)) /
      mpi.size() * 1.5;
  const double per_particle = (2 * 170.0 + engine_share) * mpi.local_size();
  const double memory = available_memory_bytes();
  sph::check_memory(scene, per_particle, memory > 0 ? 0.9 * memory : 1e18,
                    gpu ? "gpu ranks (host memory, per host, all its ranks)" : "cpu-reference (per host, all its ranks)");
}

/// CUDA devices this process can use (0 without a GPU or a GPU build).
int usable_gpus() {
  int count = 0;
  while (count < 64 && sph::solver::gpu_usable(nullptr, count)) ++count;
  return count;
}

/// GPU memory of this rank's device for the ranks that share it (rank r takes GPU local_rank
/// mod GPUs). Throws SceneError over budget; nothing to check without a GPU.
void check_gpu_memory(const sph::Scene& scene, const sph::distributed::MpiSession& mpi,
                      sph::solver::GpuPrecision precision) {
  const int gpus = usable_gpus();
  if (gpus == 0) return;  // every_rank_has_a_gpu names the rank
  const int device = mpi.local_rank() % gpus;
  int sharing = 0;
  for (int r = 0; r < mpi.local_size(); ++r) sharing += r % gpus == device ? 1 : 0;
  sph::distributed::check_gpu_rank_memory(scene, mpi.size(), sharing, sph::solver::gpu_free_memory_bytes(device),
                                          precision, device);
}

/// Every rank needs a GPU for --engine gpu: a rank without one is named (collective).
bool every_rank_has_a_gpu(const sph::distributed::MpiSession& mpi, sph::distributed::MpiRunGroup& group) {
  std::string why;
  const bool usable = sph::solver::gpu_usable(&why, mpi.local_rank() % std::max(usable_gpus(), 1));
  return agree(group, usable ? 0 : kExitBadInput,
               "sph-mpi: --engine gpu: rank " + std::to_string(mpi.rank()) + " has no usable GPU: " + why) == 0;
}

/// Builds the engine, runs (or continues) the simulation, reports; the exit status (every rank).
int execute(sph::distributed::MpiSession& mpi, sph::distributed::MpiRunGroup& group, const Arguments& a,
            const sph::Scene& scene, const std::string& dir_path, sph::io::RunDirectory* directory,
            const sph::io::Checkpoint* resume) {
  const bool root = mpi.rank() == 0;
  const int threads = a.threads > 0 ? a.threads
                                    : std::max(1, static_cast<int>(std::thread::hardware_concurrency()) / mpi.local_size());
  const int axis = sph::distributed::longest_horizontal_axis(scene);
  const bool gpu = a.engine == "gpu";
  const int gpus = gpu ? usable_gpus() : 0;
  const std::string slabs = std::string(", slabs along ") + (axis == 0 ? "x" : "y") + " by particle count (sph-mpi)";
  const std::string note =
      gpu ? "the GPU engine (" + std::string(a.precision == "float64" ? "float64" : "float32") + ") on " +
                std::to_string(mpi.size()) + " MPI ranks over " + std::to_string(gpus) +
                " GPU(s) per host (" + sph::solver::gpu_description(mpi.local_rank() % std::max(gpus, 1)) +
                "; rank r takes GPU local_rank mod GPUs)" + slabs
          : "the CPU engine on " + std::to_string(mpi.size()) + " MPI ranks x " + std::to_string(threads) +
                " OpenMP threads" + slabs;
  const sph::ParticleCounts counts = sph::count_particles(scene);
  if (root)
    std::fprintf(stderr, "sph-mpi: scene '%s' (%s), %zu particles (%zu soil, %zu wall, %zu body)\nsph-mpi: %s\n"
                 "sph-mpi: %s: %s\n",
                 scene.name.c_str(), scene.source_path.c_str(), counts.total(), counts.soil, counts.wall, counts.body,
                 note.c_str(), resume ? "continuing" : "output", dir_path.c_str());
  sph::install_stop_signal_handlers("\nsph-mpi: stop requested: the ranks finish the step and write a checkpoint\n");

  std::unique_ptr<sph::distributed::MpiDomain> domain;
  std::unique_ptr<sph::Engine> engine;
  try {
    const sph::ParticleSet all = sph::generate_particles(scene);
    if (gpu) {
      sph::solver::GpuEngineOptions options;
      options.device = mpi.local_rank() % std::max(gpus, 1);
      options.precision = sph::solver::gpu_precision_from_option(a.precision);
      sph::distributed::DistributedGpuEngine d =
          sph::distributed::make_distributed_gpu_engine(scene, all, MPI_COMM_WORLD, options, a.decomposition);
      domain = std::move(d.domain);
      engine = std::move(d.engine);
    } else {
      sph::reference::CpuEngineOptions options;
      options.threads = threads;
      sph::distributed::DistributedCpuEngine d =
          sph::distributed::make_distributed_cpu_engine(scene, all, MPI_COMM_WORLD, options, a.decomposition);
      domain = std::move(d.domain);
      engine = std::move(d.engine);
    }
  } catch (const sph::SimulationUnstable& e) {  // the initial state: every rank throws it
    if (root) {
      // A restart not yet begun leaves its directory as it was.
      if (!directory->untouched()) directory->finish_failure(e.what(), "watchdog");
      std::fprintf(stderr, "sph-mpi: run FAILED: %s\n", e.what());
    }
    return kExitUnstable;
  } catch (const std::exception& e) {
    if (root && !directory->untouched()) {
      try {
        directory->finish_failure(e.what());
      } catch (const std::exception&) {
      }
    }
    group.abort(std::string("setting up the engine: ") + e.what());
  }

  sph::RunOptions run_options;
  run_options.output_directory = dir_path;
  run_options.quiet = a.quiet;
  run_options.engine_choice_note = resume ? "restart: " + note : note;
  run_options.group = &group;
  run_options.resume_from = resume;
  run_options.summary_extras = [&]() -> nlohmann::json {
    const sph::distributed::MpiDomain& dom = *domain;
    const sph::distributed::DecompositionStats& st = dom.stats();
    const std::vector<std::int64_t> ghosts = group.gather(st.ghosts);
    const std::vector<std::int64_t> max_ghosts = group.gather(st.max_ghosts);
    const std::vector<std::int64_t> migrated = group.gather(st.migrated_out);
    std::int64_t migrated_total = 0;
    for (std::int64_t m : migrated) migrated_total += m;
    return {{"ranks", mpi.size()},
            {"engine_per_rank", gpu ? "gpu" : "cpu-reference"},
            {"gpus_per_host", gpus},
            {"threads_per_rank", gpu ? 1 : threads},
            {"decomposition", "slabs by particle count"},
            {"axis", dom.slabs().axis == 0 ? "x" : "y"},
            {"cuts_m", dom.slabs().cuts},
            {"owned_particles_per_rank", dom.owned_counts()},
            {"ghosts_per_rank", ghosts},
            {"max_ghosts_per_rank", max_ghosts},
            {"imbalance", dom.imbalance()},
            {"imbalance_definition", "max over ranks of owned particles / mean - 1, at the last neighbour-list build"},
            {"neighbour_list_builds", st.builds},
            {"rebalances", st.rebalances},
            {"rebalance_threshold", a.decomposition.rebalance_threshold},
            {"rebalance_every_builds", a.decomposition.rebalance_every_builds},
            {"migrated_particles", migrated_total},
            {"halo_refreshes", st.halo_refreshes}};
  };
  const sph::RunResult r = sph::run_simulation(scene, counts, *engine, directory, run_options);
  if (r.status == sph::RunStatus::interrupted) {
    if (root) std::fprintf(stderr, "sph-mpi: %s\nsph-mpi: the run in %s is INTERRUPTED and resumable\n",
                           r.message.c_str(), dir_path.c_str());
    return kExitInterrupted;
  }
  // A continuation that could not set up leaves the directory as it was (every rank agrees on it).
  if (r.status == sph::RunStatus::refused) {
    if (root) std::fprintf(stderr, "sph-mpi: cannot restart '%s': %s\nsph-mpi: %s is left as it was\n",
                           dir_path.c_str(), r.message.c_str(), dir_path.c_str());
    return kExitBadInput;
  }
  if (!r.completed) {
    if (root)
      std::fprintf(stderr, "sph-mpi: run FAILED: %s\nsph-mpi: partial outputs in %s are marked incomplete (see FAILED)\n",
                   r.message.c_str(), dir_path.c_str());
    return r.status == sph::RunStatus::unstable ? kExitUnstable : kExitFailed;
  }
  if (root)
    sph::print_run_result("sph-mpi", scene.name, " on " + std::to_string(mpi.size()) + " ranks", r.summary, dir_path);
  return 0;
}

/// sph-mpi run --restart DIR [SCENE]: the unfinished decomposed run in DIR continues from its
/// newest readable checkpoint, with as many ranks as wrote it.
int restart(sph::distributed::MpiSession& mpi, sph::distributed::MpiRunGroup& group, Arguments a) {
  const bool root = mpi.rank() == 0;
  const std::string dir = a.restart;
  if (!a.output.empty()) {
    if (root) std::fprintf(stderr, "sph-mpi: --restart continues the run in its own directory; -o is not allowed with it\n");
    return kExitBadInput;
  }
  int status = 0;
  std::string message;
  std::unique_ptr<sph::io::RunDirectory> directory;
  if (root) {
    try {
      directory = std::make_unique<sph::io::RunDirectory>(sph::io::RunDirectory::open_unfinished(dir));
    } catch (const std::exception& e) {
      status = kExitBadInput;
      message = std::string("sph-mpi: ") + e.what();
    }
  }
  if (agree(group, status, message) != 0) return kExitBadInput;
  // Rank 0 picks the newest checkpoint that reads back; every rank then reads that one.
  sph::io::Checkpoint checkpoint;
  std::string chosen;
  if (root) {
    try {
      checkpoint = sph::newest_readable_checkpoint("sph-mpi", dir);
      chosen = checkpoint.path;
    } catch (const std::exception& e) {
      status = kExitBadInput;
      message = e.what();
    }
  }
  if (agree(group, status, message) != 0) return kExitBadInput;
  chosen = sph::distributed::broadcast_text(MPI_COMM_WORLD, chosen, 0);
  const std::string scene_file = a.scene_path.empty() ? dir + "/scene.resolved.yaml" : a.scene_path;
  sph::Scene scene;
  try {
    if (!root) checkpoint = sph::io::read_checkpoint(chosen);
    scene = sph::load_scene(scene_file);
    sph::check_restart_scene("sph-mpi", dir, scene_file, scene, checkpoint);
    sph::check_restart_ranks("sph-mpi", dir, checkpoint, mpi.size());
    const sph::RestartEngine engine = sph::restart_engine("sph-mpi", dir, checkpoint, a.engine, a.precision);
    a.engine = engine.gpu ? "gpu" : "cpu";
    a.precision = engine.precision;
    check_host_memory(scene, mpi, a.engine == "gpu", sph::solver::gpu_precision_from_option(a.precision));
    if (a.engine == "gpu") check_gpu_memory(scene, mpi, sph::solver::gpu_precision_from_option(a.precision));
  } catch (const std::exception& e) {
    status = kExitBadInput;
    message = e.what();
  }
  if (agree(group, status, message) != 0) return kExitBadInput;
  if (a.engine == "gpu" && !every_rank_has_a_gpu(mpi, group)) return kExitBadInput;
  if (root)
    std::fprintf(stderr, "sph-mpi: continuing '%s' from %s (step %lld, run time %.9g s) on %d ranks\n", dir.c_str(),
                 chosen.c_str(), static_cast<long long>(checkpoint.engine.step), checkpoint.engine.time_s, mpi.size());
  return execute(mpi, group, a, scene, dir, directory.get(), &checkpoint);
}

/// Symmetry planes (domain.symmetry) are the engines' own subdomain of one process; the slabs
/// of sph-mpi do not mirror: refused before anything is written.
void refuse_symmetry(const sph::Scene& scene, const std::string& file) {
  if (scene.domain.symmetry == sph::DomainSymmetry::none) return;
  throw std::runtime_error(file + ": domain.symmetry: " + sph::to_string(scene.domain.symmetry) +
                           ": the mirror planes run in one process; allowed with sph-mpi: none (run this scene "
                           "with sph run)");
}

int run(sph::distributed::MpiSession& mpi, const Arguments& a) {
  sph::distributed::MpiRunGroup group(MPI_COMM_WORLD);
  const bool root = mpi.rank() == 0;
  // Requests the engine cannot honour: the same answer on every rank.
  if (!a.engine.empty() && a.engine != "cpu" && a.engine != "gpu") {
    if (root) std::fprintf(stderr, "sph-mpi: --engine %s: allowed: cpu, gpu\n", a.engine.c_str());
    return kExitBadInput;
  }
  // The CPU engine (a new run's default) computes in float64 only; a restart's engine and
  // precision come from its checkpoint and are checked against it there.
  if (a.restart.empty() && a.engine != "gpu" && a.precision == "float32") {
    if (root)
      std::fprintf(stderr, "%s\n",
                   sph::cpu_float32_refusal("sph-mpi", std::string(a.engine.empty() ? "the default engine (cpu)"
                                                                                    : "--engine cpu") +
                                                           " is the CPU reference engine")
                       .c_str());
    return kExitBadInput;
  }
  if (a.engine == "gpu" && !every_rank_has_a_gpu(mpi, group)) return kExitBadInput;
  if (!a.restart.empty()) return restart(mpi, group, a);
  if (a.scene_path.empty()) {
    if (root) std::fprintf(stderr, "sph-mpi: a scene file is required (sph run has the built-in default)\n");
    return kExitBadInput;
  }
  // The scene, on every rank (each reads the file: a rank that cannot is named).
  sph::Scene scene;
  int status = 0;
  std::string message;
  try {
    scene = sph::load_scene(a.scene_path);
    refuse_symmetry(scene, a.scene_path);
    check_host_memory(scene, mpi, a.engine == "gpu", sph::solver::gpu_precision_from_option(a.precision));
    if (a.engine == "gpu") check_gpu_memory(scene, mpi, sph::solver::gpu_precision_from_option(a.precision));
  } catch (const sph::SceneError& e) {
    status = kExitBadInput;
    message = e.what();
  } catch (const std::exception& e) {
    status = kExitBadInput;
    message = std::string("sph-mpi: ") + e.what();
  }
  if (agree(group, status, message) != 0) return kExitBadInput;
  std::unique_ptr<sph::io::RunDirectory> directory;
  status = 0;
  message.clear();
  if (root) {
    try {
      // The default name has the time in it and a -2, -3, ... where it exists: rank 0's.
      directory = std::make_unique<sph::io::RunDirectory>(
          a.output.empty() ? sph::io::RunDirectory::create_unique(default_output_directory(scene.name))
                           : sph::io::RunDirectory::create(a.output));
    } catch (const std::exception& e) {
      status = kExitBadInput;
      message = std::string("sph-mpi: ") + e.what();
    }
  }
  if (agree(group, status, message) != 0) return kExitBadInput;
  // Every rank must name the same directory.
  const std::string dir_path = sph::distributed::broadcast_text(MPI_COMM_WORLD, root ? directory->path() : "", 0);
  return execute(mpi, group, a, scene, dir_path, directory.get(), nullptr);
}

}  // namespace

int main(int argc, char** argv) {
  sph::ignore_pipe_and_file_size_signals();
  sph::distributed::MpiSession mpi(&argc, &argv);
  CLI::App app{"Footpad-on-regolith SPH on several MPI ranks (the CPU or GPU engine, slab decomposition)"};
  app.require_subcommand(1);
  Arguments a;
  CLI::App* run_command = app.add_subcommand("run", "Run a scene decomposed over the MPI ranks (mpirun -np N sph-mpi run ...)");
  run_command->add_option("scene", a.scene_path, "Scene file (YAML); see data/scenes/README.md");
  run_command->add_option("-o,--output", a.output, "New output directory (default: runs/<scene>-<time>)");
  run_command->add_option("--engine", a.engine,
                          "Engine of every rank: cpu (default) or gpu (float32 unless --precision float64; rank r takes "
                          "the host's GPU local_rank mod GPUs, so ranks may share one)");
  run_command->add_option("--precision", a.precision,
                          "Real type: float32 (the GPU engine's default) or float64 (the CPU engine's only one); a "
                          "restart continues in its checkpoint's")
      ->check(CLI::IsMember({"float32", "float64"}));
  run_command->add_option("--threads", a.threads, "OpenMP threads per rank (default: the host's cores / its ranks)")
      ->check(CLI::Range(0, 4096));
  run_command->add_flag("-q,--quiet", a.quiet, "No progress line");
  run_command->add_option("--restart", a.restart,
                          "Continue the unfinished decomposed run in DIR from its last checkpoint, with as many ranks "
                          "as wrote it; SCENE, if given, must be the run's scene; no -o");
  run_command->add_option("--rebalance-threshold", a.decomposition.rebalance_threshold,
                          "Recut the slabs at a neighbour-list build when max/mean owned particles - 1 exceeds this "
                          "(default 0.05)")
      ->check(CLI::Range(0.0, 1e6));
  run_command->add_option("--rebalance-every-builds", a.decomposition.rebalance_every_builds,
                          "Also recut every this many builds (default 0: only by the threshold)")
      ->check(CLI::Range(0, 1000000000));
  run_command->footer("Exit status (every rank): 0 done; 1 failed; 2 bad input or refused restart, nothing run; 4 "
                      "interrupted by SIGINT/SIGTERM after a checkpoint (resume with --restart DIR); 5 stopped by the "
                      "watchdog.");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // Every rank parses the same arguments; rank 0 speaks. --help is 0; every bad argument is
    // bad input (2), not CLI11's own code, as with `sph`.
    const int code = mpi.rank() == 0 ? app.exit(e) : e.get_exit_code();
    return code == 0 ? 0 : kExitBadInput;
  }
  try {
    return run(mpi, a);
  } catch (const std::exception& e) {
    sph::distributed::MpiSession::abort(e.what(), kExitFailed);
  }
}
