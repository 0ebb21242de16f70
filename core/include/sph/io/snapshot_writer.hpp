#pragma once
// Particle snapshots for ParaView and scripts.
//
// Each write() stores one HDF5 file `<run_dir>/snapshots/snapshot_NNNNNN.h5` (NNNNNN = the
// snapshot index 0, 1, 2, ... zero-padded to six digits) holding, for N particles:
//   position        N x 3 float64  [m]
//   velocity        N x 3 float64  [m/s]
//   density         N     float64  [kg/m^3]
//   stress          N x 9 float64  [Pa] full row-major 3x3: xx xy xz yx yy yz zx zy zz.
//                   Nine components, not six, because ParaView's two XDMF readers read
//                   6-component tensors in different orders (TOOLCHAIN.md).
//   plastic_strain  N     float64  [1]  accumulated equivalent plastic strain
//   kind            N     uint8         0 soil, 1 wall, 2 body (ParticleKind)
//   body_id         N     int32         -1 for soil and walls
//   particle_id     N     int64         stable id
//   connectivity    N     int64         0..N-1: ParaView's Polyvertex needs it explicitly
// and root attributes time_s (float64), step (int64), particle_count (int64), stress_layout.
// Optional fields (null in the SnapshotView) are left out; position, kind and particle_id
// are required. The file is written under a temporary name and renamed when complete.
//
// After each file, `<run_dir>/snapshots.xdmf` is rewritten atomically: an XDMF 3 temporal
// collection with one Uniform grid per snapshot so far, referring to the .h5 files by paths
// relative to the .xdmf file, so a run directory can be moved or copied as a whole.
//
// A decomposed run (several ranks, distributed/) writes one file per rank and snapshot,
// `snapshots/snapshot_NNNNNN_rankRRRR.h5` (the same datasets, for the particles that rank owns;
// connectivity 0..n_r-1 within the file), and rank 0 indexes them: in snapshots.xdmf each
// snapshot is then a spatial collection of one Uniform grid per rank with particles, which
// ParaView shows as one multiblock data set per time.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "sph/io/snapshot_view.hpp"

namespace sph::io {

/// Stored in each snapshot file as the root attribute `stress_layout`.
inline constexpr const char* kStressLayout =
    "row-major 3x3: xx xy xz yx yy yz zx zy zz (Pa, tension positive)";

class SnapshotWriter {
 public:
  /// Creates `<run_dir>/snapshots/` if needed. Nothing else is written until write().
  explicit SnapshotWriter(const std::string& run_dir);
  /// Rank `piece` of a decomposed run of `pieces` ranks (write_piece / index_pieces).
  SnapshotWriter(const std::string& run_dir, int piece, int pieces);

  /// Continues the snapshots of an unfinished run (sph run --restart), first step: reads the
  /// index entries of snapshots 0 .. kept-1 (those written up to the checkpoint) back from
  /// their files and finds the later ones and temporary files (written after the checkpoint).
  /// Writes nothing: a refused restart leaves the files as they were. Throws
  /// std::runtime_error naming a kept snapshot that is missing or unreadable.
  static SnapshotWriter plan_resume(const std::string& run_dir, std::size_t kept);
  /// The same for rank `piece` of a decomposed run of `pieces` ranks: this rank's pieces 0 ..
  /// kept-1 (rank 0 reads every rank's to rebuild snapshots.xdmf), this rank's later pieces and
  /// temporary files.
  static SnapshotWriter plan_resume_pieces(const std::string& run_dir, std::size_t kept, int piece, int pieces);
  /// Second step: deletes what plan_resume found written after the checkpoint, rewrites
  /// snapshots.xdmf (rank 0) and removes a failed run's snapshots.xdmf.incomplete.
  void commit_resume();
  /// plan_resume() and commit_resume() in one.
  static SnapshotWriter resume(const std::string& run_dir, std::size_t kept);
  static SnapshotWriter resume_pieces(const std::string& run_dir, std::size_t kept, int piece, int pieces);

  /// Writes the next snapshot file and rewrites snapshots.xdmf. Returns the snapshot's path.
  /// Throws std::invalid_argument if position, kind or particle_id is null (with count > 0)
  /// or a vector/tensor field is only partly given; std::runtime_error on any write failure
  /// (the snapshot index is then not consumed and the XDMF still lists only complete files).
  std::string write(const SnapshotView& view);

  /// Decomposed run, every rank: writes this rank's file of the next snapshot (as write() does,
  /// temporary name, then renamed) and returns its path.
  std::string write_piece(const SnapshotView& view);
  /// Decomposed run, rank 0, after every rank's write_piece() of the same snapshot: adds it to
  /// snapshots.xdmf; counts[r] is rank r's particle count (ranks without particles are left out).
  void index_pieces(const SnapshotView& view, const std::vector<std::int64_t>& counts);

  std::size_t snapshot_count() const { return pieces_ > 0 ? pieces_written_ : entries_.size(); }
  const std::string& xdmf_path() const { return xdmf_path_; }

  /// Relative file name of snapshot `index`: "snapshots/snapshot_000042.h5".
  static std::string snapshot_name(std::size_t index);
  /// "snapshots/snapshot_000042_rank0003.h5".
  static std::string piece_name(std::size_t index, int piece);

 private:
  struct Entry {  // what the XDMF needs to know about one written file
    std::string name;
    double time_s;
    std::int64_t step;
    std::size_t count;
    bool velocity, density, stress, plastic_strain, body_id;
    std::vector<std::size_t> piece_counts;  ///< decomposed run: particles of each rank's file
  };
  void write_xdmf() const;
  void write_file(const std::string& name, const SnapshotView& view, Entry& entry) const;

  std::string run_dir_;
  std::string xdmf_path_;
  std::vector<Entry> entries_;
  int piece_ = 0, pieces_ = 0;       ///< decomposed run: this rank, the ranks (0: not decomposed)
  std::size_t pieces_written_ = 0;   ///< snapshots of which this rank wrote its piece
  std::vector<std::string> written_after_checkpoint_;  ///< plan_resume: for commit_resume to delete
};

}  // namespace sph::io
