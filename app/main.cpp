// sph: the command-line program.
//   sph run [SCENE] [-o DIR] [--engine cpu|gpu|auto] [--precision float32|float64] [--threads N]
//           [--quiet]
//   sph run --restart DIR [SCENE] [--engine ...] [--precision ...] [--threads N] [--quiet]
//   sph validate SCENE [--engine cpu|gpu|auto|none] [--precision float32|float64]
//   sph --version
//
// --precision picks the GPU engine's real type (float32 by default; float64 for checks, the
// GpuEngineT<double> instantiation); the CPU engine is float64 only, so --precision float32 with
// it is bad input, and a restart continues in the checkpoint's precision.
//
// Exit status: 0 success; 1 the run failed (FAILED; resumable from its last checkpoint with
// --restart) or the program ran out of memory; 2 bad input (arguments, scene, output directory, a
// refused restart, --precision float32 on the CPU engine), nothing run or changed; 3 --engine gpu
// without a usable GPU; 4 interrupted by SIGINT or SIGTERM after writing a checkpoint
// (INTERRUPTED: continue with --restart); 5 the watchdog stopped an unstable run (FAILED, the
// last checkpoint is the last good state).
#include <cstdio>
#include <cstring>
#include <new>
#include <string>

#include <CLI/CLI.hpp>

#include "commands.hpp"
#include "sph/io/summary_writer.hpp"
#include "sph/run/command_line.hpp"

namespace {

using sph::app::RunArguments;
constexpr int kExitBadInput = sph::exit_status::bad_input;

/// `sph simulate x.yaml`: CLI11 would only say that a subcommand is required.
bool is_unknown_subcommand(int argc, char** argv, std::string& word) {
  if (argc < 2 || argv[1][0] == '-') return false;
  word = argv[1];
  return word != "run" && word != "validate";
}

int parse_and_dispatch(int argc, char** argv) {
  std::string unknown;
  if (is_unknown_subcommand(argc, argv, unknown)) {
    std::fprintf(stderr, "sph: unknown command '%s'; allowed: run, validate (sph --help)\n", unknown.c_str());
    return kExitBadInput;
  }
  CLI::App app{"Footpad-on-regolith SPH: elastoplastic (Drucker-Prager) soil and rigid bodies"};
  app.require_subcommand(0, 1);
  bool version = false;
  app.add_flag("--version", version, "Print the version and the commit it was built from");

  RunArguments a;
  std::string restart;
  CLI::App* run = app.add_subcommand("run", "Run a scene (default: the built-in footpad case sized for this machine)");
  run->add_option("scene", a.scene_path, "Scene file (YAML); see data/scenes/README.md");
  run->add_option("-o,--output", a.output, "New output directory (default: runs/<scene>-<time>, or -2, -3, ... "
                                           "after it if that exists)");
  run->add_option("--engine", a.engine, "Engine: auto (GPU if usable, else CPU), cpu, gpu")
      ->check(CLI::IsMember({"auto", "cpu", "gpu"}));
  run->add_option("--precision", a.precision,
                  "Real type: float32 (the GPU engine's default) or float64 (GPU check runs); the CPU engine is "
                  "float64 only (float32 is refused); with --restart it must be the checkpoint's")
      ->check(CLI::IsMember({"float32", "float64"}));
  run->add_option("--threads", a.threads, "CPU threads (default: all)")->check(CLI::Range(0, 4096));
  run->add_flag("-q,--quiet", a.quiet, "No progress line");
  run->add_option("--restart", restart,
                  "Continue the unfinished run in DIR from its last checkpoint (interrupted, killed, or failed, "
                  "e.g. on a full disk); SCENE, if given, must be the run's scene; no -o");
  run->footer("Exit status: 0 done; 1 failed (resumable from its last checkpoint with --restart); 2 bad input "
              "(including --precision float32 on the CPU engine) or refused restart, nothing changed; 3 no usable GPU "
              "for --engine gpu; 4 interrupted by SIGINT/SIGTERM after a checkpoint (resume with --restart DIR); 5 "
              "stopped by the watchdog (the simulation became unstable).");

  std::string validate_path, validate_engine = "auto", validate_precision;
  CLI::App* validate = app.add_subcommand("validate", "Check a scene file as sph run would, without running it");
  validate->add_option("scene", validate_path, "Scene file (YAML)")->required();
  validate->add_option("--engine", validate_engine,
                       "Engine whose memory the scene must fit, as sph run would choose it: auto, cpu, gpu; none: "
                       "no memory check (a scene for another machine)")
      ->check(CLI::IsMember({"auto", "cpu", "gpu", "none"}));
  validate->add_option("--precision", validate_precision, "The GPU engine's real type: float32, float64")
      ->check(CLI::IsMember({"float32", "float64"}));

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // app.exit prints the help or the error; a bad argument (e.g. a value outside a check, CLI11's
    // status 105) is bad input, so it gets the documented status 2 rather than CLI11's own codes.
    return app.exit(e) == 0 ? 0 : kExitBadInput;
  }
  if (version) {
    const nlohmann::json b = sph::io::build_info();
    std::printf("sph %s (commit %s, %s build, %s)\n", b["version"].get<std::string>().c_str(),
                b["git_commit"].get<std::string>().c_str(), b["build_type"].get<std::string>().c_str(),
                b["compiler"].get<std::string>().c_str());
    return 0;
  }
  if (!*run && !*validate) {
    std::fprintf(stderr, "sph: a command is required: run or validate (sph --help)\n");
    return kExitBadInput;
  }
  if (*run && run->count("-o") > 0 && a.output.empty()) {
    std::fprintf(stderr, "sph: -o: an empty path; give a directory, or leave -o out for runs/<scene>-<time>\n");
    return kExitBadInput;
  }
  if (*run && run->count("--restart") > 0 && restart.empty()) {
    std::fprintf(stderr, "sph: --restart: an empty path; give the run directory to continue\n");
    return kExitBadInput;
  }
  if (*run && !restart.empty()) return sph::app::command_restart(restart, a, run->count("--engine") > 0 ? a.engine : "");
  if (*run) return sph::app::command_run(a);
  return sph::app::command_validate(validate_path, validate_engine, validate_precision);
}

}  // namespace

int main(int argc, char** argv) {
  sph::ignore_pipe_and_file_size_signals();
  // Allocation failures anywhere outside a run (a run marks itself FAILED first) end here with a
  // message instead of std::terminate.
  try {
    return parse_and_dispatch(argc, argv);
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "sph: out of memory (an allocation failed); nothing more was done\n");
    return sph::exit_status::failed;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "sph: %s\n", e.what());
    return sph::exit_status::failed;
  }
}
