#pragma once
// The subcommands of `sph` (main.cpp parses the command line and calls these). Each returns the
// program's exit status (sph/run/command_line.hpp exit_status, docs/OUTPUTS.md).
#include <string>

namespace sph::app {

struct RunArguments {
  std::string scene_path;  ///< "" = the built-in default scene
  std::string output;      ///< "" = runs/<scene>-<time>[-N]
  std::string engine = "auto";
  std::string precision;   ///< "" = the engine's default
  int threads = 0;         ///< CPU threads, 0 = all
  bool quiet = false;
};

/// sph run [SCENE] [-o DIR] ...
int command_run(const RunArguments& a);
/// sph run --restart DIR [SCENE] ...; `engine_given`: the --engine given, "" if none.
int command_restart(const std::string& dir, const RunArguments& a, const std::string& engine_given);
/// sph validate SCENE [--engine E] [--precision P]: every check sph run makes before it starts,
/// the memory of engine E (auto, cpu, gpu) included; E = none leaves the memory out (a scene for
/// another machine).
int command_validate(const std::string& path, const std::string& engine, const std::string& precision);

}  // namespace sph::app
