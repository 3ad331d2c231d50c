// Results table: CSV header with units and exact decimal round trip, HDF5 datasets equal to the
// appended rows (read with the HDF5 C API), row-size checks, atomic text files.
#include "src/hdf5_support.hpp"
#include "src/results_writer.hpp"
#include "tests/temporary_files.hpp"

#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <gtest/gtest.h>
#include <hdf5.h>
#include <iterator>
#include <limits>
#include <numbers>
#include <sstream>
#include <string>
#include <unistd.h>

namespace granwave {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> read_lines(const fs::path& file) {
  std::ifstream in(file);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);)
    lines.push_back(line);
  return lines;
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream stream(line);
  for (std::string cell; std::getline(stream, cell, ',');)
    cells.push_back(cell);
  return cells;
}

std::string read_string_attribute(hid_t object, const char* name) {
  const hid_t attribute = H5Aopen(object, name, H5P_DEFAULT);
  EXPECT_GE(attribute, 0) << name;
  const hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, H5T_VARIABLE);
  H5Tset_cset(type, H5T_CSET_UTF8);
  char* text = nullptr;
  EXPECT_GE(H5Aread(attribute, type, &text), 0) << name;
  std::string value = text != nullptr ? text : "";
  H5free_memory(text);
  H5Tclose(type);
  H5Aclose(attribute);
  return value;
}

std::vector<double> read_column(hid_t file, const char* name) {
  const hid_t set = H5Dopen2(file, name, H5P_DEFAULT);
  EXPECT_GE(set, 0) << name;
  const hid_t space = H5Dget_space(set);
  EXPECT_EQ(H5Sget_simple_extent_ndims(space), 1) << name;
  hsize_t rows = 0;
  H5Sget_simple_extent_dims(space, &rows, nullptr);
  std::vector<double> values(rows);
  if (rows > 0) {
    EXPECT_GE(H5Dread(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()), 0);
  }
  H5Sclose(space);
  H5Dclose(set);
  return values;
}

class ResultsTableTest : public ::testing::Test {
protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("granwave_test_results_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

const std::vector<Column> columns = {{"time", "s"}, {"stress_zz", "Pa"}, {"solid_fraction", "1"}};

// Rows whose decimal form needs all 17 digits; normal magnitudes only, since std::stod reports
// subnormal results as out of range (those are covered through HDF5 below).
std::vector<std::vector<double>> rows_to_write() {
  using L = std::numeric_limits<double>;
  return {{0.0, -0.0, 0.1},
          {1.0 / 3.0, -2.0 / 3.0 * 1e-300, std::numbers::pi},
          {L::max(), -L::min(), std::nextafter(1.0, 2.0)},
          {123456789.123456789, 6.02214076e23, 1e-5}};
}

TEST_F(ResultsTableTest, CsvHeaderHasUnitsAndValuesRoundTripExactly) {
  const auto rows = rows_to_write();
  {
    ResultsTable table(dir_, "results", columns, {});
    for (const auto& row : rows)
      table.append(row);
    EXPECT_EQ(table.rows(), rows.size());
  }
  const auto lines = read_lines(dir_ / "results.csv");
  ASSERT_EQ(lines.size(), rows.size() + 1);
  EXPECT_EQ(lines[0], "time [s],stress_zz [Pa],solid_fraction [1]");
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const auto cells = split(lines[r + 1]);
    ASSERT_EQ(cells.size(), columns.size());
    for (std::size_t c = 0; c < cells.size(); ++c) {
      const double value = std::stod(cells[c]);
      EXPECT_EQ(std::bit_cast<std::uint64_t>(value), std::bit_cast<std::uint64_t>(rows[r][c]))
          << cells[c];
    }
  }
}

TEST_F(ResultsTableTest, Hdf5DatasetsEqualTheRows) {
  using L = std::numeric_limits<double>;
  const std::vector<std::vector<double>> rows = {
      {0.0, L::denorm_min(), -L::infinity()}, {1.5, -L::min() / 7.0, 0.25}, {3.0, 1e300, -0.0}};
  const std::map<std::string, std::string> attributes = {{"scene_text", "name: test\nseed: 1\n"},
                                                         {"git_hash", "abcdef012345"}};
  {
    ResultsTable table(dir_, "series", columns, attributes);
    for (const auto& row : rows)
      table.append(row);
    table.close();
    table.close(); // idempotent
    EXPECT_THROW(table.append(rows[0]), std::logic_error);
  }
  EXPECT_FALSE(has_temporary(dir_, "series.h5"));

  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  const hid_t file = H5Fopen((dir_ / "series.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  for (std::size_t c = 0; c < columns.size(); ++c) {
    const std::vector<double> values = read_column(file, columns[c].name.c_str());
    ASSERT_EQ(values.size(), rows.size());
    for (std::size_t r = 0; r < rows.size(); ++r) {
      EXPECT_EQ(std::bit_cast<std::uint64_t>(values[r]), std::bit_cast<std::uint64_t>(rows[r][c]));
    }
    const hid_t set = H5Dopen2(file, columns[c].name.c_str(), H5P_DEFAULT);
    EXPECT_EQ(read_string_attribute(set, "unit"), columns[c].unit);
    H5Dclose(set);
  }
  for (const auto& [key, value] : attributes) {
    EXPECT_EQ(read_string_attribute(file, key.c_str()), value);
  }
  // Column order as a 1-D string attribute.
  const hid_t order = H5Aopen(file, "columns", H5P_DEFAULT);
  const hid_t space = H5Aget_space(order);
  EXPECT_EQ(H5Sget_simple_extent_npoints(space), static_cast<hssize_t>(columns.size()));
  const hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, H5T_VARIABLE);
  H5Tset_cset(type, H5T_CSET_UTF8);
  std::vector<char*> names(columns.size());
  ASSERT_GE(H5Aread(order, type, names.data()), 0);
  for (std::size_t c = 0; c < columns.size(); ++c)
    EXPECT_EQ(names[c], columns[c].name);
  H5Dvlen_reclaim(type, space, H5P_DEFAULT, names.data());
  H5Tclose(type);
  H5Sclose(space);
  H5Aclose(order);
  H5Fclose(file);
}

TEST_F(ResultsTableTest, MismatchedRowThrowsAndIsNotWritten) {
  ResultsTable table(dir_, "results", columns, {});
  EXPECT_THROW(table.append({1.0, 2.0}), std::invalid_argument);
  EXPECT_THROW(table.append({1.0, 2.0, 3.0, 4.0}), std::invalid_argument);
  EXPECT_EQ(table.rows(), 0u);
  table.append({1.0, 2.0, 3.0});
  EXPECT_EQ(table.rows(), 1u);
  EXPECT_EQ(read_lines(table.csv_path()).size(), 2u);
}

TEST_F(ResultsTableTest, RowsAreOnDiskBeforeClose) {
  // What a killed run leaves: the CSV holds every appended row, the HDF5 is not yet written.
  ResultsTable table(dir_, "results", columns, {});
  table.append({1.0, 2.0, 3.0});
  table.append({4.0, 5.0, 6.0});
  const auto lines = read_lines(dir_ / "results.csv");
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[2], "4,5,6");
  EXPECT_FALSE(fs::exists(dir_ / "results.h5"));
}

TEST_F(ResultsTableTest, Hdf5IsRewrittenDuringTheRunAfterTheInterval) {
  ResultsTable table(dir_, "results", columns, {}, TableMode::create, std::chrono::seconds(0));
  table.append({1.0, 2.0, 3.0});
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  hid_t file = H5Fopen((dir_ / "results.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  EXPECT_EQ(read_column(file, "stress_zz"), std::vector<double>{2.0});
  H5Fclose(file);
  table.append({4.0, 5.0, 6.0});
  file = H5Fopen((dir_ / "results.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  EXPECT_EQ(read_column(file, "stress_zz"), (std::vector<double>{2.0, 5.0}));
  H5Fclose(file);
  EXPECT_FALSE(has_temporary(dir_, "results.h5"));
}

TEST_F(ResultsTableTest, EmptyTableWritesZeroLengthDatasets) {
  { ResultsTable table(dir_, "empty", columns, {}); }
  EXPECT_EQ(read_lines(dir_ / "empty.csv").size(), 1u);
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  const hid_t file = H5Fopen((dir_ / "empty.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  EXPECT_TRUE(read_column(file, "time").empty());
  H5Fclose(file);
}

TEST_F(ResultsTableTest, BadColumnsAreRejected) {
  EXPECT_THROW(ResultsTable(dir_, "t", {}, {}), std::invalid_argument);
  EXPECT_THROW(ResultsTable(dir_, "t", {{"a", "s"}, {"a", "m"}}, {}), std::invalid_argument);
  EXPECT_THROW(ResultsTable(dir_, "t", {{"a/b", "s"}}, {}), std::invalid_argument);
  EXPECT_THROW(ResultsTable(dir_, "t", {{"a,b", "s"}}, {}), std::invalid_argument);
  EXPECT_THROW(ResultsTable(dir_, "t", {{"a", "s"}}, {{"columns", "x"}}), std::invalid_argument);
}

std::string read_all(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// Parses one CSV cell exactly (std::stod would reject subnormals).
double exact_cell(const std::string& cell) {
  double value = 0.0;
  const auto result = std::from_chars(cell.data(), cell.data() + cell.size(), value);
  EXPECT_TRUE(result.ec == std::errc() && result.ptr == cell.data() + cell.size()) << cell;
  return value;
}

TEST_F(ResultsTableTest, AppendModeContinuesTheCsvOfAKilledRun) {
  using L = std::numeric_limits<double>;
  const std::vector<std::vector<double>> first = {{0.0, L::denorm_min(), -L::infinity()},
                                                  {1.0 / 3.0, -L::min() / 7.0, -0.0},
                                                  {std::numbers::pi, 1e300, L::max()}};
  const std::vector<std::vector<double>> second = {{4.0, 6.02214076e23, 0.1},
                                                   {5.0, -2.0 / 3.0 * 1e-300, L::infinity()}};
  {
    // The killed run: its destructor is all that runs after the last append.
    ResultsTable table(dir_, "series", columns, {});
    for (const auto& row : first)
      table.append(row);
  }
  const std::string before = read_all(dir_ / "series.csv");
  {
    ResultsTable table(dir_, "series", columns, {{"git_hash", "abc"}}, TableMode::append);
    EXPECT_EQ(table.rows(), first.size());
    for (const auto& row : second)
      table.append(row);
    EXPECT_EQ(table.rows(), first.size() + second.size());
    table.close();
  }
  std::vector<std::vector<double>> all = first;
  all.insert(all.end(), second.begin(), second.end());

  // The old rows are kept byte for byte, the new ones follow.
  const std::string after = read_all(dir_ / "series.csv");
  EXPECT_EQ(after.substr(0, before.size()), before);
  const auto lines = read_lines(dir_ / "series.csv");
  ASSERT_EQ(lines.size(), all.size() + 1);
  EXPECT_EQ(lines[0], "time [s],stress_zz [Pa],solid_fraction [1]");
  for (std::size_t r = 0; r < all.size(); ++r) {
    const auto cells = split(lines[r + 1]);
    ASSERT_EQ(cells.size(), columns.size());
    for (std::size_t c = 0; c < cells.size(); ++c) {
      EXPECT_EQ(std::bit_cast<std::uint64_t>(exact_cell(cells[c])),
                std::bit_cast<std::uint64_t>(all[r][c]))
          << "row " << r << " column " << c;
    }
  }

  // The HDF5 file holds all five rows, the re-read ones bit for bit.
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  const hid_t file = H5Fopen((dir_ / "series.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  for (std::size_t c = 0; c < columns.size(); ++c) {
    const std::vector<double> values = read_column(file, columns[c].name.c_str());
    ASSERT_EQ(values.size(), all.size());
    for (std::size_t r = 0; r < all.size(); ++r) {
      EXPECT_EQ(std::bit_cast<std::uint64_t>(values[r]), std::bit_cast<std::uint64_t>(all[r][c]))
          << "row " << r << " column " << c;
    }
  }
  EXPECT_EQ(read_string_attribute(file, "git_hash"), "abc");
  H5Fclose(file);
}

// `granwave run --resume` at stage k: the killed run wrote rows of stage k (one cut off by the
// kill); the resumed run drops every row of stage >= k before it runs stage k again. The files
// must equal those of the uninterrupted run, byte for byte (CSV) and bit for bit (HDF5).
TEST_F(ResultsTableTest, ResumeDropsTheRowsOfTheRepeatedStages) {
  const std::vector<Column> staged = {{"stage_index", "1"}, {"time", "s"}, {"p", "Pa"}};
  const std::vector<std::vector<double>> stage0 = {{0.0, 1.0, 5.0e6}, {0.0, 2.0, 5.1e6}};
  const std::vector<std::vector<double>> stage1 = {{1.0, 3.0, 6.0e6}, {1.0, 4.0, 6.5e6}};
  const std::vector<std::vector<double>> stage2 = {{2.0, 5.0, 7.0e6}};
  const fs::path clean = dir_ / "clean";
  {
    ResultsTable table(clean, "series", staged, {});
    for (const auto* rows : {&stage0, &stage1, &stage2})
      for (const auto& row : *rows)
        table.append(row);
  }
  {
    // Killed during stage 1, after its first row and in the middle of a second one.
    ResultsTable table(dir_, "series", staged, {});
    for (const auto& row : stage0)
      table.append(row);
    table.append(stage1[0]);
  }
  std::ofstream(dir_ / "series.csv", std::ios::app) << "1,3.5,";
  {
    ResultsTable table(dir_, "series", staged, {}, TableMode::append);
    EXPECT_EQ(table.rows(), stage0.size() + 1);
    EXPECT_EQ(table.drop_rows_from("stage_index", 1.0), 1u);
    EXPECT_EQ(table.rows(), stage0.size());
    // Dropped before anything is appended: the CSV on disk holds stage 0 only.
    EXPECT_EQ(read_lines(dir_ / "series.csv").size(), 1 + stage0.size());
    EXPECT_EQ(table.drop_rows_from("stage_index", 1.0), 0u);
    EXPECT_THROW(table.drop_rows_from("branch", 1.0), std::invalid_argument);
    for (const auto* rows : {&stage1, &stage2})
      for (const auto& row : *rows)
        table.append(row);
  }
  EXPECT_EQ(read_all(dir_ / "series.csv"), read_all(clean / "series.csv"));
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  const hid_t resumed = H5Fopen((dir_ / "series.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  const hid_t reference = H5Fopen((clean / "series.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(resumed, 0);
  ASSERT_GE(reference, 0);
  for (const Column& column : staged) {
    const std::vector<double> got = read_column(resumed, column.name.c_str());
    ASSERT_EQ(got.size(), stage0.size() + stage1.size() + stage2.size()) << column.name;
    EXPECT_EQ(got, read_column(reference, column.name.c_str())) << column.name;
  }
  H5Fclose(resumed);
  H5Fclose(reference);
}

TEST_F(ResultsTableTest, AppendModeWithAnotherHeaderThrowsAndKeepsTheFile) {
  {
    ResultsTable table(dir_, "series", columns, {});
    table.append({1.0, 2.0, 3.0});
  }
  const std::string before = read_all(dir_ / "series.csv");
  const std::vector<Column> other = {{"time", "s"}, {"stress_zz", "kPa"}, {"solid_fraction", "1"}};
  try {
    ResultsTable table(dir_, "series", other, {}, TableMode::append);
    FAIL() << "no exception";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find((dir_ / "series.csv").string()), std::string::npos)
        << error.what();
  }
  EXPECT_EQ(read_all(dir_ / "series.csv"), before);
}

TEST_F(ResultsTableTest, AppendModeWithoutACsvCreatesIt) {
  {
    ResultsTable table(dir_, "series", columns, {}, TableMode::append);
    EXPECT_EQ(table.rows(), 0u);
    table.append({1.0, 2.0, 3.0});
  }
  const auto lines = read_lines(dir_ / "series.csv");
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0], "time [s],stress_zz [Pa],solid_fraction [1]");
  EXPECT_EQ(lines[1], "1,2,3");
}

TEST_F(ResultsTableTest, AppendModeCutsARowCutOffByTheKill) {
  {
    ResultsTable table(dir_, "series", columns, {});
    table.append({1.0, 2.0, 3.0});
  }
  std::ofstream(dir_ / "series.csv", std::ios::app) << "4,5"; // no line end: cut off
  {
    ResultsTable table(dir_, "series", columns, {}, TableMode::append);
    EXPECT_EQ(table.rows(), 1u);
    table.append({7.0, 8.0, 9.0});
  }
  const auto lines = read_lines(dir_ / "series.csv");
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[1], "1,2,3");
  EXPECT_EQ(lines[2], "7,8,9");
}

TEST_F(ResultsTableTest, AppendModeRejectsABadRow) {
  fs::create_directories(dir_);
  for (const char* row : {"1,2\n", "1,2,3,4\n", "1,x,3\n", "1,2,3 \n", "\n"}) {
    std::ofstream(dir_ / "series.csv", std::ios::trunc)
        << "time [s],stress_zz [Pa],solid_fraction [1]\n1,2,3\n"
        << row;
    EXPECT_THROW(ResultsTable(dir_, "series", columns, {}, TableMode::append), std::runtime_error)
        << row;
  }
}

TEST_F(ResultsTableTest, WriteTextAtomicReplacesAndCleansUp) {
  fs::create_directories(dir_);
  const fs::path file = dir_ / "note.txt";
  write_text_atomic(file, "first\n");
  write_text_atomic(file, "second\n");
  EXPECT_EQ(read_lines(file), std::vector<std::string>{"second"});
  EXPECT_FALSE(has_temporary(dir_, "note.txt"));

  const fs::path missing = dir_ / "no" / "such" / "note.txt";
  try {
    write_text_atomic(missing, "x");
    FAIL() << "no exception";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find(missing.string()), std::string::npos);
  }
  const fs::path blocked = dir_ / "blocked";
  fs::create_directories(blocked / "inside");
  EXPECT_THROW(write_text_atomic(blocked, "x"), std::runtime_error);
  EXPECT_FALSE(has_temporary(dir_, "blocked"));
}

} // namespace
} // namespace granwave

// The XDMF sidecars (checkpoints, pictures) put file names in XML attributes: each of the five
// characters XML reserves must come out as its entity, everything else unchanged.
TEST(XmlEscape, ReservedCharactersBecomeEntities) {
  EXPECT_EQ(granwave::hdf5::xml_escape("a&b<c>d\"e'f g.h5"),
            "a&amp;b&lt;c&gt;d&quot;e&apos;f g.h5");
  EXPECT_EQ(granwave::hdf5::xml_escape(""), "");
}
