// Checkpoint files (checkpoint_writer.hpp): a StateRecord per HDF5 group, written atomically.
#include "sph/io/checkpoint_writer.hpp"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <system_error>
#include <utility>

#include "checksum.hpp"
#include "h5_handle.hpp"
#include "sph/io/run_directory.hpp"
#include "sph/io/summary_writer.hpp"

namespace fs = std::filesystem;

namespace sph::io {
namespace {

using detail::check;
using detail::check_id;

constexpr const char* kDirectory = "checkpoints";
constexpr const char* kPrefix = "checkpoint_";
constexpr const char* kSuffix = ".h5";

hid_t file_type(StateType t) {
  switch (t) {
    case StateType::f64: return H5T_IEEE_F64LE;
    case StateType::f32: return H5T_IEEE_F32LE;
    case StateType::i64: return H5T_STD_I64LE;
    case StateType::i32: return H5T_STD_I32LE;
    case StateType::u32: return H5T_STD_U32LE;
    case StateType::u8: return H5T_STD_U8LE;
  }
  return H5T_STD_U8LE;
}

hid_t memory_type(StateType t) {
  switch (t) {
    case StateType::f64: return H5T_NATIVE_DOUBLE;
    case StateType::f32: return H5T_NATIVE_FLOAT;
    case StateType::i64: return H5T_NATIVE_INT64;
    case StateType::i32: return H5T_NATIVE_INT32;
    case StateType::u32: return H5T_NATIVE_UINT32;
    case StateType::u8: return H5T_NATIVE_UINT8;
  }
  return H5T_NATIVE_UINT8;
}

/// The StateType of a stored dataset type, or false for a type a record does not hold.
bool state_type(hid_t type, StateType& out) {
  const H5T_class_t c = H5Tget_class(type);
  const std::size_t size = H5Tget_size(type);
  if (c == H5T_FLOAT) {
    if (size == 8) return out = StateType::f64, true;
    if (size == 4) return out = StateType::f32, true;
  } else if (c == H5T_INTEGER) {
    const bool is_signed = H5Tget_sign(type) == H5T_SGN_2;
    if (size == 8 && is_signed) return out = StateType::i64, true;
    if (size == 4 && is_signed) return out = StateType::i32, true;
    if (size == 4 && !is_signed) return out = StateType::u32, true;
    if (size == 1 && !is_signed) return out = StateType::u8, true;
  }
  return false;
}

/// The attribute every checksummed object carries (format version 2): on each dataset its raw
/// bytes', on each group and on the file root its attributes' (attributes_checksum).
constexpr const char* kChecksumAttribute = "checksum_fnv1a64";

std::string array_checksum(const StateArray& a) {
  detail::Checksum c;
  c.add(a.bytes.data(), a.bytes.size());
  c.add_value(a.rows);
  c.add_value(a.columns);
  return c.hex();
}

/// Of a record's reals, integers and texts, in name order (std::map), by their bit patterns.
std::string attributes_checksum(const StateRecord& r) {
  detail::Checksum c;
  for (const auto& [key, v] : r.reals) {
    c.add(key);
    c.add_value(v);
  }
  for (const auto& [key, v] : r.integers) {
    c.add(key);
    c.add_value(v);
  }
  for (const auto& [key, v] : r.texts) {
    c.add(key);
    c.add(v);
  }
  return c.hex();
}

void write_record(hid_t parent, const char* name, const StateRecord& r, const std::string& file) {
  detail::H5Group group(check_id(H5Gcreate2(parent, name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), file,
                                 std::string("create group /") + name));
  const hid_t g = group.get();
  for (const auto& [key, v] : r.reals) detail::write_double_attribute(g, key, v, file);
  for (const auto& [key, v] : r.integers) detail::write_int64_attribute(g, key, v, file);
  for (const auto& [key, v] : r.texts) detail::write_string_attribute(g, key, v, file);
  for (const auto& [key, a] : r.arrays) {
    const std::string op = std::string("write /") + name + "/" + key;
    const hsize_t dims[2] = {a.rows, a.columns};
    detail::H5Dataspace space(check_id(H5Screate_simple(a.columns == 1 ? 1 : 2, dims, nullptr), file, op));
    detail::H5Dataset ds(check_id(
        H5Dcreate2(g, key.c_str(), file_type(a.type), space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), file, op));
    if (!a.bytes.empty())
      check(H5Dwrite(ds.get(), memory_type(a.type), H5S_ALL, H5S_ALL, H5P_DEFAULT, a.bytes.data()), file, op);
    detail::write_string_attribute(ds.get(), kChecksumAttribute, array_checksum(a), file);
    if (!ds.close()) detail::fail(file, op + " (close)");
  }
  detail::write_string_attribute(g, kChecksumAttribute, attributes_checksum(r), file);
  if (!group.close()) detail::fail(file, std::string("close group /") + name);
}

std::string read_string(hid_t attr, const std::string& file, const std::string& op) {
  detail::H5Datatype stored(check_id(H5Aget_type(attr), file, op));
  if (H5Tget_class(stored.get()) != H5T_STRING) detail::fail(file, op + " (not a string)");
  if (H5Tis_variable_str(stored.get()) > 0) {
    detail::H5Datatype memory(check_id(H5Tcopy(H5T_C_S1), file, op));
    check(H5Tset_size(memory.get(), H5T_VARIABLE), file, op);
    check(H5Tset_cset(memory.get(), H5Tget_cset(stored.get())), file, op);
    char* text = nullptr;
    check(H5Aread(attr, memory.get(), &text), file, op);
    std::string out = text != nullptr ? text : "";
    H5free_memory(text);
    return out;
  }
  std::string out(H5Tget_size(stored.get()), '\0');
  check(H5Aread(attr, stored.get(), out.data()), file, op);
  out.resize(std::strlen(out.c_str()));
  return out;
}

struct ReadContext {
  StateRecord* record;
  const std::string* file;
  std::string group;
  std::string error;     // the first failure (HDF5 iteration callbacks cannot throw)
  std::string checksum;  // the object's stored kChecksumAttribute ("" if none: format version 1)
  bool require_checksums = false;  // format version 2: every dataset must carry its checksum
};

herr_t read_attribute(hid_t location, const char* name, const H5A_info_t*, void* data) {
  auto* ctx = static_cast<ReadContext*>(data);
  try {
    const std::string op = "read attribute '" + ctx->group + "/" + name + "'";
    detail::H5Attribute attr(check_id(H5Aopen(location, name, H5P_DEFAULT), *ctx->file, op));
    detail::H5Datatype type(check_id(H5Aget_type(attr.get()), *ctx->file, op));
    switch (H5Tget_class(type.get())) {
      case H5T_FLOAT: {
        double v = 0;
        check(H5Aread(attr.get(), H5T_NATIVE_DOUBLE, &v), *ctx->file, op);
        ctx->record->reals[name] = v;
        break;
      }
      case H5T_INTEGER: {
        std::int64_t v = 0;
        check(H5Aread(attr.get(), H5T_NATIVE_INT64, &v), *ctx->file, op);
        ctx->record->integers[name] = v;
        break;
      }
      case H5T_STRING:
        if (std::strcmp(name, kChecksumAttribute) == 0)
          ctx->checksum = read_string(attr.get(), *ctx->file, op);
        else
          ctx->record->texts[name] = read_string(attr.get(), *ctx->file, op);
        break;
      default: break;  // not something a record writes: ignored
    }
  } catch (const std::exception& e) {
    ctx->error = e.what();
    return -1;
  }
  return 0;
}

herr_t read_dataset(hid_t group, const char* name, const H5L_info_t*, void* data) {
  auto* ctx = static_cast<ReadContext*>(data);
  try {
    const std::string op = "read dataset '" + ctx->group + "/" + name + "'";
    H5O_info_t info{};
    check(H5Oget_info_by_name2(group, name, &info, H5O_INFO_BASIC, H5P_DEFAULT), *ctx->file, op);
    if (info.type != H5O_TYPE_DATASET) return 0;
    detail::H5Dataset ds(check_id(H5Dopen2(group, name, H5P_DEFAULT), *ctx->file, op));
    detail::H5Datatype type(check_id(H5Dget_type(ds.get()), *ctx->file, op));
    StateArray a;
    if (!state_type(type.get(), a.type)) detail::fail(*ctx->file, op + " (unsupported number type)");
    detail::H5Dataspace space(check_id(H5Dget_space(ds.get()), *ctx->file, op));
    const int rank = H5Sget_simple_extent_ndims(space.get());
    if (rank < 1 || rank > 2) detail::fail(*ctx->file, op + " (not a 1-D or 2-D array)");
    hsize_t dims[2] = {0, 1};
    check(H5Sget_simple_extent_dims(space.get(), dims, nullptr), *ctx->file, op);
    a.rows = dims[0];
    a.columns = rank == 2 ? dims[1] : 1;
    a.bytes.resize(a.rows * a.columns * size_of(a.type));
    if (!a.bytes.empty())
      check(H5Dread(ds.get(), memory_type(a.type), H5S_ALL, H5S_ALL, H5P_DEFAULT, a.bytes.data()), *ctx->file, op);
    if (H5Aexists(ds.get(), kChecksumAttribute) > 0) {
      detail::H5Attribute stored(check_id(H5Aopen(ds.get(), kChecksumAttribute, H5P_DEFAULT), *ctx->file, op));
      if (read_string(stored.get(), *ctx->file, op) != array_checksum(a))
        throw std::runtime_error("checkpoint '" + *ctx->file + "' is damaged: the data of " + ctx->group + "/" + name +
                                 " do not match their checksum");
    } else if (ctx->require_checksums) {
      throw std::runtime_error("checkpoint '" + *ctx->file + "' is damaged: " + ctx->group + "/" + name +
                               " has no checksum");
    }
    ctx->record->arrays[name] = std::move(a);
  } catch (const std::exception& e) {
    ctx->error = e.what();
    return -1;
  }
  return 0;
}

StateRecord read_record(hid_t file_id, const char* name, const std::string& file, bool checksummed) {
  StateRecord r;
  r.source = file + ":/" + name;
  const std::string op = std::string("open group /") + name;
  if (H5Lexists(file_id, name, H5P_DEFAULT) <= 0)
    throw std::runtime_error("'" + file + "' is not a complete checkpoint: group /" + name + " is missing");
  detail::H5Group group(check_id(H5Gopen2(file_id, name, H5P_DEFAULT), file, op));
  ReadContext ctx{&r, &file, std::string("/") + name, "", "", false};
  hsize_t index = 0;
  if (H5Aiterate2(group.get(), H5_INDEX_NAME, H5_ITER_INC, &index, read_attribute, &ctx) < 0)
    throw std::runtime_error(ctx.error.empty() ? "HDF5 error in '" + file + "': reading the attributes of /" + name
                                               : ctx.error);
  if (checksummed && ctx.checksum != attributes_checksum(r))
    throw std::runtime_error("checkpoint '" + file + "' is damaged: the attributes of /" + std::string(name) +
                             (ctx.checksum.empty() ? " have no checksum" : " do not match their checksum"));
  ctx.require_checksums = checksummed;
  index = 0;
  if (H5Literate(group.get(), H5_INDEX_NAME, H5_ITER_INC, &index, read_dataset, &ctx) < 0)
    throw std::runtime_error(ctx.error.empty() ? "HDF5 error in '" + file + "': reading the datasets of /" + name
                                               : ctx.error);
  return r;
}

bool parse_checkpoint_name(const std::string& name, std::int64_t& step) {
  const std::string prefix = kPrefix, suffix = kSuffix;
  if (name.size() != prefix.size() + 12 + suffix.size() || name.compare(0, prefix.size(), prefix) != 0 ||
      name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0)
    return false;
  step = 0;
  for (std::size_t i = prefix.size(); i < prefix.size() + 12; ++i) {
    if (name[i] < '0' || name[i] > '9') return false;
    step = 10 * step + (name[i] - '0');
  }
  return true;
}

}  // namespace

std::string checkpoint_name(std::int64_t step) {
  char text[64];
  std::snprintf(text, sizeof text, "%s/%s%012lld%s", kDirectory, kPrefix, static_cast<long long>(step), kSuffix);
  return text;
}

std::string text_hash(const std::string& text) {
  std::uint64_t h = 14695981039346656037ull;
  for (const unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char out[17];
  std::snprintf(out, sizeof out, "%016llx", static_cast<unsigned long long>(h));
  return out;
}

std::string write_checkpoint(const std::string& run_dir, const Checkpoint& c, int keep) {
  detail::silence_hdf5_errors();
  std::error_code ec;
  fs::create_directories(fs::path(run_dir) / kDirectory, ec);
  if (ec)
    throw std::runtime_error("cannot create '" + (fs::path(run_dir) / kDirectory).string() + "': " + ec.message());
  const std::string path = (fs::path(run_dir) / checkpoint_name(c.engine.step)).string();
  const std::string tmp = path + ".tmp";
  try {
    detail::H5File file(check_id(H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), tmp, "create"));
    const hid_t f = file.get();
    // The root attributes, as a record: written one by one, checksummed together.
    StateRecord root;
    root.set_text("format", kCheckpointFormat);
    root.set_integer("format_version", kCheckpointFormatVersion);
    root.set_integer("step", c.engine.step);
    root.set_real("time_s", c.engine.time_s);
    root.set_text("engine", c.engine.engine);
    root.set_text("precision", c.engine.precision);
    root.set_integer("particle_count", static_cast<std::int64_t>(c.engine.particle_count));
    root.set_text("written_utc", iso8601_utc_now());
    root.set_text("build_commit", build_commit());
    root.set_text("scene_hash", text_hash(c.scene_yaml));
    root.set_text("scene_yaml", c.scene_yaml);
    for (const auto& [key, v] : root.reals) detail::write_double_attribute(f, key, v, tmp);
    for (const auto& [key, v] : root.integers) detail::write_int64_attribute(f, key, v, tmp);
    for (const auto& [key, v] : root.texts) detail::write_string_attribute(f, key, v, tmp);
    detail::write_string_attribute(f, kChecksumAttribute, attributes_checksum(root), tmp);
    write_record(f, "engine", c.engine.common_record(), tmp);
    write_record(f, "engine_data", c.engine.data, tmp);
    write_record(f, "driver", c.driver, tmp);
    if (!file.close()) detail::fail(tmp, "close");
  } catch (...) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw;
  }
  commit_file_atomically(tmp, path);
  // Only now, with the new one durable, the oldest go.
  const std::vector<std::string> all = list_checkpoints(run_dir);
  for (std::size_t i = 0; i + static_cast<std::size_t>(std::max(keep, 1)) < all.size(); ++i) {
    std::error_code ignored;
    fs::remove(all[i], ignored);
  }
  return path;
}

Checkpoint read_checkpoint(const std::string& path) {
  detail::silence_hdf5_errors();
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw std::runtime_error("checkpoint '" + path + "' does not exist");
  detail::H5File file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  if (!file.valid())
    throw std::runtime_error("cannot read checkpoint '" + path + "': not an HDF5 file or damaged (" +
                             detail::error_message() + ")");
  StateRecord root;
  std::string root_checksum;
  {
    ReadContext ctx{&root, &path, "", "", "", false};
    hsize_t index = 0;
    if (H5Aiterate2(file.get(), H5_INDEX_NAME, H5_ITER_INC, &index, read_attribute, &ctx) < 0)
      throw std::runtime_error(ctx.error.empty() ? "cannot read the attributes of checkpoint '" + path + "'"
                                                 : ctx.error);
    root_checksum = ctx.checksum;
  }
  root.source = path;
  if (root.texts.count("format") == 0 || root.texts.at("format") != kCheckpointFormat)
    throw std::runtime_error("'" + path + "' is not a footpad-sph checkpoint (no format attribute '" +
                             kCheckpointFormat + "')");
  const std::int64_t version = root.integer("format_version");
  if (version != kCheckpointFormatVersion && version != 1)
    throw std::runtime_error("checkpoint '" + path + "' has format version " + std::to_string(version) +
                             "; this sph reads versions 1 and " + std::to_string(kCheckpointFormatVersion));
  // Version 2 carries checksums, all verified; version 1 (before them) is read as it is.
  const bool checksummed = version >= 2;
  if (checksummed && root_checksum != attributes_checksum(root))
    throw std::runtime_error("checkpoint '" + path + "' is damaged: its root attributes " +
                             (root_checksum.empty() ? "have no checksum" : "do not match their checksum"));
  Checkpoint c;
  c.path = path;
  c.scene_yaml = root.text("scene_yaml");
  c.scene_hash = root.text("scene_hash");
  c.written_utc = root.text("written_utc");
  c.build_commit = root.text("build_commit");
  if (text_hash(c.scene_yaml) != c.scene_hash)
    throw std::runtime_error("checkpoint '" + path + "' is damaged: its scene text does not match its scene_hash");
  StateRecord common = read_record(file.get(), "engine", path, checksummed);
  StateRecord data = read_record(file.get(), "engine_data", path, checksummed);
  c.driver = read_record(file.get(), "driver", path, checksummed);
  c.engine = EngineState::from_records(common, std::move(data));
  if (c.engine.step != root.integer("step"))
    throw std::runtime_error("checkpoint '" + path + "' is damaged: its step attributes disagree");
  return c;
}

std::vector<std::string> list_checkpoints(const std::string& run_dir) {
  std::vector<std::pair<std::int64_t, std::string>> found;
  std::error_code ec;
  const fs::path dir = fs::path(run_dir) / kDirectory;
  if (!fs::is_directory(dir, ec)) return {};
  for (const fs::directory_entry& e : fs::directory_iterator(dir, ec)) {
    std::int64_t step = 0;
    if (e.is_regular_file(ec) && parse_checkpoint_name(e.path().filename().string(), step))
      found.emplace_back(step, e.path().string());
  }
  std::sort(found.begin(), found.end());
  std::vector<std::string> out;
  for (auto& f : found) out.push_back(std::move(f.second));
  return out;
}

}  // namespace sph::io
