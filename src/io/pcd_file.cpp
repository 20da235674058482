/** @brief Minimal PCD reader/writer (the subset used by LiDAR drivers and our tools). */
#include <ins_ndt_fdie/pcd_file.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

namespace ins_ndt_fdie {
namespace {

struct PcdField {
  std::string name;
  int size = 4;
  char type = 'F';
  int offset = 0;
};

struct PcdHeader {
  std::vector<PcdField> fields;
  size_t points = 0;
  std::string data;
  int point_step = 0;
};

double readValue(const char* p, const PcdField& f) {
  if (f.type == 'F' && f.size == 4) {
    float v;
    std::memcpy(&v, p, 4);
    return v;
  }
  if (f.type == 'F' && f.size == 8) {
    double v;
    std::memcpy(&v, p, 8);
    return v;
  }
  if (f.type == 'U' && f.size == 1) return static_cast<uint8_t>(*p);
  if (f.type == 'U' && f.size == 2) {
    uint16_t v;
    std::memcpy(&v, p, 2);
    return v;
  }
  if (f.type == 'U' && f.size == 4) {
    uint32_t v;
    std::memcpy(&v, p, 4);
    return v;
  }
  if (f.type == 'I' && f.size == 1) return static_cast<int8_t>(*p);
  if (f.type == 'I' && f.size == 2) {
    int16_t v;
    std::memcpy(&v, p, 2);
    return v;
  }
  if (f.type == 'I' && f.size == 4) {
    int32_t v;
    std::memcpy(&v, p, 4);
    return v;
  }
  return std::nan("");
}

PcdHeader readHeader(std::istream& in, const std::string& path) {
  PcdHeader h;
  std::vector<int> sizes, counts;
  std::vector<char> types;
  std::string line;
  while (h.data.empty() && std::getline(in, line)) {
    std::istringstream s(line);
    std::string key;
    s >> key;
    if (key == "FIELDS") {
      for (std::string name; s >> name;) h.fields.push_back({name});
    } else if (key == "SIZE") {
      for (int v; s >> v;) sizes.push_back(v);
    } else if (key == "TYPE") {
      for (char v; s >> v;) types.push_back(v);
    } else if (key == "COUNT") {
      for (int v; s >> v;) counts.push_back(v);
    } else if (key == "POINTS") {
      s >> h.points;
    } else if (key == "DATA") {
      s >> h.data;
    }
  }
  if (h.data.empty() || h.fields.empty() || sizes.size() != h.fields.size() ||
      types.size() != h.fields.size())
    throw std::runtime_error(path + ": not a PCD file (header incomplete)");
  for (size_t i = 0; i < h.fields.size(); ++i) {
    h.fields[i].size = sizes[i];
    h.fields[i].type = types[i];
    h.fields[i].offset = h.point_step;
    h.point_step += sizes[i] * (i < counts.size() ? counts[i] : 1);
  }
  return h;
}

}  // namespace

LidarScan readPcdFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open the PCD file");
  const PcdHeader h = readHeader(in, path);
  if (h.data != "ascii" && h.data != "binary")
    throw std::runtime_error(path + ": PCD DATA '" + h.data + "' is not supported (ascii, binary)");
  std::map<std::string, const PcdField*> by_name;
  for (const auto& f : h.fields) by_name[f.name] = &f;
  if (!by_name.count("x") || !by_name.count("y") || !by_name.count("z"))
    throw std::runtime_error(path + ": PCD has no x/y/z fields");
  LidarScan scan;
  scan.has_point_time = by_name.count("time") > 0;
  std::vector<char> record(h.point_step);
  std::vector<double> values(h.fields.size());
  for (size_t i = 0; i < h.points; ++i) {
    if (h.data == "binary") {
      if (!in.read(record.data(), h.point_step))
        throw std::runtime_error(path + ": PCD data truncated");
      for (size_t k = 0; k < h.fields.size(); ++k)
        values[k] = readValue(record.data() + h.fields[k].offset, h.fields[k]);
    } else {
      for (size_t k = 0; k < h.fields.size(); ++k)
        if (!(in >> values[k])) throw std::runtime_error(path + ": PCD data truncated");
    }
    auto value = [&](const char* name) {
      for (size_t k = 0; k < h.fields.size(); ++k)
        if (h.fields[k].name == name) return values[k];
      return 0.0;
    };
    LidarPoint p;
    p.x = value("x"), p.y = value("y"), p.z = value("z");
    p.intensity = value("intensity");
    p.ring = static_cast<uint16_t>(value("ring"));
    p.time_offset_s = value("time");
    if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z)) scan.points.push_back(p);
  }
  return scan;
}

void writePcdFile(const std::string& path, const std::vector<LidarPoint>& points) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw std::runtime_error(path + ": cannot write the PCD file");
  out << "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS x y z intensity\n"
      << "SIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 1\nWIDTH " << points.size()
      << "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " << points.size() << "\nDATA binary\n";
  for (const LidarPoint& p : points) {
    const float v[4] = {p.x, p.y, p.z, p.intensity};
    out.write(reinterpret_cast<const char*>(v), sizeof(v));
  }
  if (!out) throw std::runtime_error(path + ": write failed");
}

}  // namespace ins_ndt_fdie
