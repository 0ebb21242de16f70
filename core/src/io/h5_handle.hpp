#pragma once
// Private to sph_core (hdf5.h is a private dependency of the library, so this header is not
// under include/). Three things every HDF5-writing source here needs:
//   1. H5Handle: a move-only owner of one hid_t that calls the matching H5?close, so that no
//      early return or exception leaks an open object (a leaked file id keeps the file open
//      and its last writes unflushed).
//   2. check()/check_id(): every HDF5 call's result is checked; failures throw
//      std::runtime_error naming the file and the operation, plus the innermost message of
//      HDF5's error stack (HDF5's own automatic printing is switched off, see below).
//   3. Small attribute writers (string, double, int64) used by both writers.
#include <hdf5.h>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>

namespace sph::io::detail {

/// Owns one HDF5 identifier; Close is the H5?close matching the kind of object.
template <herr_t (*Close)(hid_t)>
class H5Handle {
 public:
  H5Handle() = default;
  explicit H5Handle(hid_t id) : id_(id) {}
  ~H5Handle() { reset(); }
  H5Handle(const H5Handle&) = delete;
  H5Handle& operator=(const H5Handle&) = delete;
  H5Handle(H5Handle&& other) noexcept : id_(std::exchange(other.id_, H5I_INVALID_HID)) {}
  H5Handle& operator=(H5Handle&& other) noexcept {
    if (this != &other) {
      reset();
      id_ = std::exchange(other.id_, H5I_INVALID_HID);
    }
    return *this;
  }

  hid_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }

  /// Closes now and reports whether the close succeeded. Used where a failed close matters
  /// (closing a file is when HDF5 writes its last metadata). Never retried: after a failed
  /// H5Fclose, HDF5 1.10 keeps a half-closed file whose second close crashes.
  bool close() {
    if (id_ < 0) return true;
    const herr_t status = Close(id_);
    id_ = H5I_INVALID_HID;
    return status >= 0;
  }
  /// Closes, ignoring the result (destructors must not throw).
  void reset() { (void)close(); }

 private:
  hid_t id_ = H5I_INVALID_HID;
};

using H5File = H5Handle<H5Fclose>;
using H5Group = H5Handle<H5Gclose>;
using H5Dataset = H5Handle<H5Dclose>;
using H5Dataspace = H5Handle<H5Sclose>;
using H5Datatype = H5Handle<H5Tclose>;
using H5Attribute = H5Handle<H5Aclose>;
using H5PropList = H5Handle<H5Pclose>;

/// Turns off HDF5's automatic printing of its error stack to stderr: the writers report
/// errors as exceptions instead (with the stack's innermost message, see error_message).
/// The setting is process-wide in HDF5; calling it repeatedly is harmless. Its file
/// (hdf5_library.cpp) also keeps HDF5 from closing files at exit (see there).
void silence_hdf5_errors();

/// The most specific description on HDF5's current error stack ("" if it is empty).
inline std::string error_message() {
  std::string message;
  auto walker = [](unsigned, const H5E_error2_t* err, void* data) -> herr_t {
    auto* out = static_cast<std::string*>(data);
    if (out->empty() && err != nullptr && err->desc != nullptr) *out = err->desc;
    return 0;
  };
  (void)H5Ewalk2(H5E_DEFAULT, H5E_WALK_DOWNWARD, walker, &message);
  return message;
}

[[noreturn]] inline void fail(const std::string& file, const std::string& operation) {
  std::string text = "HDF5 error in '" + file + "': " + operation + " failed";
  const std::string detail = error_message();
  if (!detail.empty()) text += " (" + detail + ")";
  throw std::runtime_error(text);
}

/// Checks an herr_t-returning call.
inline void check(herr_t status, const std::string& file, const std::string& operation) {
  if (status < 0) fail(file, operation);
}

/// Checks an hid_t-returning call and returns the id for wrapping in an H5Handle.
inline hid_t check_id(hid_t id, const std::string& file, const std::string& operation) {
  if (id < 0) fail(file, operation);
  return id;
}

/// Writes a scalar variable-length UTF-8 string attribute on `object`. Variable-length UTF-8
/// so that h5py returns a Python str (fixed-length strings come back as bytes).
inline void write_string_attribute(hid_t object, const std::string& name, const std::string& value,
                                   const std::string& file) {
  const std::string op = "writing attribute '" + name + "'";
  H5Datatype type(check_id(H5Tcopy(H5T_C_S1), file, op));
  check(H5Tset_size(type.get(), H5T_VARIABLE), file, op);
  check(H5Tset_cset(type.get(), H5T_CSET_UTF8), file, op);
  H5Dataspace space(check_id(H5Screate(H5S_SCALAR), file, op));
  H5Attribute attr(
      check_id(H5Acreate2(object, name.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT),
               file, op));
  const char* text = value.c_str();
  check(H5Awrite(attr.get(), type.get(), &text), file, op);
  if (!attr.close()) fail(file, op + " (close)");
}

/// Writes a scalar numeric attribute: `file_type` is the stored type, `mem_type` describes *value.
inline void write_scalar_attribute(hid_t object, const std::string& name, hid_t file_type,
                                   hid_t mem_type, const void* value, const std::string& file) {
  const std::string op = "writing attribute '" + name + "'";
  H5Dataspace space(check_id(H5Screate(H5S_SCALAR), file, op));
  H5Attribute attr(
      check_id(H5Acreate2(object, name.c_str(), file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT),
               file, op));
  check(H5Awrite(attr.get(), mem_type, value), file, op);
  if (!attr.close()) fail(file, op + " (close)");
}

inline void write_double_attribute(hid_t object, const std::string& name, double value,
                                   const std::string& file) {
  write_scalar_attribute(object, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &value, file);
}

inline void write_int64_attribute(hid_t object, const std::string& name, std::int64_t value,
                                  const std::string& file) {
  write_scalar_attribute(object, name, H5T_STD_I64LE, H5T_NATIVE_INT64, &value, file);
}

}  // namespace sph::io::detail
