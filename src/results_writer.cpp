// Time-series results table (CSV flushed per row, HDF5 replaced atomically) and atomic text
// files. Values are written with 17 significant digits, so every double reads back exactly.
#include "results_writer.hpp"

#include "hdf5_support.hpp"
#include "input_error.hpp"

#include <algorithm>
#include <charconv>
#include <iostream>
#include <iterator>
#include <set>
#include <sstream>
#include <stdexcept>
#include <system_error>
#include <utility>

namespace granwave {
namespace {

using hdf5::check;
using hdf5::Handle;

bool has_any(const std::string& text, const char* forbidden) {
  return text.find_first_of(forbidden) != std::string::npos;
}

// One CSV line (with its line end): the same digits as %.17g, independent of the C locale.
std::string csv_line(const std::vector<std::vector<double>>& values, std::size_t row) {
  std::string line;
  char buffer[32];
  for (std::size_t c = 0; c < values.size(); ++c) {
    if (c > 0) line += ',';
    const auto result = std::to_chars(buffer, buffer + sizeof buffer, values[c][row],
                                      std::chars_format::general, 17);
    line.append(buffer, result.ptr);
  }
  line += '\n';
  return line;
}

} // namespace

std::ptrdiff_t ResultsData::index(const std::string& name) const {
  for (std::size_t i = 0; i < columns.size(); ++i)
    if (columns[i].name == name) return static_cast<std::ptrdiff_t>(i);
  return -1;
}

ResultsData read_results_csv(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error(file.string() + ": cannot be read");
  ResultsData d;
  std::string line;
  if (!std::getline(in, line)) throw std::runtime_error(file.string() + ": empty");
  std::stringstream hs(line);
  for (std::string cell; std::getline(hs, cell, ',');) {
    const auto open = cell.rfind(" [");
    if (open == std::string::npos || cell.back() != ']')
      throw std::runtime_error(file.string() + ": header cell '" + cell + "' is not 'name [unit]'");
    d.columns.push_back({cell.substr(0, open), cell.substr(open + 2, cell.size() - open - 3)});
  }
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::vector<double> row;
    std::stringstream rs(line);
    for (std::string cell; std::getline(rs, cell, ',');) {
      std::size_t used = 0;
      try {
        row.push_back(std::stod(cell, &used));
      } catch (const std::exception&) {
        used = 0;
      }
      if (used == 0 || used != cell.size())
        throw std::runtime_error(file.string() + ": '" + cell + "' is not a number");
    }
    if (row.size() != d.columns.size())
      throw std::runtime_error(file.string() + ": a row has " + std::to_string(row.size()) +
                               " of " + std::to_string(d.columns.size()) + " values");
    d.rows.push_back(std::move(row));
  }
  return d;
}

void write_text_atomic(const std::filesystem::path& file, const std::string& text) {
  hdf5::replace_atomically(file, "cannot write", [&](const std::filesystem::path& temporary) {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) throw FileSystemError("cannot open " + temporary.string());
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    out.close();
    if (!out) throw FileSystemError("cannot write " + temporary.string());
  });
}

ResultsTable::ResultsTable(std::filesystem::path directory, std::string name,
                           std::vector<Column> columns,
                           std::map<std::string, std::string> attributes, TableMode mode,
                           std::chrono::steady_clock::duration hdf5_interval)
    : directory_(std::move(directory)), name_(std::move(name)), columns_(std::move(columns)),
      attributes_(std::move(attributes)), values_(columns_.size()), hdf5_interval_(hdf5_interval),
      last_hdf5_write_(std::chrono::steady_clock::now()) {
  const std::string table = "results table '" + name_ + "': ";
  if (name_.empty() || has_any(name_, "/\n\r")) {
    throw std::invalid_argument(table + "bad table name");
  }
  if (columns_.empty()) throw std::invalid_argument(table + "no columns");
  std::set<std::string> seen;
  for (const Column& column : columns_) {
    // Names become CSV header cells and HDF5 dataset names.
    if (column.name.empty() || column.name == "." || has_any(column.name, "/,\"\n\r[]")) {
      throw std::invalid_argument(table + "bad column name '" + column.name +
                                  "' (empty, '.', or contains / , \" [ ] or a line break)");
    }
    if (has_any(column.unit, ",\"\n\r[]")) {
      throw std::invalid_argument(table + "bad unit '" + column.unit + "' of column '" +
                                  column.name + "'");
    }
    if (!seen.insert(column.name).second) {
      throw std::invalid_argument(table + "duplicate column '" + column.name + "'");
    }
  }
  for (const auto& [key, value] : attributes_) {
    if (key.empty() || key == "columns") {
      throw std::invalid_argument(table + "attribute name '" + key +
                                  "' is empty or reserved ('columns')");
    }
  }

  std::error_code error;
  std::filesystem::create_directories(directory_, error);
  if (error) {
    throw FileSystemError(table + "cannot create directory '" + directory_.string() +
                          "': " + error.message());
  }
  const std::string head = header();
  if (mode == TableMode::append && continue_csv(head)) {
    csv_.open(csv_path(), std::ios::out | std::ios::app);
  } else {
    csv_.open(csv_path(), std::ios::out | std::ios::trunc);
    csv_ << head << '\n';
    csv_.flush();
  }
  if (!csv_) throw FileSystemError(table + "cannot write '" + csv_path().string() + "'");
}

std::string ResultsTable::header() const {
  std::string text;
  for (const Column& column : columns_) {
    if (!text.empty()) text += ',';
    text += column.name + " [" + column.unit + "]";
  }
  return text;
}

bool ResultsTable::continue_csv(const std::string& header) {
  const std::filesystem::path file = csv_path();
  std::error_code error;
  if (!std::filesystem::exists(file, error)) return false;
  const std::string where = "results table '" + name_ + "': '" + file.string() + "'";
  std::string text;
  {
    std::ifstream in(file, std::ios::binary);
    if (!in) throw FileSystemError(where + " cannot be read");
    text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    if (in.bad()) throw FileSystemError(where + " cannot be read");
  }
  std::size_t end = text.find('\n');
  if (end == std::string::npos) return false; // not even the header line was finished
  if (text.compare(0, end, header) != 0) {
    throw FileSystemError(where + " has the header '" + text.substr(0, end) + "', not '" + header +
                          "': cannot append to it");
  }
  std::vector<std::vector<double>> values(columns_.size());
  std::size_t line = 1;
  std::size_t begin = end + 1;
  for (; begin < text.size(); begin = end + 1) {
    ++line;
    end = text.find('\n', begin);
    if (end == std::string::npos) break; // a row cut off by the kill
    const char* cell = text.data() + begin;
    const char* const last = text.data() + end;
    for (std::size_t c = 0; c < columns_.size(); ++c) {
      const char* const cell_end = std::find(cell, last, ',');
      double value = 0.0;
      const auto result = std::from_chars(cell, cell_end, value);
      const bool complete = c + 1 < columns_.size() ? cell_end != last : cell_end == last;
      if (result.ec != std::errc() || result.ptr != cell_end || !complete) {
        throw FileSystemError(where + " line " + std::to_string(line) + " is not a row of " +
                              std::to_string(columns_.size()) + " numbers: cannot append to it");
      }
      values[c].push_back(value);
      cell = cell_end + 1;
    }
  }
  if (begin < text.size()) {
    std::filesystem::resize_file(file, begin, error);
    if (error) {
      throw FileSystemError(where + ": cannot cut its incomplete last line: " + error.message());
    }
  }
  values_ = std::move(values);
  rows_ = values_.front().size();
  return true;
}

ResultsTable::~ResultsTable() {
  try {
    close();
  } catch (const std::exception& error) {
    std::cerr << "warning: " << error.what() << '\n';
  }
}

void ResultsTable::append(const std::vector<double>& row) {
  if (closed_) throw std::logic_error("results table '" + name_ + "': append after close");
  if (row.size() != columns_.size()) {
    throw std::invalid_argument("results table '" + name_ + "': row has " +
                                std::to_string(row.size()) + " values, the table has " +
                                std::to_string(columns_.size()) + " columns");
  }
  for (std::size_t c = 0; c < row.size(); ++c)
    values_[c].push_back(row[c]);
  csv_ << csv_line(values_, rows_);
  csv_.flush();
  if (!csv_) {
    for (std::vector<double>& column : values_)
      column.pop_back();
    throw FileSystemError("results table '" + name_ + "': cannot write '" + csv_path().string() +
                          "'");
  }
  ++rows_;

  const auto now = std::chrono::steady_clock::now();
  if (now - last_hdf5_write_ >= hdf5_interval_) {
    write_hdf5();
    last_hdf5_write_ = now;
  }
}

std::size_t ResultsTable::drop_rows_from(const std::string& column, double first_dropped) {
  const std::string table = "results table '" + name_ + "': ";
  if (closed_) throw std::logic_error(table + "drop_rows_from after close");
  const auto found = std::find_if(columns_.begin(), columns_.end(),
                                  [&](const Column& c) { return c.name == column; });
  if (found == columns_.end()) throw std::invalid_argument(table + "no column '" + column + "'");
  const std::vector<double>& key = values_[static_cast<std::size_t>(found - columns_.begin())];
  std::vector<std::vector<double>> kept(columns_.size());
  for (std::size_t r = 0; r < rows_; ++r) {
    if (key[r] >= first_dropped) continue;
    for (std::size_t c = 0; c < columns_.size(); ++c)
      kept[c].push_back(values_[c][r]);
  }
  const std::size_t kept_rows = kept.front().size();
  const std::size_t dropped = rows_ - kept_rows;
  if (dropped == 0) return 0;

  std::string text = header() + '\n';
  for (std::size_t r = 0; r < kept_rows; ++r)
    text += csv_line(kept, r);
  csv_.close();
  // The CSV is the record a later resume reads back: replace it first; a kill before the HDF5
  // file follows leaves a CSV that a resume reads and drops from again.
  write_text_atomic(csv_path(), text);
  values_ = std::move(kept);
  rows_ = kept_rows;
  csv_.open(csv_path(), std::ios::out | std::ios::app);
  if (!csv_) throw FileSystemError(table + "cannot write '" + csv_path().string() + "'");
  write_hdf5();
  last_hdf5_write_ = std::chrono::steady_clock::now();
  return dropped;
}

void ResultsTable::close() {
  if (closed_) return;
  closed_ = true;
  csv_.close();
  const bool csv_failed = csv_.fail();
  write_hdf5();
  if (csv_failed) {
    throw FileSystemError("results table '" + name_ + "': cannot close '" + csv_path().string() +
                          "'");
  }
}

void ResultsTable::write_hdf5() const {
  hdf5::silence();
  const auto write = [&](const std::filesystem::path& temporary) {
    Handle h5(H5Fcreate(temporary.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose,
              "create " + temporary.string());
    for (const auto& [key, value] : attributes_)
      hdf5::write_string_attribute(h5, key, value);
    std::vector<std::string> names;
    for (const Column& column : columns_)
      names.push_back(column.name);
    hdf5::write_strings_attribute(h5, "columns", names); // the column order

    const hsize_t rows = rows_;
    for (std::size_t c = 0; c < columns_.size(); ++c) {
      const std::string& column = columns_[c].name;
      Handle space(H5Screate_simple(1, &rows, nullptr), H5Sclose, "create dataspace");
      Handle set(H5Dcreate2(h5, column.c_str(), H5T_IEEE_F64LE, space, H5P_DEFAULT, H5P_DEFAULT,
                            H5P_DEFAULT),
                 H5Dclose, "create dataset " + column);
      if (rows > 0) {
        check(H5Dwrite(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values_[c].data()),
              "write dataset " + column);
      }
      hdf5::write_string_attribute(set, "unit", columns_[c].unit);
    }
    h5.close("close " + temporary.string());
  };
  hdf5::replace_atomically(hdf5_path(), "results table '" + name_ + "': cannot write", write);
}

} // namespace granwave
