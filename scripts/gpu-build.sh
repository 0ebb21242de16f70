# Sourced by scripts/gpu-check.sh, gpu-study.sh and gpu-convergence.sh: how the GPU machine
# configures and builds (one place for the CMake options: Release, sm_90, the CUDA toolkit's
# nvcc, the commit passed in from outside since the device copy has no .git, no validation
# targets since that machine lacks GSL).

# sph_gpu_configure BUILD_DIR COMMIT LOG
sph_gpu_configure() {
  # The architecture is CMakeLists.txt's SPH_CUDA_ARCHITECTURES; the options are the
  # diagnostics preset's (CMakePresets.json), with the build folder and the commit of this copy.
  cmake -S . -B "$1" -G Ninja -DCMAKE_BUILD_TYPE=Release -DSPH_REQUIRE_CUDA=ON -DSPH_PTXAS_VERBOSE=ON \
    -DCMAKE_CUDA_COMPILER=/usr/local/cuda/bin/nvcc -DSPH_GIT_COMMIT_OVERRIDE="$2" \
    -DSPH_BUILD_VALIDATION=OFF > "$3" 2>&1
}

# sph_gpu_build BUILD_DIR LOG [TARGET ...]   (every target without one)
sph_gpu_build() {
  local dir=$1 log=$2
  shift 2
  local targets=()
  [[ $# -gt 0 ]] && targets=(--target "$@")
  cmake --build "$dir" -j "$(nproc)" "${targets[@]}" > "$log" 2>&1
}
