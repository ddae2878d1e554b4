#include "wristlab/study/experiment.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "wristlab/common/error.hpp"
#include "wristlab/common/units.hpp"

namespace wristlab {
namespace {

const std::string kFits = std::string(WRISTLAB_SOURCE_DIR) + "/data/table-3-1-experimental-fits.csv";
const std::string kThesis = std::string(WRISTLAB_SOURCE_DIR) + "/data/thesis-chapter3.toml";

// Throws the InputError of `text` read as a fits table and returns its message.
std::string fits_error(const std::string& text) {
  std::istringstream in(text);
  try {
    read_experimental_fits(in, "fits.csv");
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

const char* kHeader = "subject,amplitude_deg,frequency_cycles_per_rev,phase_deg,residual\n";

TEST(ExperimentalFits, ProjectCopyOfTable31MatchesItsOwnSummaryRows) {
  const ExperimentalFits e = load_experimental_fits(kFits);
  ASSERT_EQ(e.subjects.size(), 10u);
  EXPECT_EQ(e.subjects[6].subject, "7");
  EXPECT_DOUBLE_EQ(e.subjects[6].phase_deg, 1.0);
  ASSERT_TRUE(e.listed_mean && e.listed_sd);
  // The thesis prints the mean and SD rows to 3 significant digits: our statistics over the
  // subject rows must round to them (half a unit in the last printed digit unless noted).
  // Amplitude mean: 1.7155 is printed 1.71 (rounded down), so allow one unit in the last digit.
  constexpr double kThesisRoundingOfAmplitudeMean = 0.01;
  EXPECT_NEAR(e.amplitude_deg.mean, e.listed_mean->amplitude_deg, kThesisRoundingOfAmplitudeMean);
  EXPECT_NEAR(e.frequency_cycles_per_rev.mean, e.listed_mean->frequency_cycles_per_rev, 0.005);
  EXPECT_NEAR(e.phase_deg.mean, e.listed_mean->phase_deg, 0.5);
  EXPECT_NEAR(e.amplitude_deg.sd, e.listed_sd->amplitude_deg, 0.0005);
  // Frequency SD: the sample SD is 0.3445, printed 0.343 (the thesis rounded differently).
  constexpr double kThesisRoundingOfFrequencySd = 0.002;
  EXPECT_NEAR(e.frequency_cycles_per_rev.sd, e.listed_sd->frequency_cycles_per_rev,
              kThesisRoundingOfFrequencySd);
  EXPECT_NEAR(e.phase_deg.sd, e.listed_sd->phase_deg, 0.5);
}

TEST(ExperimentalFits, ResidualColumnIsOptionalAndColumnsMayBeReordered) {
  std::istringstream in("# comment\nphase_deg,subject,frequency_cycles_per_rev,amplitude_deg\n"
                        "10,a,1,2\n\n# another comment\n20,b,1.5,4\n15,Mean,1.25,3\n");
  const ExperimentalFits e = read_experimental_fits(in, "x.csv");
  ASSERT_EQ(e.subjects.size(), 2u);
  EXPECT_TRUE(std::isnan(e.subjects[0].residual));
  EXPECT_DOUBLE_EQ(e.amplitude_deg.mean, 3.0);
  EXPECT_DOUBLE_EQ(e.amplitude_deg.sd, std::sqrt(2.0));  // (2, 4): sample SD sqrt(2)
  EXPECT_DOUBLE_EQ(e.phase_deg.mean, 15.0);
  ASSERT_TRUE(e.listed_mean);
  EXPECT_FALSE(e.listed_sd);
}

TEST(ExperimentalFits, ErrorsNameFileLineAndColumn) {
  EXPECT_EQ(fits_error(std::string(kHeader) + "1,1,1,10,0\n2,x,1,10,0\n"),
            "fits.csv:3 (data row 2), column 'amplitude_deg': 'x' is not a number");
  EXPECT_EQ(fits_error(std::string(kHeader) + "1,1,1,10,0\n2,1,1,360,0\n"),
            "fits.csv:3 (data row 2), column 'phase_deg': phase must be in [0, 360)");
  EXPECT_EQ(fits_error(std::string(kHeader) + "1,-1,1,10,0\n2,1,1,10,0\n"),
            "fits.csv:2 (data row 1), column 'amplitude_deg': amplitude must be >= 0");
  EXPECT_EQ(fits_error(std::string(kHeader) + "1,1,0,10,0\n2,1,1,10,0\n"),
            "fits.csv:2 (data row 1), column 'frequency_cycles_per_rev': frequency must be > 0");
  EXPECT_EQ(fits_error(std::string(kHeader) + "1,1,1,10,0\n1,1,1,10,0\n"),
            "fits.csv:3 (data row 2), column 'subject': subject '1' appears twice");
  EXPECT_EQ(fits_error(std::string(kHeader) + "mean,1,1,10,0\n1,1,1,10,0\n2,1,1,1,1\nmean,1,1,1,1\n"),
            "fits.csv:5 (data row 4), column 'subject': a second 'mean' row");
  EXPECT_EQ(fits_error(std::string(kHeader) + "1,1,1,10,0\n"),
            "fits.csv: 1 subject rows; at least two are needed for a standard deviation");
  EXPECT_EQ(fits_error("subject,amplitude_deg,frequency_cycles_per_rev\n1,1,1\n"),
            "fits.csv: missing column 'phase_deg' (header: subject,amplitude_deg,frequency_cycles_per_rev)");
  EXPECT_NE(fits_error("subject,amplitude_deg,frequency_cycles_per_rev,phase_deg,comment\n")
                .find("unknown column 'comment'"),
            std::string::npos);
  EXPECT_EQ(fits_error(std::string(kHeader) + "1,1,1,10\n"),
            "fits.csv:2 (data row 1): 4 columns, the header has 5");
}

TEST(ExperimentalFits, MissingFileIsAnInputError) {
  EXPECT_THROW(load_experimental_fits("no-such-dir/fits.csv"), InputError);
}

// A fit as fit_sine() would return it, built by hand.
SineFit make_fit(double a, double b, double c_deg, double r2) {
  SineFit f;
  f.amplitude = a;
  f.frequency = b;
  f.phase = c_deg * kDeg;
  f.r_squared = r2;
  return f;
}

TEST(Verdict, ThesisNumbersGiveTheThesisMarks) {
  // Curves with the numbers Section 3.3.2 reports, against the project's Table 3-1.
  const ExperimentalFits e = load_experimental_fits(kFits);
  const Verdict interaction = compare_with_experiment(make_fit(5.9, 1.0, 131.0, 0.999), 5.9, e);
  EXPECT_TRUE(interaction.frequency && interaction.amplitude && interaction.phase)
      << interaction.frequency_reason << "; " << interaction.amplitude_reason << "; "
      << interaction.phase_reason;
  // Movement effort: about 1 cycle/rev but not sinusoidal, peak 35 deg.
  const Verdict effort = compare_with_experiment(make_fit(20.0, 1.0, 60.0, 0.6), 35.0, e);
  EXPECT_TRUE(effort.frequency);
  EXPECT_FALSE(effort.amplitude);
  EXPECT_FALSE(effort.phase);
  EXPECT_NE(effort.phase_reason.find("not sinusoidal"), std::string::npos);
  // Path length: 2 cycles/rev -> frequency fails, so the phase is not comparable.
  const Verdict path = compare_with_experiment(make_fit(1.0, 2.0, 180.0, 0.9999), 1.0, e);
  EXPECT_FALSE(path.frequency);
  EXPECT_FALSE(path.phase);
  EXPECT_NE(path.phase_reason.find("frequency differs"), std::string::npos);
  // Its 1 deg peak is closer to the experiment's 1.71 deg than interaction's 5.9 deg: a
  // magnitude rule accepts it where Table 3-2 does not (documented in docs/study.md).
  EXPECT_TRUE(path.amplitude);
}

TEST(Verdict, BoundariesFollowTheOptions) {
  const ExperimentalFits e = load_experimental_fits(kFits);
  ComparisonOptions o;
  const double f_hi = e.frequency_cycles_per_rev.mean + 2.0 * e.frequency_cycles_per_rev.sd;
  EXPECT_TRUE(compare_with_experiment(make_fit(1, f_hi - 1e-9, 115, 1), 1, e, o).frequency);
  EXPECT_FALSE(compare_with_experiment(make_fit(1, f_hi + 1e-9, 115, 1), 1, e, o).frequency);
  const double a_hi = e.amplitude_deg.mean * o.amplitude_ratio;
  EXPECT_TRUE(compare_with_experiment(make_fit(1, 1, 115, 1), a_hi * (1 - 1e-12), e, o).amplitude);
  EXPECT_FALSE(compare_with_experiment(make_fit(1, 1, 115, 1), a_hi * (1 + 1e-12), e, o).amplitude);
  // Phase distance wraps: 115.1 + 2 SD = 230.4; 350 deg is 125 deg away the short way round.
  EXPECT_TRUE(compare_with_experiment(make_fit(1, 1, 230.0, 1), 1, e, o).phase);
  EXPECT_FALSE(compare_with_experiment(make_fit(1, 1, 232.0, 1), 1, e, o).phase);
  EXPECT_FALSE(compare_with_experiment(make_fit(1, 1, 350.0, 1), 1, e, o).phase);
  EXPECT_TRUE(compare_with_experiment(make_fit(1, 1, 1.0, 1), 1, e, o).phase);  // subject 7: 114 deg
  o.phase_min_r_squared = 0.95;
  EXPECT_FALSE(compare_with_experiment(make_fit(1, 1, 115, 0.94), 1, e, o).phase);
  EXPECT_TRUE(compare_with_experiment(make_fit(1, 1, 115, 0.96), 1, e, o).phase);
  SineFit failed = make_fit(1, 1, 115, 1);
  failed.status = SineFitStatus::kTooFewPoints;
  const Verdict v = compare_with_experiment(failed, 1, e, o);
  EXPECT_FALSE(v.frequency || v.amplitude || v.phase);
}

TEST(ComparisonOptions, ValidateNamesTheOption) {
  ComparisonOptions o;
  EXPECT_EQ(o.validate(), "");
  o.amplitude_ratio = 0.5;
  EXPECT_NE(o.validate().find("amplitude_ratio"), std::string::npos);
}

TEST(ThesisReference, ProjectFileHoldsTable32) {
  const ThesisReference r = load_thesis_reference(kThesis);
  ASSERT_EQ(r.hypotheses.size(), 7u);
  const ThesisHypothesis& work = r.hypotheses.at("work");
  EXPECT_TRUE(work.frequency && work.amplitude && !work.phase);
  const ThesisHypothesis& path = r.hypotheses.at("path_length");
  EXPECT_FALSE(path.frequency || path.amplitude || path.phase);
  EXPECT_DOUBLE_EQ(*r.hypotheses.at("interaction").amplitude_deg, 5.9);
  EXPECT_DOUBLE_EQ(r.numbers.at("interaction_pointing_error_max_deg"), 2.7);
}

TEST(ThesisReference, UnknownKeyNamesFileLineAndKey) {
  const auto dir = std::filesystem::temp_directory_path() / "wristlab_experiment_test";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "ref.toml").string();
  std::ofstream(path) << "citation = \"x\"\n[hypotheses.work]\nlabel = \"W\"\namplitud_deg = 3\n";
  try {
    load_thesis_reference(path);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).substr(0, path.size() + 3), path + ":4:") << e.what();
    EXPECT_NE(std::string(e.what()).find("unknown key 'hypotheses.work.amplitud_deg'"),
              std::string::npos) << e.what();
  }
  std::filesystem::remove_all(dir);
}

TEST(VerdictTable, RendersMarksAndDisagreements) {
  ThesisHypothesis t;
  t.label = "Path Length";
  Verdict v;
  v.amplitude = true;
  const std::string table =
      render_verdict_table({{"path_length", v, &t, ""}, {"mine", Verdict{}, nullptr, "fit over 3 warned targets"}});
  EXPECT_NE(table.find("| Path Length (`path_length`) | - | X | - | - - - | no: amplitude |"),
            std::string::npos) << table;
  EXPECT_NE(table.find("| `mine` (fit over 3 warned targets) | - | - | - | (not in the thesis) | |"), std::string::npos)
      << table;
  const std::string plain = render_verdict_table({{"mine", v, nullptr, ""}});
  EXPECT_EQ(plain, "| Hypothesis | Frequency | Amplitude | Phase |\n|---|:-:|:-:|:-:|\n| `mine` | - | X | - |\n");
}

}  // namespace
}  // namespace wristlab
