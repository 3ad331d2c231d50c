// Time-series results table: named columns with units, rows appended as the run goes.
// Written as <dir>/<name>.csv (one flushed line per row, so a killed run keeps finished rows)
// and <dir>/<name>.h5 (one 1-D dataset per column, replaced atomically). A resumed run can
// continue the CSV of the killed one (TableMode::append) after dropping the rows it will repeat
// (drop_rows_from).
#pragma once

#include <chrono>
#include <cstddef>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

namespace granwave {

struct Column {
  std::string name; // no '/', ',', '"' or line breaks; unique within a table
  std::string unit; // SI, e.g. "Pa", "s", "1" for dimensionless
};

enum class TableMode {
  create, // start <name>.csv afresh (an existing one is replaced)
  append, // continue an existing <name>.csv with the same header, keeping its rows
};

class ResultsTable {
public:
  // Creates `directory` if needed and starts <name>.csv with the header `name [unit],...`.
  // With TableMode::append and an existing non-empty <name>.csv, the file is kept and its rows
  // are read back exactly (they count in rows() and go into the HDF5 file); new rows are appended
  // after them. An incomplete last line (a row cut off by a kill) is cut from the file. Without
  // such a file, append behaves like create.
  // `attributes` (scene text, git hash, ...) become string attributes on the HDF5 root.
  // The HDF5 file is also rewritten on append() once `hdf5_interval` has passed since its last
  // write, so a long run always has a recent one.
  // Throws std::invalid_argument for bad columns, std::runtime_error if the CSV cannot be written
  // or, in append mode, if the existing CSV has a different header or an unreadable row (the
  // message names the file; the file is left as it was).
  ResultsTable(std::filesystem::path directory, std::string name, std::vector<Column> columns,
               std::map<std::string, std::string> attributes, TableMode mode = TableMode::create,
               std::chrono::steady_clock::duration hdf5_interval = std::chrono::seconds(10));
  ResultsTable(const ResultsTable&) = delete;
  ResultsTable& operator=(const ResultsTable&) = delete;
  ~ResultsTable(); // close(), errors swallowed

  // Appends one row (one value per column, in column order) to the CSV and flushes it; rewrites
  // the HDF5 file when more than hdf5_interval has passed since its last write.
  // Throws std::invalid_argument if row.size() differs from the column count, std::logic_error
  // after close(), std::runtime_error on a write error.
  void append(const std::vector<double>& row);

  // Drops every row whose value in `column` is >= `first_dropped` (a resumed run repeats the
  // stages from the one it resumes, so their rows of the killed run must go) and replaces the
  // CSV and the HDF5 file atomically by the rows kept. Returns the number of rows dropped; with
  // none to drop the files are left as they are.
  // Throws std::invalid_argument for an unknown column, std::logic_error after close(),
  // std::runtime_error on a write error (the CSV then still holds all rows).
  std::size_t drop_rows_from(const std::string& column, double first_dropped);

  // Writes the HDF5 file with all rows (atomically) and closes the CSV. Idempotent.
  void close();

  const std::vector<Column>& columns() const { return columns_; }
  std::size_t rows() const { return rows_; }
  std::filesystem::path csv_path() const { return directory_ / (name_ + ".csv"); }
  std::filesystem::path hdf5_path() const { return directory_ / (name_ + ".h5"); }

private:
  std::string header() const;
  // Append mode: reads the rows of an existing CSV with `header`; false if there is none.
  bool continue_csv(const std::string& header);
  void write_hdf5() const;

  std::filesystem::path directory_;
  std::string name_;
  std::vector<Column> columns_;
  std::map<std::string, std::string> attributes_;
  std::vector<std::vector<double>> values_; // values_[column][row]
  std::size_t rows_ = 0;
  std::ofstream csv_;
  std::chrono::steady_clock::duration hdf5_interval_;
  std::chrono::steady_clock::time_point last_hdf5_write_;
  bool closed_ = false;
};

// The columns and rows of a table written by ResultsTable, read back from its CSV (a resumed
// command reading its own finished work). Throws std::runtime_error naming the file for a
// missing file, a header cell that is not `name [unit]`, a cell that is not a number or a row of
// another length.
struct ResultsData {
  std::vector<Column> columns;
  std::vector<std::vector<double>> rows;
  std::ptrdiff_t index(const std::string& name) const; // -1: no such column
};
ResultsData read_results_csv(const std::filesystem::path& file);

// Replaces `file` by `text` atomically: writes `<file>.tmp`, syncs it, renames it over `file`.
// Throws std::runtime_error naming the file on failure; the temporary file is removed.
void write_text_atomic(const std::filesystem::path& file, const std::string& text);

} // namespace granwave
