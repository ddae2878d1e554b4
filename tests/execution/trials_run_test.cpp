// A study's trials under every way of splitting it: worker processes, shards and MPI ranks give
// the trial sets (and so the variability outputs) of one single-threaded process.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "test_support.hpp"
#include "wristlab/execution/distributed.hpp"
#include "wristlab/execution/journal.hpp"
#include "wristlab/execution/study_run.hpp"
#include "wristlab/study/config.hpp"

namespace wristlab {
namespace {

const std::string kTrialsRunConfig = R"(study = "trials-split"
[targets]
count = 4
[hypotheses]
run = ["effort", "coupled_interaction"]
[trials]
count = 5
c_sdn = 0.1
sigma_nm = [0.0, 0.01, 0.01]
bootstrap = 40
)";

void expect_same_variability(const std::string& a, const std::string& b) {
  for (const char* f : {"/variability.csv", "/variability-end.csv", "/predictions.csv"})
    EXPECT_EQ(test::read_text(a + f), test::read_text(b + f)) << f;
  EXPECT_GT(test::read_text(a + "/variability-end.csv").size(), 200u);
}

TEST(TrialsExecution, TrialSummaryRoundTripsThroughAJournalRecord) {
  Prediction p;
  auto s = std::make_shared<TrialSummary>();
  s->trials = 3;
  s->failed = 1;
  s->series = {{0.1, 0.2, 0.3, 3.0}, {1.0 / 3.0, 2e-300, 0.0, 3.0}};
  s->finals = {{0.1, -0.2, 1e-17}, {0.3, 0.0, -0.5}, {1.0 / 7.0, 2.0, 3.0}};
  p.variability = s;
  const Prediction q = parse_prediction(serialize_prediction(p), "test");
  ASSERT_TRUE(q.variability);
  EXPECT_EQ(q.variability->trials, 3);
  EXPECT_EQ(q.variability->failed, 1);
  EXPECT_EQ(q.variability->finals, s->finals);
  ASSERT_EQ(q.variability->series.size(), 2u);
  EXPECT_EQ(q.variability->series[1].ss_ucm, 1.0 / 3.0);
  EXPECT_EQ(q.variability->series[1].ss_ort, 2e-300);
}

TEST(TrialsExecution, WorkersShardsAndRanksGiveTheTrialsOfOneProcess) {
  test::TempDir dir;
  const std::string cfg = dir.write("t.toml", kTrialsRunConfig);
  const auto load_into = [&](const std::string& out) {
    StudyConfig c = load_study_config(cfg);
    c.output_dir = dir.file(out);
    return c;
  };
  const StudyConfig one = load_into("one");
  StudyExecutionOptions single;
  single.threads = 1;
  single.processes = 1;
  execute_study(one, single);
  StudyExecutionOptions workers;
  workers.processes = 2;
  const StudyConfig two = load_into("workers");
  execute_study(two, workers);
  expect_same_variability(one.output_dir, two.output_dir);
  const StudyConfig sharded = load_into("sharded");
  for (std::size_t part = 0; part < 3; ++part) {
    StudyExecutionOptions o;
    o.shard = WorkSlice{part, 3};
    execute_study(sharded, o);
  }
  merge_study_shards(sharded, 2);
  expect_same_variability(one.output_dir, sharded.output_dir);
  if (!MpiContext::built_with_mpi()) GTEST_SKIP() << "built without MPI";
  const std::string cmd = "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 mpirun --oversubscribe -np 2 '" +
                          std::string(WRISTLAB_CLI_PATH) + "' run '" + cfg + "' --threads 1 --no-plots --out '" +
                          dir.file("mpi") + "' > '" + dir.file("mpi.log") + "' 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << test::read_text(dir.file("mpi.log"));
  expect_same_variability(one.output_dir, dir.file("mpi"));
}

}  // namespace
}  // namespace wristlab
