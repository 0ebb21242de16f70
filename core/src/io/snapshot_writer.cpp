// SnapshotWriter: one HDF5 file per snapshot plus an XDMF 3 index for ParaView.
// See snapshot_writer.hpp for the file layout.
#include "sph/io/snapshot_writer.hpp"

#include <algorithm>
#include <cstring>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

#include "h5_handle.hpp"
#include "sph/io/run_directory.hpp"

namespace fs = std::filesystem;

namespace sph::io {
namespace {

using detail::check;
using detail::check_id;

// Interleaved fields (position, velocity, stress, connectivity) are assembled in blocks of this
// many rows, so that a 20 M-particle snapshot needs a few MiB of staging memory, not GiBs.
constexpr std::size_t kBlockRows = std::size_t{1} << 16;

// Creates dataset `name` of shape {n} (columns == 1) or {n, columns} with a `unit` attribute.
detail::H5Dataset create_dataset(hid_t file, const std::string& path, const char* name,
                                 hid_t file_type, std::size_t n, std::size_t columns,
                                 const char* unit) {
  const hsize_t dims[2] = {n, columns};
  const int rank = columns == 1 ? 1 : 2;
  const std::string op = std::string("create dataset /") + name;
  detail::H5Dataspace space(check_id(H5Screate_simple(rank, dims, nullptr), path, op));
  detail::H5Dataset ds(check_id(
      H5Dcreate2(file, name, file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), path,
      op));
  detail::write_string_attribute(ds.get(), "unit", unit, path);
  return ds;
}

// A 1-D field stored as given.
void write_plain(hid_t file, const std::string& path, const char* name, hid_t file_type,
                 hid_t mem_type, std::size_t n, const void* data, const char* unit) {
  detail::H5Dataset ds = create_dataset(file, path, name, file_type, n, 1, unit);
  if (n > 0)
    check(H5Dwrite(ds.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), path,
          std::string("write /") + name);
}

// An n x columns field assembled block by block: fill(first_row, rows, out) writes
// rows * columns values, row-major, to out.
template <typename T, typename Fill>
void write_blocked(hid_t file, const std::string& path, const char* name, hid_t file_type,
                   hid_t mem_type, std::size_t n, std::size_t columns, const char* unit,
                   Fill fill) {
  detail::H5Dataset ds = create_dataset(file, path, name, file_type, n, columns, unit);
  const std::string op = std::string("write /") + name;
  const int rank = columns == 1 ? 1 : 2;
  detail::H5Dataspace target(check_id(H5Dget_space(ds.get()), path, op));
  std::vector<T> buffer(std::min(n, kBlockRows) * columns);
  for (std::size_t first = 0; first < n; first += kBlockRows) {
    const std::size_t rows = std::min(kBlockRows, n - first);
    fill(first, rows, buffer.data());
    const hsize_t start[2] = {first, 0};
    const hsize_t count[2] = {rows, columns};
    detail::H5Dataspace memory(check_id(H5Screate_simple(rank, count, nullptr), path, op));
    check(H5Sselect_hyperslab(target.get(), H5S_SELECT_SET, start, nullptr, count, nullptr), path,
          op);
    check(H5Dwrite(ds.get(), mem_type, memory.get(), target.get(), H5P_DEFAULT, buffer.data()),
          path, op);
  }
}

// x/y/z arrays -> N x 3 rows.
void write_vector(hid_t file, const std::string& path, const char* name, std::size_t n,
                  const double* const xyz[3], const char* unit) {
  write_blocked<double>(file, path, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, n, 3, unit,
                        [&](std::size_t first, std::size_t rows, double* out) {
                          for (std::size_t i = 0; i < rows; ++i)
                            for (std::size_t c = 0; c < 3; ++c) out[3 * i + c] = xyz[c][first + i];
                        });
}

// Sym3 order (xx, yy, zz, xy, yz, xz) -> full row-major 3x3 (xx xy xz / yx yy yz / zx zy zz).
constexpr std::size_t kSym3ToFull[9] = {0, 3, 5, 3, 1, 4, 5, 4, 2};

void write_stress(hid_t file, const std::string& path, std::size_t n, const double* const s[6]) {
  write_blocked<double>(file, path, "stress", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, n, 9, "Pa",
                        [&](std::size_t first, std::size_t rows, double* out) {
                          for (std::size_t i = 0; i < rows; ++i)
                            for (std::size_t c = 0; c < 9; ++c)
                              out[9 * i + c] = s[kSym3ToFull[c]][first + i];
                        });
}

// All-or-none check for the component arrays of one field.
template <std::size_t K>
bool present(const double* const (&parts)[K], const char* field) {
  const auto given = std::count_if(parts, parts + K, [](const double* p) { return p != nullptr; });
  if (given != 0 && given != static_cast<std::ptrdiff_t>(K))
    throw std::invalid_argument(std::string("SnapshotWriter: ") + field +
                                " is only partly given (some component arrays are null)");
  return given != 0;
}

std::string format_double(double value) {
  char text[40];
  std::snprintf(text, sizeof text, "%.17g", value);
  return text;
}

}  // namespace

SnapshotWriter::SnapshotWriter(const std::string& run_dir)
    : run_dir_(run_dir), xdmf_path_((fs::path(run_dir) / "snapshots.xdmf").string()) {
  std::error_code ec;
  fs::create_directories(fs::path(run_dir) / "snapshots", ec);
  if (ec)
    throw std::runtime_error("cannot create '" + (fs::path(run_dir) / "snapshots").string() +
                             "': " + ec.message());
}

SnapshotWriter SnapshotWriter::plan_resume(const std::string& run_dir, std::size_t kept) {
  SnapshotWriter w(run_dir);
  detail::silence_hdf5_errors();
  for (std::size_t i = 0; i < kept; ++i) {
    const std::string name = snapshot_name(i);
    const std::string path = (fs::path(run_dir) / name).string();
    detail::H5File file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
    if (!file.valid())
      throw std::runtime_error("cannot continue the snapshots: '" + path + "', written before the checkpoint, is " +
                               "missing or unreadable");
    const hid_t f = file.get();
    Entry e{name, 0, 0, 0, false, false, false, false, false, {}};
    std::int64_t count = 0;
    auto read_attribute = [&](const char* attr, hid_t type, void* out) {
      detail::H5Attribute a(check_id(H5Aopen(f, attr, H5P_DEFAULT), path, std::string("open attribute ") + attr));
      check(H5Aread(a.get(), type, out), path, std::string("read attribute ") + attr);
    };
    read_attribute("time_s", H5T_NATIVE_DOUBLE, &e.time_s);
    read_attribute("step", H5T_NATIVE_INT64, &e.step);
    read_attribute("particle_count", H5T_NATIVE_INT64, &count);
    e.count = static_cast<std::size_t>(count);
    auto has = [&](const char* dataset) { return H5Lexists(f, dataset, H5P_DEFAULT) > 0; };
    e.velocity = has("velocity");
    e.density = has("density");
    e.stress = has("stress");
    e.plastic_strain = has("plastic_strain");
    e.body_id = has("body_id");
    w.entries_.push_back(e);
  }
  // Later snapshots (and any temporary file) were written after the checkpoint.
  std::error_code ec;
  for (const fs::directory_entry& entry : fs::directory_iterator(fs::path(run_dir) / "snapshots", ec)) {
    const std::string file = entry.path().filename().string();
    const bool temporary = file.size() > 4 && file.compare(file.size() - 4, 4, ".tmp") == 0;
    bool later = false;
    if (file.rfind("snapshot_", 0) == 0 && !temporary) {
      const std::string digits = file.substr(9, file.find('.') == std::string::npos ? std::string::npos : file.find('.') - 9);
      later = !digits.empty() && digits.find_first_not_of("0123456789") == std::string::npos &&
              std::stoull(digits) >= kept;
    }
    if (temporary || later) w.written_after_checkpoint_.push_back(entry.path().string());
  }
  return w;
}

void SnapshotWriter::commit_resume() {
  for (const std::string& file : written_after_checkpoint_) {
    std::error_code ignored;
    fs::remove(file, ignored);
  }
  written_after_checkpoint_.clear();
  if (piece_ != 0) return;  // rank 0 indexes a decomposed run
  write_xdmf();
  std::error_code ec;
  fs::remove(xdmf_path_ + ".incomplete", ec);
  if (ec) throw std::runtime_error("cannot remove '" + xdmf_path_ + ".incomplete': " + ec.message());
}

SnapshotWriter SnapshotWriter::resume(const std::string& run_dir, std::size_t kept) {
  SnapshotWriter w = plan_resume(run_dir, kept);
  w.commit_resume();
  return w;
}

SnapshotWriter SnapshotWriter::resume_pieces(const std::string& run_dir, std::size_t kept, int piece, int pieces) {
  SnapshotWriter w = plan_resume_pieces(run_dir, kept, piece, pieces);
  w.commit_resume();
  return w;
}

SnapshotWriter::SnapshotWriter(const std::string& run_dir, int piece, int pieces) : SnapshotWriter(run_dir) {
  if (pieces < 1 || piece < 0 || piece >= pieces)
    throw std::invalid_argument("SnapshotWriter: piece " + std::to_string(piece) + " of " + std::to_string(pieces));
  piece_ = piece;
  pieces_ = pieces;
}

SnapshotWriter SnapshotWriter::plan_resume_pieces(const std::string& run_dir, std::size_t kept, int piece,
                                                  int pieces) {
  SnapshotWriter w(run_dir, piece, pieces);
  detail::silence_hdf5_errors();
  for (std::size_t i = 0; i < kept; ++i) {
    Entry e{snapshot_name(i), 0, 0, 0, false, false, false, false, false, {}};
    e.name = e.name.substr(0, e.name.size() - 3);  // the pieces' stem, as index_pieces() names it
    for (int r = piece == 0 ? 0 : piece; r < (piece == 0 ? pieces : piece + 1); ++r) {
      const std::string path = (fs::path(run_dir) / piece_name(i, r)).string();
      detail::H5File file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
      if (!file.valid())
        throw std::runtime_error("cannot continue the snapshots: '" + path + "', written before the checkpoint, is " +
                                 "missing or unreadable");
      const hid_t f = file.get();
      std::int64_t count = 0;
      auto read_attribute = [&](const char* attr, hid_t type, void* out) {
        detail::H5Attribute a(check_id(H5Aopen(f, attr, H5P_DEFAULT), path, std::string("open attribute ") + attr));
        check(H5Aread(a.get(), type, out), path, std::string("read attribute ") + attr);
      };
      read_attribute("time_s", H5T_NATIVE_DOUBLE, &e.time_s);
      read_attribute("step", H5T_NATIVE_INT64, &e.step);
      read_attribute("particle_count", H5T_NATIVE_INT64, &count);
      e.piece_counts.push_back(static_cast<std::size_t>(count));
      e.count += static_cast<std::size_t>(count);
      auto has = [&](const char* dataset) { return H5Lexists(f, dataset, H5P_DEFAULT) > 0; };
      e.velocity = e.velocity || has("velocity");
      e.density = e.density || has("density");
      e.stress = e.stress || has("stress");
      e.plastic_strain = e.plastic_strain || has("plastic_strain");
      e.body_id = e.body_id || has("body_id");
    }
    if (piece == 0) w.entries_.push_back(e);
  }
  w.pieces_written_ = kept;
  // This rank's later pieces (and its temporary files) were written after the checkpoint.
  char suffix[32];
  std::snprintf(suffix, sizeof suffix, "_rank%04d.h5", piece);
  std::error_code ec;
  for (const fs::directory_entry& entry : fs::directory_iterator(fs::path(run_dir) / "snapshots", ec)) {
    std::string file = entry.path().filename().string();
    const bool temporary = file.size() > 4 && file.compare(file.size() - 4, 4, ".tmp") == 0;
    if (temporary) file = file.substr(0, file.size() - 4);
    const std::size_t at = file.rfind(suffix);
    if (file.rfind("snapshot_", 0) != 0 || at == std::string::npos || at + std::strlen(suffix) != file.size()) continue;
    const std::string digits = file.substr(9, at - 9);
    const bool later = !digits.empty() && digits.find_first_not_of("0123456789") == std::string::npos &&
                       std::stoull(digits) >= kept;
    if (temporary || later) w.written_after_checkpoint_.push_back(entry.path().string());
  }
  return w;
}

std::string SnapshotWriter::piece_name(std::size_t index, int piece) {
  char text[64];
  std::snprintf(text, sizeof text, "snapshots/snapshot_%06zu_rank%04d.h5", index, piece);
  return text;
}

std::string SnapshotWriter::write_piece(const SnapshotView& v) {
  if (pieces_ == 0) throw std::logic_error("SnapshotWriter::write_piece: not a decomposed run's writer");
  Entry entry{piece_name(pieces_written_, piece_), v.time_s, v.step, v.count, false, false, false, false, false, {}};
  write_file(entry.name, v, entry);
  ++pieces_written_;
  return (fs::path(run_dir_) / entry.name).string();
}

void SnapshotWriter::index_pieces(const SnapshotView& v, const std::vector<std::int64_t>& counts) {
  if (pieces_ == 0 || counts.size() != static_cast<std::size_t>(pieces_))
    throw std::logic_error("SnapshotWriter::index_pieces: not a decomposed run's writer, or not one count a rank");
  const std::size_t index = entries_.size();
  Entry e{snapshot_name(index), v.time_s, v.step, 0, false, false, false, false, false, {}};
  e.name = e.name.substr(0, e.name.size() - 3);  // "snapshots/snapshot_NNNNNN": the pieces' stem
  for (std::int64_t c : counts) {
    e.piece_counts.push_back(static_cast<std::size_t>(c));
    e.count += static_cast<std::size_t>(c);
  }
  // Every rank stores the same fields: this view says which (a view of no particles may have
  // null arrays: then those of a ParticleSet, all of them).
  const bool none = v.count == 0;
  e.velocity = none || present(v.velocity, "velocity");
  e.stress = none || present(v.stress, "stress");
  e.density = none || v.density != nullptr;
  e.plastic_strain = none || v.plastic_strain != nullptr;
  e.body_id = none || v.body_id != nullptr;
  entries_.push_back(e);
  try {
    write_xdmf();
  } catch (...) {
    entries_.pop_back();
    throw;
  }
}

std::string SnapshotWriter::snapshot_name(std::size_t index) {
  char text[48];
  std::snprintf(text, sizeof text, "snapshots/snapshot_%06zu.h5", index);
  return text;
}

std::string SnapshotWriter::write(const SnapshotView& v) {
  if (pieces_ > 0) throw std::logic_error("SnapshotWriter::write: a decomposed run's writer writes pieces");
  Entry entry{snapshot_name(entries_.size()), v.time_s, v.step, v.count, false, false, false, false,
              false, {}};
  write_file(entry.name, v, entry);
  entries_.push_back(entry);
  try {
    write_xdmf();
  } catch (...) {
    entries_.pop_back();  // keep the index in step with what the XDMF lists
    throw;
  }
  return (fs::path(run_dir_) / entry.name).string();
}

void SnapshotWriter::write_file(const std::string& name, const SnapshotView& v, Entry& entry) const {
  const std::size_t n = v.count;
  if (n > 0 && (!present(v.position, "position") || v.kind == nullptr || v.particle_id == nullptr))
    throw std::invalid_argument("SnapshotWriter: position, kind and particle_id are required");
  entry.velocity = n > 0 && present(v.velocity, "velocity");
  entry.stress = n > 0 && present(v.stress, "stress");
  entry.density = n > 0 && v.density != nullptr;
  entry.plastic_strain = n > 0 && v.plastic_strain != nullptr;
  entry.body_id = n > 0 && v.body_id != nullptr;

  // Written under a temporary name and renamed when closed: a snapshot file with its final
  // name is always complete, and the XDMF only ever lists such files.
  detail::silence_hdf5_errors();
  const std::string path = (fs::path(run_dir_) / name).string();
  const std::string tmp = path + ".tmp";
  try {
    detail::H5File file(
        check_id(H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), tmp, "create"));
    const hid_t f = file.get();
    write_vector(f, tmp, "position", n, v.position, "m");
    if (entry.velocity) write_vector(f, tmp, "velocity", n, v.velocity, "m/s");
    if (entry.density)
      write_plain(f, tmp, "density", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, n, v.density, "kg/m^3");
    if (entry.stress) write_stress(f, tmp, n, v.stress);
    if (entry.plastic_strain)
      write_plain(f, tmp, "plastic_strain", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, n,
                  v.plastic_strain, "1");
    write_plain(f, tmp, "kind", H5T_STD_U8LE, H5T_NATIVE_UINT8, n, v.kind, "1");
    if (entry.body_id)
      write_plain(f, tmp, "body_id", H5T_STD_I32LE, H5T_NATIVE_INT32, n, v.body_id, "1");
    write_plain(f, tmp, "particle_id", H5T_STD_I64LE, H5T_NATIVE_INT64, n, v.particle_id, "1");
    write_blocked<std::int64_t>(f, tmp, "connectivity", H5T_STD_I64LE, H5T_NATIVE_INT64, n, 1,
                                "1", [](std::size_t first, std::size_t rows, std::int64_t* out) {
                                  for (std::size_t i = 0; i < rows; ++i)
                                    out[i] = static_cast<std::int64_t>(first + i);
                                });
    detail::write_double_attribute(f, "time_s", v.time_s, tmp);
    detail::write_int64_attribute(f, "step", v.step, tmp);
    detail::write_int64_attribute(f, "particle_count", static_cast<std::int64_t>(n), tmp);
    detail::write_string_attribute(f, "stress_layout", kStressLayout, tmp);
    detail::write_string_attribute(f, "kind_values", "0 soil, 1 wall, 2 body", tmp);
    if (pieces_ > 0) {  // one rank's part of a decomposed run's snapshot
      detail::write_int64_attribute(f, "rank", piece_, tmp);
      detail::write_int64_attribute(f, "ranks", pieces_, tmp);
    }
    if (!file.close()) detail::fail(tmp, "close");
    std::error_code ec;
    fs::rename(tmp, path, ec);
    if (ec)
      throw std::runtime_error("cannot rename '" + tmp + "' to '" + path + "': " + ec.message());
  } catch (...) {
    std::error_code ignored;
    fs::remove(tmp, ignored);  // no half-written file left behind (H5File closed it by now)
    throw;
  }
}

// XDMF 3 temporal collection. DataItem paths are relative to the .xdmf file (both sit in the
// run directory). NumberType/Precision must match the HDF5 types written above.
void SnapshotWriter::write_xdmf() const {
  std::string x;
  x += "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n";
  x += "<!-- Written by sph::io::SnapshotWriter; rewritten after every snapshot. -->\n";
  x += "<Xdmf xmlns:xi=\"http://www.w3.org/2001/XInclude\" Version=\"3.0\">\n";
  x += "  <Domain>\n";
  x += "    <Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  // One Uniform grid: `count` particles of file `file`, with the fields `e` has.
  auto uniform = [&](const Entry& e, const std::string& file, const std::string& grid_name, std::size_t count,
                     const std::string& indent, bool with_time) {
    std::string g;
    const std::string n = std::to_string(count);
    auto item = [&](const std::string& dims, const char* type, int precision, const char* dataset) {
      return indent + "    <DataItem Dimensions=\"" + dims + "\" NumberType=\"" + type + "\" Precision=\"" +
             std::to_string(precision) + "\" Format=\"HDF\">" + file + ":/" + dataset + "</DataItem>\n";
    };
    auto attribute = [&](const char* name, const char* kind, const std::string& dims, const char* type,
                         int precision) {
      return indent + "  <Attribute Name=\"" + name + "\" AttributeType=\"" + kind + "\" Center=\"Node\">\n" +
             item(dims, type, precision, name) + indent + "  </Attribute>\n";
    };
    g += indent + "<Grid Name=\"" + grid_name + "\" GridType=\"Uniform\">\n";
    if (with_time) {
      g += indent + "  <Time Value=\"" + format_double(e.time_s) + "\"/>\n";
      g += indent + "  <Information Name=\"step\" Value=\"" + std::to_string(e.step) + "\"/>\n";
    }
    g += indent + "  <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" + n + "\" NodesPerElement=\"1\">\n";
    g += item(n, "Int", 8, "connectivity");
    g += indent + "  </Topology>\n";
    g += indent + "  <Geometry GeometryType=\"XYZ\">\n";
    g += item(n + " 3", "Float", 8, "position");
    g += indent + "  </Geometry>\n";
    if (e.velocity) g += attribute("velocity", "Vector", n + " 3", "Float", 8);
    if (e.density) g += attribute("density", "Scalar", n, "Float", 8);
    if (e.stress) g += attribute("stress", "Tensor", n + " 9", "Float", 8);
    if (e.plastic_strain) g += attribute("plastic_strain", "Scalar", n, "Float", 8);
    g += attribute("kind", "Scalar", n, "UChar", 1);
    if (e.body_id) g += attribute("body_id", "Scalar", n, "Int", 4);
    g += attribute("particle_id", "Scalar", n, "Int", 8);
    g += indent + "</Grid>\n";
    return g;
  };
  for (const Entry& e : entries_) {
    if (e.piece_counts.empty()) {
      x += uniform(e, e.name, fs::path(e.name).stem().string(), e.count, "      ", true);
      continue;
    }
    // A decomposed run's snapshot: a spatial collection of the ranks' files.
    const std::string stem = fs::path(e.name).filename().string();
    x += "      <Grid Name=\"" + stem + "\" GridType=\"Collection\" CollectionType=\"Spatial\">\n";
    x += "        <Time Value=\"" + format_double(e.time_s) + "\"/>\n";
    x += "        <Information Name=\"step\" Value=\"" + std::to_string(e.step) + "\"/>\n";
    const std::size_t index = static_cast<std::size_t>(std::stoull(stem.substr(stem.find('_') + 1)));
    for (std::size_t r = 0; r < e.piece_counts.size(); ++r) {
      if (e.piece_counts[r] == 0) continue;  // an empty grid is no use to a reader
      const std::string file = piece_name(index, static_cast<int>(r));
      x += uniform(e, file, fs::path(file).stem().string(), e.piece_counts[r], "        ", false);
    }
    x += "      </Grid>\n";
  }
  x += "    </Grid>\n";
  x += "  </Domain>\n";
  x += "</Xdmf>\n";
  write_text_file_atomically(xdmf_path_, x);
}

}  // namespace sph::io
