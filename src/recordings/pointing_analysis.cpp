/// \file recordings/pointing_analysis.cpp
/// Section 3.2.1's data processing and analysis; see pointing_analysis.hpp.

#include "wristlab/recordings/pointing_analysis.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <ostream>
#include <set>
#include <sstream>
#include <tuple>

#include "wristlab/common/error.hpp"
#include "wristlab/common/units.hpp"
#include "wristlab/model/kinematics.hpp"
#include "wristlab/numerics/signal.hpp"

namespace wristlab {
namespace {

// Checks that the header holds exactly the expected columns (any order).
void check_columns(const CsvTable& t, const std::vector<std::string>& expected) {
  for (const std::string& name : expected) t.column(name);
  for (std::size_t c = 0; c < t.header.size(); ++c)
    if (std::find(expected.begin(), expected.end(), t.header[c]) == expected.end()) {
      std::string list;
      for (const std::string& e : expected) list += (list.empty() ? "" : ", ") + e;
      throw InputError(t.source + ": unknown column '" + t.header[c] + "' (expected " + list + ")");
    }
  if (t.rows.empty()) throw InputError(t.source + ": no data rows");
}

CsvTable read_table_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open");
  return read_csv(in, path);
}

std::string format_level(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Target and trial lists

std::vector<PointingTarget> pointing_targets_from_table(const CsvTable& t) {
  check_columns(t, {"target", "angle_deg", "radius_deg"});
  const std::size_t cl = t.column("target"), ca = t.column("angle_deg"), cr = t.column("radius_deg");
  std::vector<PointingTarget> out;
  std::set<std::string> seen;
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    PointingTarget p;
    p.label = t.rows[r][cl];
    if (p.label.empty()) throw InputError(t.where(r, cl) + ": empty target label");
    if (!seen.insert(p.label).second)
      throw InputError(t.where(r, cl) + ": repeated target label '" + p.label + "'");
    const double angle = t.number(r, ca);
    if (!(angle >= 0.0 && angle < 360.0))
      throw InputError(t.where(r, ca) + ": angle " + t.rows[r][ca] + " outside [0, 360) deg");
    const double radius = t.number(r, cr);
    if (!(radius > 0.0 && radius <= 60.0))
      throw InputError(t.where(r, cr) + ": radius " + t.rows[r][cr] + " outside (0, 60] deg");
    p.target = make_target(angle, radius);
    out.push_back(std::move(p));
  }
  return out;
}

std::vector<PointingTarget> read_pointing_targets(const std::string& path) {
  return pointing_targets_from_table(read_table_file(path));
}

void write_pointing_targets(std::ostream& out, const std::vector<PointingTarget>& targets) {
  out << "target,angle_deg,radius_deg\n";
  for (const PointingTarget& p : targets)
    out << p.label << ',' << format_double(p.target.angle_deg) << ','
        << format_double(p.target.radius_deg) << '\n';
}

std::vector<PointingTrial> pointing_trials_from_table(const CsvTable& t,
                                                      const std::vector<PointingTarget>& targets) {
  check_columns(t, {"target", "start_s", "end_s"});
  const std::size_t cl = t.column("target"), cs = t.column("start_s"), ce = t.column("end_s");
  std::map<std::string, std::size_t> index;
  for (std::size_t i = 0; i < targets.size(); ++i) index[targets[i].label] = i;
  std::vector<PointingTrial> out;
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    PointingTrial tr;
    const auto it = index.find(t.rows[r][cl]);
    if (it == index.end())
      throw InputError(t.where(r, cl) + ": target '" + t.rows[r][cl] + "' is not in the target list");
    tr.target = it->second;
    tr.start_s = t.number(r, cs);
    tr.end_s = t.number(r, ce);
    if (!(tr.end_s > tr.start_s))
      throw InputError(t.where(r, ce) + ": end_s " + t.rows[r][ce] + " is not after start_s " +
                       t.rows[r][cs]);
    if (!out.empty() && tr.start_s < out.back().end_s)
      throw InputError(t.where(r, cs) + ": start_s " + t.rows[r][cs] +
                       " overlaps the previous trial or is out of time order");
    out.push_back(tr);
  }
  return out;
}

std::vector<PointingTrial> read_pointing_trials(const std::string& path,
                                                const std::vector<PointingTarget>& targets) {
  return pointing_trials_from_table(read_table_file(path), targets);
}

void write_pointing_trials(std::ostream& out, const std::vector<PointingTrial>& trials,
                           const std::vector<PointingTarget>& targets) {
  out << "target,start_s,end_s\n";
  for (const PointingTrial& t : trials)
    out << targets.at(t.target).label << ',' << format_double(t.start_s) << ','
        << format_double(t.end_s) << '\n';
}

// ---------------------------------------------------------------------------------------------
// Figure 3-2

double intrinsic_target_angle(const Eigen::Vector3d& q_start, const Target& target) {
  // The target direction in hand components at the start; its screen coordinates in that frame
  // (x_s = -p_x, y_s = p_z, Eq. 3-1/3-2) give the angle of Figure 3-4's convention.
  const Eigen::Vector3d local = hand_orientation(q_start).transpose() * target.direction;
  return wrap_to_two_pi(std::atan2(-local.x(), local.z()));
}

MovementMeasure measure_movement(const Eigen::Vector3d& q_start, const Eigen::Vector3d& q_end,
                                 const Target& target) {
  MovementMeasure m;
  m.delta_ps = q_end[0] - q_start[0];
  m.target_angle = intrinsic_target_angle(q_start, target);
  m.screen_angle = wrap_to_two_pi(target.angle_deg * kDeg);
  return m;
}

// ---------------------------------------------------------------------------------------------
// Options

std::string PointingOptions::validate() const {
  if (std::string e = signal.validate(); !e.empty()) return "signal: " + e;
  std::ostringstream s;
  if (!(center_tolerance_deg > 0.0 && center_tolerance_deg <= 30.0))
    s << "center_tolerance_deg = " << center_tolerance_deg << " must be in (0, 30]";
  else if (!(outlier_sd > 0.0 && outlier_sd <= 10.0))
    s << "outlier_sd = " << outlier_sd << " must be in (0, 10]";
  else if (mean_curve_bins < 4 || mean_curve_bins > 360)
    s << "mean_curve_bins = " << mean_curve_bins << " must be in [4, 360]";
  else if (!(significance > 0.0 && significance <= 0.5))
    s << "significance = " << significance << " must be in (0, 0.5]";
  else if (std::string e = fit.validate(); !e.empty())
    s << "fit: " << e;
  return s.str();
}

// ---------------------------------------------------------------------------------------------
// Extraction

SessionExtraction extract_outbound_movements(const PointingSession& session,
                                             const std::string& subject,
                                             const PointingOptions& options) {
  ExtractionBuffers buffers;
  return extract_outbound_movements(session, subject, options, buffers);
}

SessionExtraction extract_outbound_movements(const PointingSession& session,
                                             const std::string& subject,
                                             const PointingOptions& options,
                                             ExtractionBuffers& buffers) {
  if (const std::string e = options.validate(); !e.empty()) throw InputError("pointing options: " + e);
  const JointRecording& rec = session.recording;
  if (session.targets.empty()) throw InputError(rec.source + ": the session has no targets");
  if (rec.size() < kMinProcessSamples)
    throw InputError(rec.source + ": " + std::to_string(rec.size()) +
                     " samples, too few to filter (need " + std::to_string(kMinProcessSamples) + ")");

  // Section 2.2.1 chain, angles and velocities only: filter, differentiate, filter.
  const double fs = static_cast<double>(rec.size() - 1) / (rec.time.back() - rec.time.front());
  const SosFilter filter = butterworth_lowpass(options.signal.filter_order, options.signal.cutoff_hz, fs);
  const std::size_t pad = default_pad_length(filter);
  // The three channels filtered together (independent recursions interleaved, the numbers of
  // one channel at a time), in place in their own buffers.
  std::array<std::vector<double>, 3>& q = buffers.q;
  std::array<std::vector<double>, 3>& qd = buffers.qd;
  for (int c = 0; c < 3; ++c) q[c].assign(rec.q[c].begin(), rec.q[c].end());
  filtfilt_in_place<3>(filter, {&q[0], &q[1], &q[2]}, pad);
  differentiate3(rec.time, q, qd);
  filtfilt_in_place<3>(filter, {&qd[0], &qd[1], &qd[2]}, pad);
  std::vector<double>& speed = buffers.speed;
  speed.resize(rec.size());
  for (std::size_t i = 0; i < rec.size(); ++i)
    speed[i] = angular_speed(Eigen::Vector3d(q[0][i], q[1][i], q[2][i]),
                             Eigen::Vector3d(qd[0][i], qd[1][i], qd[2][i]));
  const std::vector<MovementSegment> segments = detect_movements(rec.time, speed, options.signal, buffers.sorted, buffers.taken);

  double min_radius = session.targets.front().target.radius_deg;
  for (const PointingTarget& t : session.targets) min_radius = std::min(min_radius, t.target.radius_deg);
  const Eigen::Vector3d neutral = -Eigen::Vector3d::UnitY();
  const double center_tol = options.center_tolerance_deg * kDeg;
  const double away = 0.5 * min_radius * kDeg;

  SessionExtraction out;
  out.detected = segments.size();
  std::vector<bool> trial_used(session.trials.size(), false);
  std::size_t next_trial = 0;
  for (const MovementSegment& seg : segments) {
    const auto at = [&](std::size_t i) { return Eigen::Vector3d(q[0][i], q[1][i], q[2][i]); };
    PointingMovement m;
    m.subject = subject;
    m.session = session.label;
    m.speed = session.speed;
    m.peak_s = rec.time[seg.peak];
    m.q_start = at(seg.begin);
    m.q_end = at(seg.end - 1);
    if (!session.trials.empty()) {
      // The trial whose window holds the peak (trials are in time order, segments too).
      while (next_trial < session.trials.size() && session.trials[next_trial].end_s < m.peak_s) ++next_trial;
      if (next_trial == session.trials.size() || session.trials[next_trial].start_s > m.peak_s ||
          trial_used[next_trial]) {
        ++out.not_outbound;
        continue;
      }
      trial_used[next_trial] = true;
      m.target = session.trials[next_trial].target;
      m.labelled = true;
    } else {
      const bool starts_centre = angle_between(pointing_direction(m.q_start), neutral) <= center_tol;
      const Eigen::Vector3d end_dir = pointing_direction(m.q_end);
      if (!starts_centre || angle_between(end_dir, neutral) <= away) {
        ++out.not_outbound;
        continue;
      }
      double best = 1e300;
      for (std::size_t k = 0; k < session.targets.size(); ++k) {
        const double d = angle_between(end_dir, session.targets[k].target.direction);
        if (d < best) best = d, m.target = k;
      }
    }
    const PointingTarget& target = session.targets[m.target];
    m.target_label = target.label;
    m.radius_deg = target.target.radius_deg;
    m.measure = measure_movement(m.q_start, m.q_end, target.target);
    out.outbound.push_back(std::move(m));
  }
  out.trials_without_movement =
      static_cast<std::size_t>(std::count(trial_used.begin(), trial_used.end(), false));
  return out;
}

// ---------------------------------------------------------------------------------------------
// Per subject

std::vector<bool> within_sd(const std::vector<double>& x, double k) {
  std::vector<bool> keep(x.size(), true);
  if (x.size() < 3) return keep;
  const Descriptive d = describe(x);
  for (std::size_t i = 0; i < x.size(); ++i) keep[i] = std::abs(x[i] - d.mean) <= k * d.sd;
  return keep;
}

SubjectFit SubjectPointingFit::row() const {
  SubjectFit r;
  r.subject = subject;
  r.amplitude_deg = fit.amplitude;
  r.frequency_cycles_per_rev = fit.frequency;
  r.phase_deg = fit.phase / kDeg;
  if (r.phase_deg >= 360.0 || r.phase_deg < 0.0) r.phase_deg = 0.0;
  r.residual = residual_deg2;
  return r;
}

SubjectPointingFit fit_subject_movements(const std::string& subject,
                                         std::vector<PointingMovement*>& movements,
                                         const PointingOptions& options, bool drift_correction) {
  SubjectPointingFit f;
  f.subject = subject;
  f.movements = movements.size();
  std::vector<double> dps(movements.size());
  for (std::size_t i = 0; i < movements.size(); ++i) dps[i] = movements[i]->measure.delta_ps / kDeg;
  const Descriptive all = describe(dps);
  f.mean_deg = all.mean;
  f.sd_deg = all.sd;
  // Section 3.2.1: outliers beyond outlier_sd SD of the pooled mean, then the mean bias.
  const std::vector<bool> keep = within_sd(dps, options.outlier_sd);
  std::vector<double> theta, y;
  double sum = 0.0;
  for (std::size_t i = 0; i < movements.size(); ++i) {
    movements[i]->outlier = !keep[i];
    if (!keep[i]) continue;
    theta.push_back(drift_correction ? movements[i]->measure.target_angle : movements[i]->measure.screen_angle);
    y.push_back(dps[i]);
    sum += dps[i];
  }
  f.kept = y.size();
  f.outliers = f.movements - f.kept;
  f.bias_deg = f.kept ? sum / static_cast<double>(f.kept) : 0.0;
  if (options.remove_bias)
    for (double& v : y) v -= f.bias_deg;
  f.fit = fit_sine(theta, y, options.fit);
  f.residual_deg2 = f.fit.rms_residual * f.fit.rms_residual * static_cast<double>(f.kept);
  return f;
}

MeanCurve mean_curve(const std::vector<PointingMovement>& movements,
                     const std::vector<SubjectPointingFit>& fits, const PointingOptions& options,
                     bool drift_correction) {
  const int nb = options.mean_curve_bins;
  const double width = 360.0 / nb;
  std::map<std::string, std::size_t> index;
  for (std::size_t j = 0; j < fits.size(); ++j) index[fits[j].subject] = j;
  // Per subject and bin: sum and count of kept, bias-removed Delta-PS [deg].
  std::vector<std::vector<double>> sum(fits.size(), std::vector<double>(nb, 0.0));
  std::vector<std::vector<std::size_t>> count(fits.size(), std::vector<std::size_t>(nb, 0));
  for (const PointingMovement& m : movements) {
    const auto it = index.find(m.subject);
    if (it == index.end() || m.outlier) continue;
    const double angle = (drift_correction ? m.measure.target_angle : m.measure.screen_angle) / kDeg;
    const int b = static_cast<int>(std::floor((angle + 0.5 * width) / width)) % nb;
    const double bias = options.remove_bias ? fits[it->second].bias_deg : 0.0;
    sum[it->second][b] += m.measure.delta_ps / kDeg - bias;
    ++count[it->second][b];
  }
  MeanCurve c;
  std::vector<double> theta;
  for (int b = 0; b < nb; ++b) {
    double s = 0.0;
    std::size_t n = 0;
    for (std::size_t j = 0; j < fits.size(); ++j)
      if (count[j][b] > 0) s += sum[j][b] / static_cast<double>(count[j][b]), ++n;
    if (n == 0) continue;
    c.angle_deg.push_back(b * width);
    c.mean_deg.push_back(s / static_cast<double>(n));
    c.subjects.push_back(n);
    theta.push_back(b * width * kDeg);
  }
  c.fit = fit_sine(theta, c.mean_deg, options.fit);
  return c;
}

std::vector<ConditionFit> condition_fits(const std::vector<PointingMovement>& movements,
                                         const std::vector<SubjectPointingFit>& fits,
                                         const PointingOptions& options) {
  std::map<std::string, std::size_t> subject_index;
  for (std::size_t j = 0; j < fits.size(); ++j) subject_index[fits[j].subject] = j;
  // Points per (subject, radius, speed), in first-seen order.
  struct Points { std::vector<double> theta, y; };
  std::map<std::tuple<std::size_t, double, std::string>, Points> pts;
  for (const PointingMovement& m : movements) {
    const auto s = subject_index.find(m.subject);
    if (s == subject_index.end() || m.outlier) continue;
    Points& p = pts[{s->second, m.radius_deg, m.speed}];
    p.theta.push_back(options.drift_correction ? m.measure.target_angle : m.measure.screen_angle);
    p.y.push_back(m.measure.delta_ps / kDeg - (options.remove_bias ? fits[s->second].bias_deg : 0.0));
  }
  std::vector<ConditionFit> out;
  for (const auto& [key, p] : pts) {
    ConditionFit c;
    c.subject = fits[std::get<0>(key)].subject;
    c.radius_deg = std::get<1>(key);
    c.speed = std::get<2>(key);
    c.points = p.y.size();
    if (c.points < 8) {  // too few points for a 3-parameter fit to mean anything
      c.fit.status = SineFitStatus::kTooFewPoints;
      c.fit.message = "fewer than 8 points";
    } else {
      c.fit = fit_sine(p.theta, p.y, options.fit);
    }
    out.push_back(std::move(c));
  }
  return out;
}

AmplitudeDependence amplitude_dependence(const std::vector<ConditionFit>& conditions,
                                         const std::vector<std::string>& subjects,
                                         const std::string& factor,
                                         const PointingOptions& options) {
  if (factor != "radius" && factor != "speed")
    throw InputError("amplitude_dependence: factor '" + factor + "' must be radius or speed");
  const bool by_radius = factor == "radius";
  AmplitudeDependence d;
  d.factor = factor;
  std::set<double> radii;
  std::set<std::string> speeds;
  for (const ConditionFit& c : conditions) radii.insert(c.radius_deg), speeds.insert(c.speed);
  if (by_radius)
    for (double r : radii) d.levels.push_back(format_level(r));
  else
    d.levels.assign(speeds.begin(), speeds.end());
  std::map<std::string, std::size_t> subject_index, level_index;
  for (std::size_t j = 0; j < subjects.size(); ++j) subject_index[subjects[j]] = j;
  for (std::size_t i = 0; i < d.levels.size(); ++i) level_index[d.levels[i]] = i;
  std::vector<std::vector<std::vector<double>>> cells(d.levels.size(),
                                                      std::vector<std::vector<double>>(subjects.size()));
  d.mean_amplitude_deg.assign(d.levels.size(), 0.0);
  std::vector<std::size_t> counts(d.levels.size(), 0);
  for (const ConditionFit& c : conditions) {
    const auto s = subject_index.find(c.subject);
    if (s == subject_index.end() || !c.fit.ok()) continue;
    const std::size_t i = level_index[by_radius ? format_level(c.radius_deg) : c.speed];
    cells[i][s->second].push_back(c.fit.amplitude);
    d.mean_amplitude_deg[i] += c.fit.amplitude;
    ++counts[i];
  }
  for (std::size_t i = 0; i < d.levels.size(); ++i)
    if (counts[i]) d.mean_amplitude_deg[i] /= static_cast<double>(counts[i]);
  std::ostringstream t;
  t << "amplitude of per-subject, per-condition sine fits; two-way mixed ANOVA (" << factor
    << " fixed, subject random, " << (by_radius ? "speed" : "radius")
    << " levels as replicates), " << factor << " tested against " << factor
    << " x subject; level " << options.significance;
  d.test = t.str();
  if (d.levels.size() < 2 || subjects.size() < 2) {
    d.anova.ok = false;
    d.anova.message = "needs two or more levels of " + factor + " and two or more subjects";
    return d;
  }
  for (const auto& level : cells)
    for (const auto& cell : level)
      if (cell.empty()) {
        d.anova.ok = false;
        d.anova.message = "a subject has no usable fit at some level of " + factor;
        return d;
      }
  d.anova = mixed_two_way_anova(cells);
  d.significant = d.anova.ok && d.anova.fixed.p < options.significance;
  return d;
}

void write_subject_fits_csv(std::ostream& out, const std::vector<SubjectFit>& fits,
                            const std::string& comment) {
  if (!comment.empty()) {
    std::istringstream lines(comment);
    for (std::string line; std::getline(lines, line);) out << "# " << line << '\n';
  }
  out << "subject,amplitude_deg,frequency_cycles_per_rev,phase_deg,residual\n";
  const auto row = [&](const std::string& name, double a, double b, double c, double r) {
    out << name << ',' << format_double(a) << ',' << format_double(b) << ',' << format_double(c)
        << ',' << format_double(r) << '\n';
  };
  std::array<std::vector<double>, 4> cols;
  for (const SubjectFit& f : fits) {
    row(f.subject, f.amplitude_deg, f.frequency_cycles_per_rev, f.phase_deg, f.residual);
    cols[0].push_back(f.amplitude_deg);
    cols[1].push_back(f.frequency_cycles_per_rev);
    cols[2].push_back(f.phase_deg);
    cols[3].push_back(f.residual);
  }
  if (fits.size() < 2) return;
  std::array<Descriptive, 4> d;
  for (int k = 0; k < 4; ++k) d[k] = describe(cols[k]);
  row("mean", d[0].mean, d[1].mean, d[2].mean, d[3].mean);
  row("sd", d[0].sd, d[1].sd, d[2].sd, d[3].sd);
}

}  // namespace wristlab
