#include "control_points.hpp"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace surfctl::scenario_detail {

namespace {

constexpr const char* kField = "surface.control_points_file";

ControlGrid fromFlatRows(const std::vector<std::vector<double>>& rows) {
  ControlGrid g;
  for (const std::vector<double>& r : rows) {
    g.emplace_back();
    for (std::size_t k = 0; k + 2 < r.size(); k += 3) g.back().emplace_back(r[k], r[k + 1], r[k + 2]);
  }
  return g;
}

ControlGrid readNpy(const Context& c, const std::string& path, const std::string& shown) {
  std::ifstream in(path, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string bad = "got \"" + shown + "\": ";
  if (bytes.size() < 10 || bytes.compare(0, 6, "\x93NUMPY") != 0) c.fail(kField, bad + "not a .npy file");
  const int major = static_cast<unsigned char>(bytes[6]);
  std::size_t header_len = 0, header_start = 0;
  if (major == 1) {
    header_len = static_cast<unsigned char>(bytes[8]) | (static_cast<std::size_t>(static_cast<unsigned char>(bytes[9])) << 8);
    header_start = 10;
  } else {
    if (bytes.size() < 12) c.fail(kField, bad + "not a .npy file");
    for (int i = 3; i >= 0; --i) header_len = (header_len << 8) | static_cast<unsigned char>(bytes[8 + static_cast<std::size_t>(i)]);
    header_start = 12;
  }
  if (bytes.size() < header_start + header_len) c.fail(kField, bad + "not a .npy file");
  const std::string header = bytes.substr(header_start, header_len);
  const auto value_of = [&](const std::string& key) {
    const std::size_t k = header.find("'" + key + "'");
    if (k == std::string::npos) c.fail(kField, bad + "not a .npy file");
    const std::size_t colon = header.find(':', k);
    std::size_t end = header.find_first_of(",}", colon + 1);
    if (key == "shape") end = header.find(')', colon) + 1;
    std::string v = header.substr(colon + 1, end - colon - 1);
    v.erase(0, v.find_first_not_of(' '));
    v.erase(v.find_last_not_of(' ') + 1);
    return v;
  };
  const std::string descr = value_of("descr"), fortran = value_of("fortran_order"), shape = value_of("shape");
  std::vector<long long> dims;
  {
    std::string inner = shape.substr(1, shape.size() - 2);
    std::stringstream ss(inner);
    std::string item;
    while (std::getline(ss, item, ',')) {
      if (item.find_first_not_of(' ') == std::string::npos) continue;
      dims.push_back(std::stoll(item));
    }
  }
  std::string shape_text = "(";
  for (std::size_t i = 0; i < dims.size(); ++i) shape_text += (i ? ", " : "") + std::to_string(dims[i]);
  shape_text += dims.size() == 1 ? ",)" : ")";
  if (descr != "'<f8'" || fortran != "False" || dims.size() != 3 || dims[2] != 3) {
    c.fail(kField, bad + "an array of dtype " + descr + " and shape " + shape_text + (fortran == "True" ? " (Fortran order)" : "") +
                       ", expected a C-order float64 ('<f8') array of shape (rows, cols, 3)");
  }
  const std::size_t count = static_cast<std::size_t>(dims[0] * dims[1] * 3);
  const std::size_t data_start = header_start + header_len;
  if (bytes.size() - data_start < count * 8) c.fail(kField, bad + "the file is shorter than its header says");
  std::vector<std::vector<double>> rows(static_cast<std::size_t>(dims[0]));
  for (std::size_t r = 0; r < rows.size(); ++r) {
    rows[r].resize(static_cast<std::size_t>(dims[1] * 3));
    std::memcpy(rows[r].data(), bytes.data() + data_start + r * rows[r].size() * 8, rows[r].size() * 8);
  }
  return fromFlatRows(rows);
}

ControlGrid readCsv(const Context& c, const std::string& path, const std::string& shown) {
  std::ifstream in(path);
  std::string line;
  std::vector<std::vector<double>> rows;
  for (int number = 1; std::getline(in, line); ++number) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::size_t first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line[first] == '#') continue;
    std::vector<double> row;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) {
      const std::size_t a = cell.find_first_not_of(" \t"), b = cell.find_last_not_of(" \t");
      const std::string text = a == std::string::npos ? "" : cell.substr(a, b - a + 1);
      char* end = nullptr;
      const double v = std::strtod(text.c_str(), &end);
      if (text.empty() || end != text.c_str() + text.size()) {
        c.fail(kField, "got \"" + shown + "\": line " + std::to_string(number) + ": '" + text + "' is not a number");
      }
      row.push_back(v);
    }
    if (row.size() % 3 != 0) {
      c.fail(kField, "got \"" + shown + "\": line " + std::to_string(number) + " has " + std::to_string(row.size()) +
                         " numbers, expected x, y, z for each point of the row (a multiple of 3)");
    }
    rows.push_back(row);
  }
  return fromFlatRows(rows);
}

}  // namespace

ControlGrid controlPointsFromToml(const Context& c, const toml::node& node) {
  const std::string path = "surface.control_points";
  const toml::array* rows = node.as_array();
  if (rows == nullptr) {
    c.fail(path, "got " + describe(node) + " (" + typeName(node) + "), expected an array of rows of [x, y, z] points");
  }
  ControlGrid g;
  for (std::size_t r = 0; r < rows->size(); ++r) {
    const std::string row_path = path + "[" + std::to_string(r) + "]";
    const toml::array* row = (*rows)[r].as_array();
    if (row == nullptr) {
      c.fail(row_path, "got " + describe((*rows)[r]) + " (" + typeName((*rows)[r]) + "), expected an array of [x, y, z] points");
    }
    g.emplace_back();
    for (std::size_t k = 0; k < row->size(); ++k) {
      g.back().push_back(Eigen::Vector3d(vector(c, row_path + "[" + std::to_string(k) + "]", (*row)[k], 3)));
    }
  }
  return g;
}

ControlGrid controlPointsFromFile(const Context& c, const std::string& path, const std::string& shown) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) c.fail(kField, "got \"" + shown + "\": no such file");
  const std::string ext = fs::path(path).extension().string();
  if (ext == ".npy") return readNpy(c, path, shown);
  if (ext == ".csv") return readCsv(c, path, shown);
  c.fail(kField, "got \"" + shown + "\": expected a .npy or .csv file");
}

}  // namespace surfctl::scenario_detail
