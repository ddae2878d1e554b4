// Section 3.2.1 analysis: Figure 3-2 on hand-made movements, outliers and bias, assignment,
// strict target and trial lists, and the Table 3-1 format round trip.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>

#include "test_support.hpp"
#include "wristlab/common/error.hpp"
#include "wristlab/common/units.hpp"
#include "wristlab/model/kinematics.hpp"
#include "wristlab/model/trajectory.hpp"
#include "wristlab/recordings/pointing_analysis.hpp"
#include "wristlab/study/config.hpp"
#include "wristlab/study/experiment.hpp"
#include "wristlab/study/runner.hpp"

namespace wristlab {
namespace {

// Rotations and atan2 of unit vectors: a few ulps of pi.
constexpr double kAngleTol = 1e-12;

double wrapped_diff(double a, double b) { return std::remainder(a - b, 2.0 * std::numbers::pi); }

TEST(PointingFigure32, IntrinsicAngleIsStartPsPlusScreenAngle) {
  // Figure 3-2: theta = theta_1 + phi for a start at the centre with PS theta_1.
  for (double start_ps_deg : {-30.0, -7.5, 0.0, 12.0, 41.0})
    for (double phi_deg : {0.0, 22.5, 90.0, 200.0, 337.5}) {
      const Target t = make_target(phi_deg, 15.0);
      const double theta = intrinsic_target_angle(Eigen::Vector3d(start_ps_deg * kDeg, 0, 0), t);
      EXPECT_NEAR(wrapped_diff(theta, (start_ps_deg + phi_deg) * kDeg), 0.0, kAngleTol)
          << start_ps_deg << " " << phi_deg;
    }
}

TEST(PointingFigure32, DeltaPsIsFinalMinusInitial) {
  const Target t = make_target(90.0, 15.0);
  const MovementMeasure m = measure_movement(Eigen::Vector3d(0.2, 0, 0), Eigen::Vector3d(0.25, -0.2, 0.01), t);
  EXPECT_NEAR(m.delta_ps, 0.05, kAngleTol);
  EXPECT_NEAR(m.screen_angle, 90.0 * kDeg, kAngleTol);
  EXPECT_NEAR(wrapped_diff(m.target_angle, 0.2 + 90.0 * kDeg), 0.0, kAngleTol);
}

// A hand-made session: still at the centre with PS = drift, a minimum-jerk movement to the
// posture that points at the target with PS = drift + delta, and back.
struct HandMade {
  PointingSession session;
  std::vector<double> drift_deg, delta_deg;
  std::vector<std::size_t> target;
};

HandMade hand_made_session(bool with_trials) {
  HandMade h;
  h.session.label = "hand";
  h.session.speed = "comfortable";
  for (int k = 0; k < 8; ++k) h.session.targets.push_back({"T" + std::to_string(k), make_target(45.0 * k, 15.0)});
  const double fs = 300.0, move = 0.6, still = 0.5;
  struct Piece { double t0; Eigen::Vector3d a, b; };
  std::vector<Piece> pieces;
  double t = still;
  Eigen::Vector3d q(0, 0, 0);
  for (int i = 0; i < 12; ++i) {
    const double drift = -20.0 + 3.5 * i;  // a PS drift of 3.5 deg per movement [deg]
    const double delta = 6.0 * std::sin((45.0 * (i % 8) + drift) * kDeg + 2.3);
    const Eigen::Vector3d home(drift * kDeg, 0, 0);
    pieces.push_back({t, q, home});  // inbound-like repositioning of PS at the centre
    t += move + still;
    const std::size_t k = static_cast<std::size_t>((i * 3) % 8);
    const auto end = posture_for_screen_point((drift + delta) * kDeg, h.session.targets[k].target.screen);
    pieces.push_back({t, home, *end});
    if (with_trials) h.session.trials.push_back({k, t, t + move});
    h.drift_deg.push_back(drift);
    h.delta_deg.push_back(delta);
    h.target.push_back(k);
    t += move + still;
    q = *end;
  }
  pieces.push_back({t, q, Eigen::Vector3d(0, 0, 0)});
  t += move + still;
  JointRecording& r = h.session.recording;
  r.source = "hand-made";
  std::size_t p = 0;
  Eigen::Vector3d qs = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i * (1.0 / fs) < t; ++i) {
    const double ti = static_cast<double>(i) / fs;
    while (p < pieces.size() && ti >= pieces[p].t0 + move) qs = pieces[p].b, ++p;
    if (p < pieces.size() && ti >= pieces[p].t0)
      qs = MinimumJerkMovement(pieces[p].a, pieces[p].b, move).sample(ti - pieces[p].t0).q;
    r.time.push_back(ti);
    for (int c = 0; c < 3; ++c) r.q[c].push_back(qs[c]);
  }
  return h;
}

// The segment ends at 5 % of peak speed: the minimum-jerk position there is 0.2 % of the way
// in (s(0.059) = 0.0019) at each end, so Delta-PS is short by at most 0.4 % of |delta| plus
// filter ripple; the start PS (hence the angle) by 0.2 % of the PS change.
constexpr double kDeltaRelTol = 0.006;
constexpr double kDeltaAbsTol_deg = 0.01;
constexpr double kTargetAngleTol_deg = 0.05;

TEST(PointingExtraction, HandMadeMovementsWithKnownDrift) {
  for (bool trials : {false, true}) {
    const HandMade h = hand_made_session(trials);
    const SessionExtraction e = extract_outbound_movements(h.session, "s", PointingOptions{});
    ASSERT_EQ(e.outbound.size(), h.delta_deg.size()) << "trials " << trials;
    for (std::size_t i = 0; i < e.outbound.size(); ++i) {
      const PointingMovement& m = e.outbound[i];
      EXPECT_EQ(m.target, h.target[i]);
      EXPECT_EQ(m.labelled, trials);
      EXPECT_NEAR(m.measure.delta_ps / kDeg, h.delta_deg[i],
                  kDeltaAbsTol_deg + kDeltaRelTol * std::abs(h.delta_deg[i]));
      // Figure 3-2: the screen angle plus the start PS (the known drift).
      const double expected = (45.0 * h.target[i] + h.drift_deg[i]) * kDeg;
      EXPECT_NEAR(wrapped_diff(m.measure.target_angle, expected) / kDeg, 0.0, kTargetAngleTol_deg);
      EXPECT_NEAR(m.measure.screen_angle / kDeg, 45.0 * h.target[i], 1e-9);
    }
    // The repositioning movements at the centre (pure PS) and the inbound ones are left out.
    EXPECT_EQ(e.outbound.size() + e.not_outbound, e.detected);
  }
}

TEST(PointingExtraction, NearestTargetAssignment) {
  // Without trials each outbound movement goes to the target nearest to where it ends; a
  // target list rotated by 10 deg (less than half the 45 deg spacing) keeps the assignment.
  HandMade h = hand_made_session(false);
  for (PointingTarget& t : h.session.targets) t.target = make_target(t.target.angle_deg + 10.0, 15.0);
  const SessionExtraction e = extract_outbound_movements(h.session, "s", PointingOptions{});
  ASSERT_EQ(e.outbound.size(), h.target.size());
  for (std::size_t i = 0; i < e.outbound.size(); ++i) EXPECT_EQ(e.outbound[i].target, h.target[i]);
}

TEST(PointingSubjectFit, OutliersBeyondTwoSdAndBiasRemoved) {
  // 64 points 3 sin(theta + 1) + 5 on an even grid, and two far points.
  std::vector<PointingMovement> ms;
  for (int k = 0; k < 64; ++k) {
    PointingMovement m;
    m.measure.target_angle = m.measure.screen_angle = 2.0 * std::numbers::pi * k / 64;
    m.measure.delta_ps = (3.0 * std::sin(m.measure.target_angle + 1.0) + 5.0) * kDeg;
    ms.push_back(m);
  }
  for (double far : {40.0, -35.0}) {
    PointingMovement m;
    m.measure.delta_ps = far * kDeg;
    ms.push_back(m);
  }
  std::vector<PointingMovement*> ptr;
  for (PointingMovement& m : ms) ptr.push_back(&m);
  const SubjectPointingFit f = fit_subject_movements("s", ptr, PointingOptions{}, true);
  EXPECT_EQ(f.outliers, 2u);
  EXPECT_TRUE(ms[64].outlier);
  EXPECT_TRUE(ms[65].outlier);
  // The sine sums to zero over the even grid: the kept mean is the offset 5.
  constexpr double kFitTol = 1e-6;  // the fit's frequency refinement stops at 1e-9 cycles/rev
  EXPECT_NEAR(f.bias_deg, 5.0, 1e-12);
  EXPECT_NEAR(f.fit.amplitude, 3.0, kFitTol);
  EXPECT_NEAR(f.fit.frequency, 1.0, kFitTol);
  EXPECT_NEAR(f.fit.phase, 1.0, kFitTol);
  EXPECT_NEAR(f.residual_deg2, 0.0, 1e-9);

  // within_sd by hand: ten zeros and one 10: mean 10/11, sd = sqrt((10 (10/11)^2 + (100/11)^2) / 10).
  std::vector<double> x(10, 0.0);
  x.push_back(10.0);
  const double sd = std::sqrt((10.0 * std::pow(10.0 / 11, 2) + std::pow(100.0 / 11, 2)) / 10.0);
  ASSERT_GT(10.0 - 10.0 / 11, 2.0 * sd);  // 9.09 > 2 x 3.015: the 10 is an outlier
  ASSERT_LT(10.0 / 11, 2.0 * sd);         // the zeros are not
  const std::vector<bool> keep = within_sd(x, 2.0);
  EXPECT_FALSE(keep.back());
  for (std::size_t i = 0; i < 10; ++i) EXPECT_TRUE(keep[i]);
}

std::string where_error(const std::string& text, bool trials) {
  std::istringstream in(text);
  const CsvTable t = read_csv(in, "list.csv");
  try {
    if (trials) pointing_trials_from_table(t, {{"A", make_target(0, 15)}, {"B", make_target(90, 15)}});
    else pointing_targets_from_table(t);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(PointingLists, BadTargetAndTrialListsNameFileRowAndColumn) {
  EXPECT_NE(where_error("target,angle_deg,radius_deg\nA,0,15\nB,400,15\n", false)
                .find("list.csv:3 (data row 2), column 'angle_deg'"), std::string::npos)
      << where_error("target,angle_deg,radius_deg\nA,0,15\nB,400,15\n", false);
  EXPECT_NE(where_error("target,angle_deg,radius_deg\nA,0,15\nB,10,x\n", false).find("column 'radius_deg'"),
            std::string::npos);
  EXPECT_NE(where_error("target,angle_deg,radius_deg\nA,0,15\nA,10,15\n", false).find("repeated target label"),
            std::string::npos);
  EXPECT_NE(where_error("target,angle_deg\nA,0\n", false).find("radius_deg"), std::string::npos);
  EXPECT_NE(where_error("target,angle_deg,radius_deg,x\nA,0,15,1\n", false).find("unknown column 'x'"),
            std::string::npos);
  EXPECT_NE(where_error("target,start_s,end_s\nA,0,1\nC,2,3\n", true)
                .find("list.csv:3 (data row 2), column 'target'"), std::string::npos);
  EXPECT_NE(where_error("target,start_s,end_s\nA,0,1\nB,0.5,3\n", true).find("column 'start_s'"),
            std::string::npos);
  EXPECT_NE(where_error("target,start_s,end_s\nA,2,1\n", true).find("column 'end_s'"), std::string::npos);
}

TEST(PointingLists, BadRecordingRefusedWithFileRowAndColumn) {
  test::TempDir dir;
  std::string text = "time,alpha,beta,gamma\n";
  for (int i = 0; i < 20; ++i) text += std::to_string(0.01 * i) + ",0," + (i == 4 ? "zero" : "0") + ",0\n";
  const std::string path = dir.write("rec.csv", text);
  try {
    read_recording(path);
    FAIL() << "accepted";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("rec.csv"), std::string::npos) << m;
    EXPECT_NE(m.find("row 5"), std::string::npos) << m;
    EXPECT_NE(m.find("column 'beta'"), std::string::npos) << m;
  }
}

TEST(PointingFitsFormat, TableThreeOneRoundTripsAndGivesTheSameVerdicts) {
  const std::string original = std::string(WRISTLAB_SOURCE_DIR) + "/data/table-3-1-experimental-fits.csv";
  const ExperimentalFits a = load_experimental_fits(original);
  std::ostringstream out;
  write_subject_fits_csv(out, a.subjects, "Table 3-1 written by the pointing analysis");
  std::istringstream in(out.str());
  const ExperimentalFits b = read_experimental_fits(in, "written.csv");
  ASSERT_EQ(a.subjects.size(), b.subjects.size());
  for (std::size_t i = 0; i < a.subjects.size(); ++i) {
    EXPECT_EQ(a.subjects[i].subject, b.subjects[i].subject);
    EXPECT_EQ(a.subjects[i].amplitude_deg, b.subjects[i].amplitude_deg);
    EXPECT_EQ(a.subjects[i].frequency_cycles_per_rev, b.subjects[i].frequency_cycles_per_rev);
    EXPECT_EQ(a.subjects[i].phase_deg, b.subjects[i].phase_deg);
    EXPECT_EQ(a.subjects[i].residual, b.subjects[i].residual);
  }
  EXPECT_EQ(a.amplitude_deg.mean, b.amplitude_deg.mean);
  EXPECT_EQ(a.phase_deg.sd, b.phase_deg.sd);
  // The written mean and sd rows are the statistics of the subject rows, and agree with the
  // thesis's rows up to the rounding of the listed fits (3 significant digits: the mean of ten
  // values rounded at 0.005 moves by up to 0.005, their SD by about as much).
  constexpr double kThesisRoundingTol = 0.006;
  ASSERT_TRUE(b.listed_mean && b.listed_sd);
  EXPECT_DOUBLE_EQ(b.listed_mean->amplitude_deg, b.amplitude_deg.mean);
  EXPECT_DOUBLE_EQ(b.listed_sd->frequency_cycles_per_rev, b.frequency_cycles_per_rev.sd);
  EXPECT_NEAR(b.listed_mean->amplitude_deg, a.listed_mean->amplitude_deg, kThesisRoundingTol);
  EXPECT_NEAR(b.listed_sd->frequency_cycles_per_rev, a.listed_sd->frequency_cycles_per_rev, kThesisRoundingTol);

  // The redundancy study fed with either file gives the same verdicts.
  test::TempDir dir;
  const std::string written = dir.write("fits.csv", out.str());
  const auto verdicts = [&](const std::string& fits) {
    const std::string text = "study = \"t\"\n[targets]\ncount = 24\n[hypotheses]\nrun = [\"path_length\", \"interaction\"]\n"
                             "[comparison]\nfits = \"" + fits + "\"\nthesis = \"none\"\n";
    const StudyConfig c = parse_study_config(text, "t.toml", dir.path().string());
    const StudyResult r = run_study(c);
    std::string s;
    for (const HypothesisResult& h : r.points[0].hypotheses)
      s += h.name + ":" + std::to_string(h.verdict.frequency) + std::to_string(h.verdict.amplitude) +
           std::to_string(h.verdict.phase) + " " + h.verdict.frequency_reason + " " + h.verdict.phase_reason + "; ";
    return s;
  };
  EXPECT_EQ(verdicts(original), verdicts(written));
}

}  // namespace
}  // namespace wristlab
