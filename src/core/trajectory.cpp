/** @brief Reference-CSV and TUM trajectory files. */
#include <ins_ndt_fdie/attitude.h>
#include <ins_ndt_fdie/trajectory.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace ins_ndt_fdie {
namespace {

const char* kCsvHeader =
    "# time_s,lat_deg,lon_deg,height_m,vel_east_mps,vel_north_mps,vel_up_mps,roll_deg,pitch_deg,"
    "heading_deg";

std::vector<double> splitNumbers(const std::string& line, char separator) {
  std::vector<double> values;
  std::stringstream s(line);
  std::string field;
  while (std::getline(s, field, separator)) {
    if (separator == ' ' && field.empty()) continue;
    size_t begin = field.find_first_not_of(" \t\r");
    size_t end = field.find_last_not_of(" \t\r");
    if (begin == std::string::npos) throw std::invalid_argument("empty field");
    field = field.substr(begin, end - begin + 1);
    if (field == "nan" || field == "NaN") {
      values.push_back(std::nan(""));
      continue;
    }
    size_t used = 0;
    values.push_back(std::stod(field, &used));
    if (used != field.size()) throw std::invalid_argument("bad number '" + field + "'");
  }
  return values;
}

bool isCommentOrBlank(const std::string& line) {
  const size_t first = line.find_first_not_of(" \t\r");
  return first == std::string::npos || line[first] == '#';
}

std::string formatNumber(double v, int decimals) {
  if (!std::isfinite(v)) return "nan";
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", decimals, v);
  return buf;
}

/**
 * Calls `row(values, where)` for every data line of a numeric text table with `fields`
 * numbers per line; `where` ("file:line") prefixes any error the callback throws.
 */
template <class RowHandler>
void forEachRow(const std::string& path, const char* what, char separator, size_t fields,
                RowHandler row) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error(path + ": cannot open the " + what);
  std::string line;
  for (size_t line_no = 1; std::getline(f, line); ++line_no) {
    if (isCommentOrBlank(line)) continue;
    const std::string where = path + ":" + std::to_string(line_no);
    std::vector<double> v;
    try {
      v = splitNumbers(line, separator);
    } catch (const std::exception& e) {
      throw std::runtime_error(where + ": " + e.what());
    }
    if (v.size() != fields)
      throw std::runtime_error(where + ": expected " + std::to_string(fields) + " fields, got " +
                               std::to_string(v.size()));
    row(v, where);
  }
}

}  // namespace

Trajectory readTrajectoryCsv(const std::string& path) {
  Trajectory out;
  forEachRow(path, "trajectory file", ',', 10,
             [&out](const std::vector<double>& v, const std::string& where) {
               TrajectoryRecord r;
               r.time_s = v[0];
               r.position = {v[1], v[2], v[3]};
               r.vel_east_mps = v[4], r.vel_north_mps = v[5], r.vel_up_mps = v[6];
               r.roll_deg = v[7], r.pitch_deg = v[8], r.heading_deg = v[9];
               if (!std::isfinite(r.time_s) || !std::isfinite(r.position.latitude_deg) ||
                   !std::isfinite(r.position.longitude_deg) || !std::isfinite(r.position.height_m))
                 throw std::runtime_error(where + ": time and position must be finite");
               if (!out.empty() && r.time_s <= out.back().time_s)
                 throw std::runtime_error(where + ": time does not increase");
               out.push_back(r);
             });
  return out;
}

TrajectoryCsvWriter::TrajectoryCsvWriter(const std::string& path, const std::string& comment)
    : path_(path), file_(path) {
  if (!file_) throw std::runtime_error(path + ": cannot write the trajectory file");
  file_ << kCsvHeader << "\n";
  file_ << "# height above the WGS84 ellipsoid; attitude: body x-forward y-right z-down relative"
           " to local NED, heading clockwise from north; nan = not estimated\n";
  if (!comment.empty()) file_ << "# " << comment << "\n";
}

void TrajectoryCsvWriter::write(const TrajectoryRecord& r) {
  file_ << formatNumber(r.time_s, 4) << ',' << formatNumber(r.position.latitude_deg, 9) << ','
        << formatNumber(r.position.longitude_deg, 9) << ',' << formatNumber(r.position.height_m, 4)
        << ',' << formatNumber(r.vel_east_mps, 4) << ',' << formatNumber(r.vel_north_mps, 4) << ','
        << formatNumber(r.vel_up_mps, 4) << ',' << formatNumber(r.roll_deg, 4) << ','
        << formatNumber(r.pitch_deg, 4) << ',' << formatNumber(r.heading_deg, 4) << "\n";
}

void TrajectoryCsvWriter::close() {
  file_.flush();
  if (!file_) throw std::runtime_error(path_ + ": write failed");
  file_.close();
}

void writeTrajectoryCsv(const std::string& path, const Trajectory& trajectory,
                        const std::string& comment) {
  TrajectoryCsvWriter writer(path, comment);
  for (const auto& r : trajectory) writer.write(r);
  writer.close();
}

TrajectoryTumWriter::TrajectoryTumWriter(const std::string& path, const Datum& datum)
    : path_(path), datum_(datum), file_(path) {
  if (!file_) throw std::runtime_error(path + ": cannot write the TUM file");
  file_ << "# t x y z qx qy qz qw  (ENU in the datum "
        << formatNumber(datum.origin().latitude_deg, 9) << " "
        << formatNumber(datum.origin().longitude_deg, 9) << " "
        << formatNumber(datum.origin().height_m, 4) << "; quaternion body FLU -> ENU)\n";
}

TrajectoryTumWriter::TrajectoryTumWriter(const std::string& path) : path_(path), file_(path) {
  if (!file_) throw std::runtime_error(path + ": cannot write the TUM file");
  file_ << "# t x y z qx qy qz qw  (the pipeline's map frame: no datum was set, so no geodetic "
           "position; quaternion body FLU -> map)\n";
}

void TrajectoryTumWriter::write(const TrajectoryRecord& r) {
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  if (std::isfinite(r.roll_deg) && std::isfinite(r.pitch_deg) && std::isfinite(r.heading_deg))
    q = enuFluFromEulerNed({r.roll_deg, r.pitch_deg, r.heading_deg});
  writeInMapFrame(r.time_s, datum_.toEnu(r.position), q);
}

void TrajectoryTumWriter::writeInMapFrame(double time_s, const Eigen::Vector3d& p,
                                          const Eigen::Quaterniond& q) {
  file_ << formatNumber(time_s, 4) << ' ' << formatNumber(p.x(), 4) << ' ' << formatNumber(p.y(), 4)
        << ' ' << formatNumber(p.z(), 4) << ' ' << formatNumber(q.x(), 9) << ' '
        << formatNumber(q.y(), 9) << ' ' << formatNumber(q.z(), 9) << ' ' << formatNumber(q.w(), 9)
        << "\n";
}

void TrajectoryTumWriter::close() {
  file_.flush();
  if (!file_) throw std::runtime_error(path_ + ": write failed");
  file_.close();
}

void writeTrajectoryTum(const std::string& path, const Trajectory& trajectory, const Datum& datum) {
  TrajectoryTumWriter writer(path, datum);
  for (const auto& r : trajectory) writer.write(r);
  writer.close();
}

Trajectory readTrajectoryTum(const std::string& path, const Datum& datum) {
  Trajectory out;
  forEachRow(path, "TUM file", ' ', 8, [&](const std::vector<double>& v, const std::string&) {
    TrajectoryRecord r;
    r.time_s = v[0];
    r.position = datum.toGeodetic(Eigen::Vector3d(v[1], v[2], v[3]));
    const EulerNedDeg e = eulerNedFromEnuFlu(Eigen::Quaterniond(v[7], v[4], v[5], v[6]));
    r.roll_deg = e.roll_deg, r.pitch_deg = e.pitch_deg, r.heading_deg = e.heading_deg;
    out.push_back(r);
  });
  return out;
}

}  // namespace ins_ndt_fdie
