// sph validate SCENE: every check `sph run` makes before it starts (the scene's keys, ranges
// and cross-field rules, the particle count, the memory of the engine it would choose), with the
// same words, and nothing written.
#include <cstdio>
#include <string>

#include "commands.hpp"
#include "engine_choice.hpp"
#include "sph/particles/generate.hpp"
#include "sph/run/command_line.hpp"
#include "sph/scene/scene_loader.hpp"

namespace sph::app {

int command_validate(const std::string& path, const std::string& engine, const std::string& precision) {
  EngineChoice choice;
  const bool any_engine = engine == "none";  // a scene meant for another machine: no memory check
  if (!any_engine)
    if (const int refused = choose_engine("sph", engine, precision, choice); refused != 0) return refused;
  try {
    const Scene scene = load_scene(path);
    if (any_engine) {
      const ParticleCounts c = count_particles(scene);
      std::printf("%s: valid scene '%s': %zu particles (%zu soil, %zu wall, %zu body); memory not checked "
                  "(--engine none)\n",
                  path.c_str(), scene.name.c_str(), c.total(), c.soil, c.wall, c.body);
      return 0;
    }
    fall_back_to_cpu_if_needed(scene, engine, precision, choice);
    check_engine_memory(scene, choice);
    const ParticleCounts c = count_particles(scene);
    std::printf("%s: valid scene '%s': %zu particles (%zu soil, %zu wall, %zu body); on engine '%s' (%s) it %s\n",
                path.c_str(), scene.name.c_str(), c.total(), c.soil, c.wall, c.body, choice.engine_name(),
                choice.note.c_str(), memory_line(scene, choice).c_str());
    return 0;
  } catch (const SceneError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return exit_status::bad_input;
  }
}

}  // namespace sph::app
