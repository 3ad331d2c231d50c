// HDF5 error handling, string attributes and atomic file replacement shared by checkpoint.cpp
// and results_writer.cpp.
#include "hdf5_support.hpp"

#include "input_error.hpp"

#include <cerrno>
#include <fcntl.h>
#include <string>
#include <system_error>
#include <unistd.h>

namespace granwave::hdf5 {
namespace {

herr_t collect_error(unsigned /*n*/, const H5E_error2_t* error, void* data) {
  if (error->desc != nullptr && error->desc[0] != '\0') {
    static_cast<std::vector<std::string>*>(data)->emplace_back(error->desc);
  }
  return 0;
}

void write_attribute(hid_t object, const std::string& name, const std::vector<std::string>& values,
                     bool scalar) {
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose, "copy string type");
  check(H5Tset_size(type, H5T_VARIABLE), "set string size");
  check(H5Tset_cset(type, H5T_CSET_UTF8), "set string character set");
  const hsize_t count = values.size();
  Handle space(scalar ? H5Screate(H5S_SCALAR) : H5Screate_simple(1, &count, nullptr), H5Sclose,
               "create dataspace");
  const std::string what = "attribute '" + name + "'";
  Handle attribute(H5Acreate2(object, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT),
                   H5Aclose, "create " + what);
  std::vector<const char*> texts;
  for (const std::string& value : values)
    texts.push_back(value.c_str());
  if (!texts.empty()) check(H5Awrite(attribute, type, texts.data()), "write " + what);
}

} // namespace

std::string error_text() {
  std::vector<std::string> parts;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_DOWNWARD, collect_error, &parts);
  H5Eclear2(H5E_DEFAULT);
  if (parts.empty()) return "unknown HDF5 error";
  if (parts.size() == 1 || parts.front() == parts.back()) return parts.front();
  return parts.front() + ": " + parts.back();
}

void fail(const std::string& what) {
  throw Error(what + " (" + error_text() + ")");
}

std::string xml_escape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (const char ch : text) {
    switch (ch) {
    case '&':
      out += "&amp;";
      break;
    case '<':
      out += "&lt;";
      break;
    case '>':
      out += "&gt;";
      break;
    case '"':
      out += "&quot;";
      break;
    case '\'':
      out += "&apos;";
      break;
    default:
      out += ch;
    }
  }
  return out;
}

void silence() {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
}

void write_string_attribute(hid_t object, const std::string& name, const std::string& value) {
  write_attribute(object, name, {value}, true);
}

void write_strings_attribute(hid_t object, const std::string& name,
                             const std::vector<std::string>& values) {
  write_attribute(object, name, values, false);
}

void sync_file(const std::filesystem::path& file) {
  const int fd = ::open(file.c_str(), O_RDONLY);
  if (fd < 0) throw std::system_error(errno, std::generic_category(), "open for sync");
  const int status = ::fsync(fd);
  const int error = errno;
  ::close(fd);
  if (status != 0) throw std::system_error(error, std::generic_category(), "fsync");
}

std::filesystem::path temporary_for(const std::filesystem::path& file) {
  // Process and thread in the name: two writers of one file (two runs into one folder, two
  // threads of a probe) never share a temporary. Names end in .tmp for the stale-file sweep.
  std::filesystem::path temporary = file;
  // Built by appends: g++ 12 warns falsely (-Wrestrict) on "." + std::string.
  std::string suffix = ".";
  suffix += std::to_string(::getpid());
  suffix += '-';
  suffix += std::to_string(::gettid());
  suffix += ".tmp";
  temporary += suffix;
  return temporary;
}

void replace_atomically(const std::filesystem::path& file, const std::string& description,
                        const std::function<void(const std::filesystem::path&)>& write) {
  const std::filesystem::path temporary = temporary_for(file);
  try {
    write(temporary);
    sync_file(temporary);
    std::filesystem::rename(temporary, file);
  } catch (const std::exception& error) {
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    throw FileSystemError(description + " '" + file.string() + "': " + error.what());
  }
}

} // namespace granwave::hdf5
