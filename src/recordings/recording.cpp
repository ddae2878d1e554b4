#include "wristlab/recordings/recording.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <ostream>
#include <sstream>

#include "wristlab/common/error.hpp"
#include "wristlab/common/units.hpp"
#include "wristlab/io/table_file.hpp"
#include "wristlab/model/kinematics.hpp"
#include "wristlab/numerics/resample.hpp"

namespace wristlab {
namespace {

// A quaternion's norm may differ from 1 by rounding in the file; beyond this it is not a
// rotation at all (the tracker writes 4+ significant digits).
constexpr double kUnitTolerance = 1e-3;

std::string header_text(const std::vector<std::string>& h) {
  std::string s;
  for (const auto& c : h) s += (s.empty() ? "" : ",") + c;
  return s;
}

std::vector<std::string> quaternion_columns(const std::string& sensor) {
  return {sensor + "_qw", sensor + "_qx", sensor + "_qy", sensor + "_qz"};
}
std::vector<std::string> matrix_columns(const std::string& sensor) {
  std::vector<std::string> c;
  for (int r = 1; r <= 3; ++r)
    for (int k = 1; k <= 3; ++k) c.push_back(sensor + "_r" + std::to_string(r) + std::to_string(k));
  return c;
}

bool header_is(const std::vector<std::string>& h, const std::vector<std::string>& expected) {
  return h == expected;
}

std::vector<std::string> concat(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

// Times: strictly increasing, no gaps, enough samples.
std::vector<double> read_times(const CsvTable& t, std::size_t col, const RecordingOptions& o) {
  const std::size_t n = t.rows.size();
  if (n < o.min_samples)
    throw InputError(t.source + ": " + std::to_string(n) + " data rows are too few to filter (need " +
                     std::to_string(o.min_samples) + ")");
  std::vector<double> time(n);
  for (std::size_t r = 0; r < n; ++r) {
    time[r] = t.number(r, col);
    if (r > 0 && !(time[r] > time[r - 1]))
      throw InputError(t.where(r, col) + ": time " + t.rows[r][col] +
                       (time[r] == time[r - 1] ? " is duplicated" : " goes backwards") +
                       " (previous " + t.rows[r - 1][col] + ")");
  }
  std::vector<double> steps(n - 1);
  for (std::size_t r = 1; r < n; ++r) steps[r - 1] = time[r] - time[r - 1];
  std::vector<double> sorted = steps;
  auto mid = sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2);
  std::nth_element(sorted.begin(), mid, sorted.end());
  const double median = *mid;
  // Resampled, the grid's step is what a gap would be bridged by.
  const bool resampled = o.resample_hz > 0.0;
  const double step = resampled ? std::max(median, 1.0 / o.resample_hz) : median;
  for (std::size_t r = 1; r < n; ++r)
    if (steps[r - 1] > o.max_gap_factor * step) {
      std::ostringstream m;
      m << t.where(r, col) << ": gap of " << steps[r - 1] << " s before this sample (median step "
        << median << " s, limit " << o.max_gap_factor << " x "
        << (resampled && step > median ? "the resampled step" : "median")
        << (resampled ? ")" : "; a recording at variable steps is read with resample_hz, --resample-hz)");
      throw InputError(m.str());
    }
  return time;
}

Eigen::Matrix3d read_rotation(const CsvTable& t, std::size_t r, const std::vector<std::size_t>& cols) {
  if (cols.size() == 4) {
    const Eigen::Quaterniond qt(t.number(r, cols[0]), t.number(r, cols[1]), t.number(r, cols[2]),
                                t.number(r, cols[3]));
    if (std::abs(qt.norm() - 1.0) > kUnitTolerance) {
      std::ostringstream m;
      m << t.where(r, cols[0]) << ": quaternion norm " << qt.norm() << " is not 1";
      throw InputError(m.str());
    }
    return qt.normalized().toRotationMatrix();
  }
  Eigen::Matrix3d R;
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) R(i, k) = t.number(r, cols[static_cast<std::size_t>(3 * i + k)]);
  const double err = (R.transpose() * R - Eigen::Matrix3d::Identity()).norm();
  if (err > kUnitTolerance || R.determinant() < 0.0) {
    std::ostringstream m;
    m << t.where(r, cols[0]) << ": rotation matrix is not orthonormal with determinant 1 "
      << "(|R^T R - I| = " << err << ", det = " << R.determinant() << ")";
    throw InputError(m.str());
  }
  // Project onto SO(3) to remove the file's rounding.
  return Eigen::Quaterniond(R).normalized().toRotationMatrix();
}

Eigen::Matrix3d mean_rotation(const std::vector<Eigen::Matrix3d>& Rs, std::size_t count) {
  // Quaternion average (sign-aligned to the first): accurate for the small spread of a pose
  // held still.
  Eigen::Quaterniond first(Rs[0]);
  Eigen::Vector4d sum = Eigen::Vector4d::Zero();
  for (std::size_t i = 0; i < count; ++i) {
    Eigen::Quaterniond qi(Rs[i]);
    if (qi.coeffs().dot(first.coeffs()) < 0.0) qi.coeffs() *= -1.0;
    sum += qi.coeffs();
  }
  Eigen::Quaterniond m;
  m.coeffs() = sum.normalized();
  return m.toRotationMatrix();
}

}  // namespace

bool is_orientation_header(const std::vector<std::string>& h) {
  return std::find(h.begin(), h.end(), "hand_qw") != h.end() ||
         std::find(h.begin(), h.end(), "hand_r11") != h.end();
}

JointRecording joint_angles_from_orientations(const OrientationRecording& r,
                                              const RecordingOptions& o) {
  const std::size_t n = r.time.size();
  if (n == 0 || r.forearm.size() != n || r.hand.size() != n)
    throw InputError(r.source + ": orientation recording needs one forearm and one hand "
                     "orientation per time");
  if (!(o.calibration_s >= 0.0) || !std::isfinite(o.calibration_s))
    throw InputError(r.source + ": calibration_s must be >= 0");
  std::size_t count = 1;
  while (count < n && r.time[count] - r.time[0] <= o.calibration_s) ++count;
  const Eigen::Matrix3d F0 = mean_rotation(r.forearm, count);
  const Eigen::Matrix3d H0 = mean_rotation(r.hand, count);
  const Eigen::Matrix3d& C = o.stationary_in_tracker;
  // Sensor mountings: forearm sensor in the stationary frame, hand sensor in the hand frame.
  const Eigen::Matrix3d Mf = C.transpose() * F0, MhT = H0.transpose() * C;
  JointRecording out;
  out.source = r.source;
  out.time = r.time;
  for (auto& c : out.q) c.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Matrix3d R = Mf * r.forearm[i].transpose() * r.hand[i] * MhT;
    const Eigen::Vector3d q = joint_angles(R);
    for (int j = 0; j < 3; ++j) out.q[j][i] = q[j];
  }
  // Unwrap alpha and gamma across +-pi (a continuous recording does not jump by 2 pi).
  for (int j : {0, 2})
    for (std::size_t i = 1; i < n; ++i) {
      const double d = out.q[j][i] - out.q[j][i - 1];
      out.q[j][i] -= 2.0 * std::numbers::pi * std::round(d / (2.0 * std::numbers::pi));
    }
  return out;
}

namespace {

// The recording on the uniform grid of resample_hz (natural cubic spline through the samples).
JointRecording resampled(JointRecording r, const RecordingOptions& o) {
  if (!(o.resample_hz > 0.0)) return r;
  const std::vector<double> grid = uniform_grid(r.time.front(), r.time.back(), o.resample_hz);
  if (grid.size() < o.min_samples)
    throw InputError(r.source + ": resampled at " + format_double(o.resample_hz) + " Hz the recording has " +
                     std::to_string(grid.size()) + " samples, too few to filter (need " +
                     std::to_string(o.min_samples) + ")");
  for (auto& q : r.q) q = natural_cubic_spline(r.time, q, grid);
  r.time = grid;
  return r;
}

JointRecording recording_from_table_as_sampled(const CsvTable& t, const RecordingOptions& o) {
  if (!(o.max_gap_factor > 1.0)) throw InputError("recording options: max_gap_factor must be > 1");
  if (o.min_samples < 3) throw InputError("recording options: min_samples must be >= 3");
  const std::vector<std::string>& h = t.header;
  if (h.empty() || h[0] != "time")
    throw InputError(t.source + ": the first column must be 'time' (header: " + header_text(h) + ")");
  // Joint angles, with or without a unit suffix.
  for (const auto& [suffix, scale] :
       std::vector<std::pair<std::string, double>>{{"", o.angle_unit == AngleUnit::kDegrees ? kDeg : 1.0},
                                                   {"_deg", kDeg},
                                                   {"_rad", 1.0}}) {
    if (!header_is(h, {"time", "alpha" + suffix, "beta" + suffix, "gamma" + suffix})) continue;
    JointRecording r;
    r.source = t.source;
    r.time = read_times(t, 0, o);
    for (int j = 0; j < 3; ++j) {
      r.q[j].resize(t.rows.size());
      for (std::size_t i = 0; i < t.rows.size(); ++i)
        r.q[j][i] = scale * t.number(i, static_cast<std::size_t>(j + 1));
    }
    return r;
  }
  // Orientations: quaternions or matrices.
  for (const bool quaternion : {true, false}) {
    const auto f = quaternion ? quaternion_columns("forearm") : matrix_columns("forearm");
    const auto hd = quaternion ? quaternion_columns("hand") : matrix_columns("hand");
    const auto expected = concat(concat({"time"}, f), hd);
    if (!header_is(h, expected)) continue;
    OrientationRecording rec;
    rec.source = t.source;
    rec.time = read_times(t, 0, o);
    std::vector<std::size_t> fc, hc;
    for (std::size_t i = 0; i < f.size(); ++i) {
      fc.push_back(1 + i);
      hc.push_back(1 + f.size() + i);
    }
    for (std::size_t i = 0; i < t.rows.size(); ++i) {
      rec.forearm.push_back(read_rotation(t, i, fc));
      rec.hand.push_back(read_rotation(t, i, hc));
    }
    return joint_angles_from_orientations(rec, o);
  }
  throw InputError(t.source + ": unknown recording header '" + header_text(h) +
                   "' (expected time,alpha,beta,gamma (or with _deg/_rad), or time and "
                   "forearm_qw..qz, hand_qw..qz, or forearm_r11..r33, hand_r11..r33; other names are "
                   "read with a column mapping: columns, --columns, --opensim-coordinates)");
}

}  // namespace

JointRecording recording_from_table(const CsvTable& t, const RecordingOptions& o) {
  if (!(o.resample_hz >= 0.0) || !std::isfinite(o.resample_hz))
    throw InputError("recording options: resample_hz must be >= 0");
  return resampled(recording_from_table_as_sampled(t, o), o);
}

JointRecording read_recording(const std::string& path, const RecordingOptions& o) {
  const TableFormat format = path == "-" ? TableFormat::kCsv : table_format(path);
  const bool storage = format == TableFormat::kStorage || format == TableFormat::kMotion;
  if (storage && o.angle_unit != AngleUnit::kRadians)
    throw InputError(path + ": a Storage file's inDegrees key gives the unit of its angles; the angle unit "
                     "option (--degrees, angle_unit) applies to CSV and .mat recordings only");
  TableReadOptions to;
  to.mapping = o.mapping;
  to.csv_angles_in_degrees = o.angle_unit == AngleUnit::kDegrees;
  const CsvTable t = read_table_file(path, to);
  // A CSV file as it is: joint angles (with a unit suffix) or orientations.
  if (format == TableFormat::kCsv && !o.mapping.active()) return recording_from_table(t, o);
  if (format == TableFormat::kMat && is_orientation_header(t.header)) return recording_from_table(t, o);
  // The joint angles; other columns (an OpenSim model's other coordinates) stay out.
  CsvTable joint;
  joint.source = t.source;
  joint.header = {"time", "alpha", "beta", "gamma"};
  joint.line_numbers = t.line_numbers;
  joint.header_line = t.header_line;
  std::vector<std::size_t> cols;
  for (const std::string& name : joint.header) cols.push_back(t.column(name));
  for (const auto& row : t.rows) {
    std::vector<std::string> cells;
    for (std::size_t c : cols) cells.push_back(row[c]);
    joint.rows.push_back(std::move(cells));
  }
  return recording_from_table(joint, o);
}

void write_joint_recording(std::ostream& out, const JointRecording& r, AngleUnit unit) {
  const bool deg = unit == AngleUnit::kDegrees;
  const double s = deg ? 1.0 / kDeg : 1.0;
  out << (deg ? "time,alpha_deg,beta_deg,gamma_deg\n" : "time,alpha,beta,gamma\n");
  char buf[128];
  for (std::size_t i = 0; i < r.size(); ++i) {
    // 10 significant digits: far below any tracker's resolution, a third of the file size.
    std::snprintf(buf, sizeof buf, "%.10g,%.10g,%.10g,%.10g\n", r.time[i], s * r.q[0][i],
                  s * r.q[1][i], s * r.q[2][i]);
    out << buf;
  }
}

void write_orientation_recording(std::ostream& out, const OrientationRecording& r) {
  out << "time";
  for (const auto& c : concat(quaternion_columns("forearm"), quaternion_columns("hand")))
    out << ',' << c;
  out << '\n';
  char buf[128];
  for (std::size_t i = 0; i < r.time.size(); ++i) {
    std::snprintf(buf, sizeof buf, "%.10g", r.time[i]);
    out << buf;
    for (const Eigen::Matrix3d* R : {&r.forearm[i], &r.hand[i]}) {
      Eigen::Quaterniond qt(*R);
      if (qt.w() < 0.0) qt.coeffs() *= -1.0;
      std::snprintf(buf, sizeof buf, ",%.10g,%.10g,%.10g,%.10g", qt.w(), qt.x(), qt.y(), qt.z());
      out << buf;
    }
    out << '\n';
  }
}

}  // namespace wristlab
