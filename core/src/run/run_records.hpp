#pragma once
// Internal to core/src/run: what the run driver carries through a run besides the engine (its
// trackers, saved in every checkpoint) and the columns of the time series it writes.
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sph/io/timeseries_writer.hpp"
#include "sph/particles/generate.hpp"
#include "sph/run/engine.hpp"
#include "sph/run/engine_state.hpp"
#include "sph/run/stop_criteria.hpp"
#include "sph/run/windowed_peak.hpp"
#include "sph/scene/scene.hpp"

namespace sph::run_records {

/// Per-body extremes over the impact phase (SPEC 3).
struct BodyExtremes {
  double peak_axial_force = -INFINITY, peak_axial_force_time = 0;
  double max_depth = -INFINITY, max_depth_time = 0;
  double initial_lowest_z = 0;
  AxialForceParts peak_axial_force_parts;  ///< the split of the peak axial force, at its step
  /// The peak of the axial force's 0.5 ms and 1 ms trailing averages (issue 17 item 2).
  WindowedPeak force_average_0p5ms{kForceAverageWindows[0]}, force_average_1ms{kForceAverageWindows[1]};
  static constexpr double kForceAverageWindows[2] = {5e-4, 1e-3};
};

/// What the driver carries through a run besides the engine: saved in each checkpoint, so that
/// the summary of a continued run accounts for the part before the restart.
struct Trackers {
  bool released = false;
  double e0 = 0, gravitational0 = 0, elastic0 = 0;  ///< the initial state's total, gravitational, elastic energy
  double e_release = 0, e_ref = 0, drive_at_release = 0, max_energy_error = 0;
  double min_dt = INFINITY, max_dt = 0;
  std::int64_t impact_steps = 0;
  std::vector<BodyExtremes> extremes;
  double wall_seconds = 0;                 ///< of the earlier sessions, up to their checkpoints
  std::vector<std::int64_t> restarts;      ///< steps the run was continued from
  std::int64_t snapshot_count = 0, timeseries_rows = 0;
  std::string scene_file;                  ///< the scene file the run was started from
  StopCriteria::State stop;                ///< the early stop's windows and maxima (run.stop_when)
  double last_impact_time = 0;             ///< impact time at the end of the last tracked step
};

StateRecord to_record(const Trackers& t);

/// At the start of a run (`initial`: the engine's first diagnostics): the initial energies and
/// each body's lowest point.
void start_tracking(Trackers& t, const StepDiagnostics& initial);
/// At the release of the bodies: their lowest points again, and the energy balance's reference
/// (the bodies' kinetic energy, or the initial elastic energy when none moves; the drives' work
/// so far).
void track_release(Trackers& t, const StepDiagnostics& at_release);
/// After each impact step: the peak axial force and the maximum depth of each body (SPEC 3).
void track_extremes(Trackers& t, const std::vector<BodyDiagnostics>& bodies, double impact_time, double z_surface);
/// After each recorded row: the largest energy-balance error of the impact phase.
void track_energy(Trackers& t, const StepDiagnostics& d, double settle);
/// The time-series row of `d` (the columns of timeseries_columns()).
std::vector<double> timeseries_row(const StepDiagnostics& d, const Trackers& t, double settle, double z_surface);

Trackers trackers_from(const StateRecord& r, std::size_t bodies);

/// The time series columns of a scene: time, then per body, then the energy terms.
std::vector<io::TimeSeriesColumn> timeseries_columns(const Scene& scene);

/// What ended a completed run, for summary.json and the printed result.
struct StopRecord {
  std::string reason;  ///< "end_time", "max_steps", "at_rest", "free_flight" or "at_rest_and_free_flight" (docs/OUTPUTS.md)
  std::string detail;  ///< one sentence with the numbers
};

/// summary.json of a completed run (docs/OUTPUTS.md): `final_state` is the engine's at the end,
/// `wall_seconds` every session's, `scene_file` as the summary records it.
nlohmann::json run_summary(const Scene& scene, const ParticleCounts& counts, Engine& engine,
                           const StepDiagnostics& final_state, const Trackers& tr, double wall_seconds,
                           const std::string& engine_choice_note, const std::string& scene_file,
                           const StopRecord& stop);

}  // namespace sph::run_records
