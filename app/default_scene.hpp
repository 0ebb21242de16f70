#pragma once
#include "sph/scene/scene.hpp"

namespace sph::app {

/// The built-in footpad case run by `sph run` with no scene file: the paper's case 2
/// (1.5 kg at 4 m/s, TJ-1) on a bed and resolution sized for the engine and machine.
Scene builtin_default_scene(bool gpu, double available_bytes);

}  // namespace sph::app
