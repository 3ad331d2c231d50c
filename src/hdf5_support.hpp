// Internal to granwave_io (needs the HDF5 include path): HDF5 errors as exceptions, an owning
// handle, string attributes, and the write-temporary-sync-rename sequence used for every file
// that must never be seen half written.
#pragma once

#include <filesystem>
#include <functional>
#include <hdf5.h>
#include <stdexcept>
#include <string>
#include <vector>

namespace granwave::hdf5 {

// A failed HDF5 call; callers convert it at their public boundary with the file name prepended.
struct Error : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The API-level and the innermost message of the current error stack (which is cleared), e.g.
// "unable to create file: ... errno = 2, error message = 'No such file or directory'".
std::string error_text();

// Throws Error("<what> (<error_text()>)").
[[noreturn]] void fail(const std::string& what);

inline void check(herr_t status, const std::string& what) {
  if (status < 0) fail(what);
}

// Text as an XML attribute value or character data (the XDMF sidecars name their HDF5 files).
std::string xml_escape(const std::string& text);

// Errors become exceptions; HDF5 must not print its own stack to stderr.
void silence();

// Owns an HDF5 identifier and closes it with the matching H5?close.
class Handle {
public:
  using Closer = herr_t (*)(hid_t);
  Handle(hid_t id, Closer closer, const std::string& what) : id_(id), closer_(closer) {
    if (id_ < 0) fail(what);
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  ~Handle() {
    if (id_ >= 0) closer_(id_);
  }
  operator hid_t() const { return id_; } // NOLINT(google-explicit-constructor): used as hid_t
  // Closes now and reports failure (closing a file flushes it).
  void close(const std::string& what) {
    const hid_t id = id_;
    id_ = -1;
    check(closer_(id), what);
  }

private:
  hid_t id_;
  Closer closer_;
};

// Variable-length UTF-8 string attributes (no object-header size limit for long scene texts):
// a scalar one, and a 1-D one with one element per value.
void write_string_attribute(hid_t object, const std::string& name, const std::string& value);
void write_strings_attribute(hid_t object, const std::string& name,
                             const std::vector<std::string>& values);

// Pushes the file's data to the disk (fsync); throws std::system_error.
void sync_file(const std::filesystem::path& file);

// `<file>.<pid>-<tid>.tmp`: unique per process and thread.
std::filesystem::path temporary_for(const std::filesystem::path& file);

// Replaces `file` atomically: `write(temporary)` creates `<file>.tmp`, which is synced and renamed
// over `file`. On any exception the temporary file is removed and std::runtime_error
// "<description> '<file>': <reason>" is thrown (e.g. description "cannot write checkpoint").
void replace_atomically(const std::filesystem::path& file, const std::string& description,
                        const std::function<void(const std::filesystem::path&)>& write);

} // namespace granwave::hdf5
