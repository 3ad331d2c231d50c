// GrainLearning's parameter tables, per-run text files and plain .npy arrays.
#include "calibration/grainlearning_format.hpp"

#include "src/results_writer.hpp"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace granwave::calibration {
namespace fs = std::filesystem;
namespace {

std::vector<std::string> words(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> out;
  for (std::string w; in >> w;)
    out.push_back(w);
  return out;
}

std::string number17(double v) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.17g", v); // reads back to the same double
  return buffer;
}

std::string numbered(const std::string& stem, std::size_t j, int digits) {
  std::string number = std::to_string(j);
  if (static_cast<int>(number.size()) < digits)
    number.insert(0, static_cast<std::size_t>(digits) - number.size(), '0');
  return stem + number;
}

// The value of `key` in a .npy header dictionary: the text after "'key':" up to the next
// top-level comma (a shape tuple keeps its commas).
std::string header_value(const std::string& header, const std::string& key, const fs::path& file) {
  const auto at = header.find("'" + key + "'");
  if (at == std::string::npos)
    throw std::runtime_error(file.string() + ": .npy header has no '" + key + "'");
  auto begin = header.find(':', at) + 1;
  while (begin < header.size() && header[begin] == ' ')
    ++begin;
  auto end = begin;
  int depth = 0;
  for (; end < header.size(); ++end) {
    if (header[end] == '(') ++depth;
    if (header[end] == ')') --depth;
    if (depth == 0 && (header[end] == ',' || header[end] == '}')) break;
  }
  if (header[begin] == '(') ++end; // keep the closing parenthesis
  return header.substr(begin, end - begin);
}

} // namespace

Eigen::Index GrainLearningTable::column(const std::string& name) const {
  for (std::size_t j = 0; j < names.size(); ++j)
    if (names[j] == name) return static_cast<Eigen::Index>(j);
  return -1;
}

bool is_grainlearning_table(const fs::path& file) {
  std::ifstream in(file);
  char c = 0;
  while (in.get(c))
    if (!std::isspace(static_cast<unsigned char>(c))) return c == '!';
  return false;
}

GrainLearningTable read_grainlearning_table(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error(file.string() + ": cannot be read");
  GrainLearningTable t;
  std::string line;
  std::vector<std::vector<double>> rows;
  std::size_t line_number = 0;
  Eigen::Index text = -1;
  while (std::getline(in, line)) {
    ++line_number;
    const auto w = words(line);
    if (w.empty()) continue;
    if (t.names.empty()) {
      if (w[0][0] != '!')
        throw std::runtime_error(file.string() + ": line " + std::to_string(line_number) +
                                 ": expected GrainLearning's '!' header (!OMP_NUM_THREADS "
                                 "description key names), got '" +
                                 w[0] + "'");
      t.names = w;
      t.names[0] = t.names[0].substr(1);
      if (t.names[0].empty()) t.names.erase(t.names.begin());
      text = t.column("description");
      continue;
    }
    if (w.size() != t.names.size())
      throw std::runtime_error(file.string() + ": line " + std::to_string(line_number) + " has " +
                               std::to_string(w.size()) + " values, the header has " +
                               std::to_string(t.names.size()));
    std::vector<double> row;
    for (std::size_t j = 0; j < w.size(); ++j) {
      if (static_cast<Eigen::Index>(j) == text) {
        t.descriptions.push_back(w[j]);
        row.push_back(std::numeric_limits<double>::quiet_NaN());
        continue;
      }
      char* end = nullptr;
      const double v = std::strtod(w[j].c_str(), &end);
      if (end == w[j].c_str() || *end != '\0')
        throw std::runtime_error(file.string() + ": line " + std::to_string(line_number) +
                                 ", column " + t.names[j] + ": non-numeric value '" + w[j] + "'");
      row.push_back(v);
    }
    rows.push_back(std::move(row));
  }
  if (t.names.empty()) throw std::runtime_error(file.string() + ": no '!' header line");
  t.values.resize(static_cast<Eigen::Index>(rows.size()),
                  static_cast<Eigen::Index>(t.names.size()));
  for (std::size_t i = 0; i < rows.size(); ++i)
    for (std::size_t j = 0; j < t.names.size(); ++j)
      t.values(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = rows[i][j];
  return t;
}

long sample_number(const std::string& description) {
  const auto at = description.rfind("Sample");
  if (at == std::string::npos) return -1;
  const std::string digits = description.substr(at + 6);
  if (digits.empty() || digits.find_first_not_of("0123456789") != std::string::npos) return -1;
  return std::stol(digits);
}

int sample_digits(std::size_t samples) {
  int digits = 1;
  for (std::size_t n = samples; n >= 10; n /= 10)
    ++digits;
  return digits;
}

NpyArray read_npy(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error(file.string() + ": cannot be read");
  char magic[8];
  if (!in.read(magic, 8) || std::memcmp(magic, "\x93NUMPY", 6) != 0)
    throw std::runtime_error(file.string() + ": not a .npy file (no \\x93NUMPY magic)");
  const int major = static_cast<unsigned char>(magic[6]);
  std::uint32_t header_length = 0;
  unsigned char length_bytes[4] = {0, 0, 0, 0};
  if (major == 1) {
    in.read(reinterpret_cast<char*>(length_bytes), 2);
    header_length = length_bytes[0] | (length_bytes[1] << 8);
  } else if (major == 2 || major == 3) {
    in.read(reinterpret_cast<char*>(length_bytes), 4);
    header_length = length_bytes[0] | (length_bytes[1] << 8) | (length_bytes[2] << 16) |
                    (static_cast<std::uint32_t>(length_bytes[3]) << 24);
  } else {
    throw std::runtime_error(file.string() + ": .npy format version " + std::to_string(major) +
                             " (valid: 1, 2, 3)");
  }
  std::string header(header_length, '\0');
  if (!in.read(header.data(), header_length))
    throw std::runtime_error(file.string() + ": truncated .npy header");
  std::string descr = header_value(header, "descr", file);
  descr = descr.substr(1, descr.size() - 2); // strip the quotes
  if (descr == "|O")
    throw std::runtime_error(
        file.string() + ": a pickled Python object (dtype |O), not a plain array: convert it with "
                        "calibration/grainlearning_convert.py");
  const bool fortran = header_value(header, "fortran_order", file) == "True";
  NpyArray a;
  const std::string shape = header_value(header, "shape", file);
  std::size_t count = 1;
  for (const auto& w : words([&] {
         std::string s = shape;
         for (char& c : s)
           if (c == '(' || c == ')' || c == ',') c = ' ';
         return s;
       }())) {
    a.shape.push_back(std::stoul(w));
    count *= a.shape.back();
  }
  if (descr.size() < 3 || (descr[0] != '<' && descr[0] != '|'))
    throw std::runtime_error(file.string() + ": dtype '" + descr +
                             "' (valid: little-endian <f8, <f4, <i8, <i4)");
  const std::string kind = descr.substr(1);
  const std::size_t width = kind == "f8" || kind == "i8" ? 8 : kind == "f4" || kind == "i4" ? 4 : 0;
  if (width == 0)
    throw std::runtime_error(file.string() + ": dtype '" + descr + "' (valid: <f8, <f4, <i8, <i4)");
  std::vector<char> raw(count * width);
  if (!in.read(raw.data(), static_cast<std::streamsize>(raw.size())))
    throw std::runtime_error(file.string() + ": truncated .npy data (" + std::to_string(count) +
                             " values expected)");
  std::vector<double> flat(count);
  for (std::size_t i = 0; i < count; ++i) {
    const char* p = raw.data() + i * width;
    if (kind == "f8") {
      double v;
      std::memcpy(&v, p, 8);
      flat[i] = v;
    } else if (kind == "f4") {
      float v;
      std::memcpy(&v, p, 4);
      flat[i] = v;
    } else if (kind == "i8") {
      std::int64_t v;
      std::memcpy(&v, p, 8);
      flat[i] = static_cast<double>(v);
    } else {
      std::int32_t v;
      std::memcpy(&v, p, 4);
      flat[i] = v;
    }
  }
  if (!fortran || a.shape.size() < 2) {
    a.values = std::move(flat);
    return a;
  }
  // Fortran order: the first index runs fastest. Reorder into C order.
  a.values.resize(count);
  std::vector<std::size_t> index(a.shape.size(), 0);
  for (std::size_t f = 0; f < count; ++f) {
    std::size_t c = 0;
    for (std::size_t k = 0; k < a.shape.size(); ++k)
      c = c * a.shape[k] + index[k];
    a.values[c] = flat[f];
    for (std::size_t k = 0; k < index.size() && ++index[k] == a.shape[k]; ++k)
      index[k] = 0;
  }
  return a;
}

void write_npy(const fs::path& file, const std::vector<std::size_t>& shape,
               const std::vector<double>& values) {
  std::string dims; // Python's tuple: (a,) or (a, b, c)
  for (std::size_t k = 0; k < shape.size(); ++k)
    dims += (k ? ", " : "") + std::to_string(shape[k]);
  if (shape.size() == 1) dims += ',';
  std::string header = "{'descr': '<f8', 'fortran_order': False, 'shape': (" + dims + "), }";
  // Magic (6) + version (2) + length (2) + header + '\n' padded to a multiple of 64 bytes.
  while ((10 + header.size() + 1) % 64 != 0)
    header += ' ';
  header += '\n';
  std::string out("\x93NUMPY\x01\x00", 8);
  out += static_cast<char>(header.size() & 0xff);
  out += static_cast<char>((header.size() >> 8) & 0xff);
  out += header;
  const std::size_t start = out.size();
  out.resize(start + values.size() * 8);
  for (std::size_t i = 0; i < values.size(); ++i)
    std::memcpy(out.data() + start + 8 * i, &values[i], 8);
  fs::create_directories(file.parent_path());
  write_text_atomic(file, out);
}

void write_grainlearning_table(const fs::path& file, const std::string& sim_name,
                               std::size_t iteration, const std::vector<std::string>& names,
                               const std::vector<double>& factors, const Eigen::MatrixXd& samples) {
  const auto n = static_cast<std::size_t>(samples.rows());
  const int digits = sample_digits(n);
  const std::string stem = sim_name + "_Iter" + std::to_string(iteration) + "_Sample";
  std::ostringstream table;
  table << "!OMP_NUM_THREADS description key"; // its header, trailing space included
  for (const auto& name : names)
    table << ' ' << name;
  table << " \n";
  for (std::size_t j = 0; j < n; ++j) {
    std::string key = std::to_string(j);
    key.insert(0, key.size() < 9 ? 9 - key.size() : 0, ' '); // GrainLearning's f'{j:9d}'
    table << " 1 " << numbered(stem, j, digits) << ' ' << key;
    for (std::size_t p = 0; p < names.size(); ++p) {
      char v[40];
      std::snprintf(v, sizeof v, " %25.16e",
                    samples(static_cast<Eigen::Index>(j), static_cast<Eigen::Index>(p)) /
                        factors[p]);
      table << v;
    }
    table << " \n";
  }
  if (!file.parent_path().empty()) fs::create_directories(file.parent_path());
  write_text_atomic(file, table.str());
}

void write_grainlearning_ensemble(const fs::path& dir, const GrainLearningEnsemble& e) {
  const std::size_t n = static_cast<std::size_t>(e.parameters.rows());
  const std::size_t d = e.parameter_names.size();
  const int digits = sample_digits(n);
  const std::string stem = e.sim_name + "_Iter" + std::to_string(e.iteration) + "_Sample";
  fs::create_directories(dir);
  write_grainlearning_table(
      dir / (e.sim_name + "_Iter" + std::to_string(e.iteration) + "_Samples.txt"), e.sim_name,
      e.iteration, e.parameter_names, e.parameter_factors, e.parameters);

  const auto t_count = static_cast<std::size_t>(e.control.size());
  const std::size_t k_count = e.observable_names.size();
  std::vector<double> ensemble(n * k_count * t_count, std::numeric_limits<double>::quiet_NaN());
  for (std::size_t j = 0; j < n; ++j) {
    const Eigen::MatrixXd& y = e.observables[j];
    if (y.rows() != static_cast<Eigen::Index>(t_count) ||
        y.cols() != static_cast<Eigen::Index>(k_count))
      continue;
    std::ostringstream sim, param;
    sim << "# " << e.control_name;
    for (const auto& name : e.observable_names)
      sim << ' ' << name;
    sim << '\n';
    for (std::size_t t = 0; t < t_count; ++t) {
      sim << number17(e.control(static_cast<Eigen::Index>(t)));
      for (std::size_t k = 0; k < k_count; ++k) {
        const double v =
            y(static_cast<Eigen::Index>(t), static_cast<Eigen::Index>(k)) / e.observable_scales[k];
        sim << ' ' << number17(v);
        ensemble[(j * k_count + k) * t_count + t] = v;
      }
      sim << '\n';
    }
    param << "#";
    for (const auto& name : e.parameter_names)
      param << ' ' << name;
    param << '\n';
    for (std::size_t p = 0; p < d; ++p)
      param << (p ? " " : "")
            << number17(e.parameters(static_cast<Eigen::Index>(j), static_cast<Eigen::Index>(p)) /
                        e.parameter_factors[p]);
    param << '\n';
    write_text_atomic(dir / (numbered(stem, j, digits) + "_sim.txt"), sim.str());
    write_text_atomic(dir / (numbered(stem, j, digits) + "_param.txt"), param.str());
  }
  write_npy(dir / (e.sim_name + "_Iter" + std::to_string(e.iteration) + "_sim.npy"),
            {n, k_count, t_count}, ensemble);
}

} // namespace granwave::calibration
