// Studies at scale: shards, MPI ranks and interrupted runs end with the outputs of one
// uninterrupted single-process run.
#include "wristlab/execution/study_run.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "test_support.hpp"
#include "wristlab/common/error.hpp"
#include "wristlab/study/config.hpp"
#include "wristlab/study/report.hpp"

namespace wristlab {
namespace {

namespace fs = std::filesystem;
using test::read_text;
using test::TempDir;

// Fast real hypotheses, two sweep points, 24 targets: 96 items.
const std::string kConfig = R"(study = "scale"
[targets]
count = 24
[hypotheses]
run = ["coupled_interaction", "path_length"]
[sweep]
K_aa_scale = [1, 2]
)";

StudyConfig load(const TempDir& dir, const std::string& name, const std::string& out,
                 const std::string& text = kConfig) {
  StudyConfig c = load_study_config(dir.write(name, text));
  c.output_dir = dir.file(out);
  return c;
}

std::string summary_without_run(const std::string& dir) {
  nlohmann::json j = nlohmann::json::parse(read_text(dir + "/summary.json"));
  j.erase("run");
  return j.dump();
}

void expect_same_outputs(const std::string& a, const std::string& b) {
  EXPECT_EQ(read_text(a + "/predictions.csv"), read_text(b + "/predictions.csv"));
  EXPECT_EQ(read_text(a + "/report.md"), read_text(b + "/report.md"));
  EXPECT_EQ(summary_without_run(a), summary_without_run(b));
  EXPECT_FALSE(read_text(a + "/predictions.csv").empty());
  EXPECT_EQ(fs::exists(a + "/trajectories.csv"), fs::exists(b + "/trajectories.csv"));
  if (fs::exists(a + "/trajectories.csv")) {
    EXPECT_EQ(read_text(a + "/trajectories.csv"), read_text(b + "/trajectories.csv"));
  }
  EXPECT_EQ(fs::exists(a + "/variability.csv"), fs::exists(b + "/variability.csv"));
  if (fs::exists(a + "/variability.csv")) {
    EXPECT_EQ(read_text(a + "/variability.csv"), read_text(b + "/variability.csv"));
  }
}

TEST(StudyExecution, ShardsMergedEqualTheWholeRun) {
  TempDir dir;
  const StudyConfig whole = load(dir, "c.toml", "whole");
  execute_study(whole, {});
  EXPECT_FALSE(fs::exists(journal_path(whole)));  // removed once the outputs are written

  const StudyConfig sharded = load(dir, "c.toml", "sharded");
  for (std::size_t part = 0; part < 3; ++part) {
    StudyExecutionOptions o;
    o.shard = WorkSlice{part, 3};
    const auto s = execute_study(sharded, o);
    EXPECT_EQ(s.outcome, StudyExecutionSummary::Outcome::kShardWritten);
    EXPECT_EQ(s.result.computed, 32u);  // 96 items, every third
  }
  EXPECT_FALSE(fs::exists(sharded.output_dir + "/predictions.csv"));  // shards write no outputs
  merge_study_shards(sharded, 2);
  expect_same_outputs(whole.output_dir, sharded.output_dir);
}

TEST(StudyExecution, WorkerProcessesEqualOneProcess) {
  // A study with an Ipopt hypothesis (serialised within a process) run by 1, 2 and 3 forked
  // workers: the same outputs, the movements (which travel with the predictions) included,
  // and the journal is removed as after any complete run.
  const std::string text = R"(study = "workers"
[output]
trajectories = ["all"]
[targets]
count = 6
[hypotheses]
run = ["min_jerk_free", "path_length"]
)";
  TempDir dir;
  std::string first;
  for (int processes : {1, 2, 3}) {
    std::string out = "p";
    out += std::to_string(processes);  // (not "p" + ...: a false -Wrestrict of g++ 12)
    const StudyConfig c = load(dir, "w.toml", out, text);
    StudyExecutionOptions o;
    o.processes = processes;
    const StudyExecutionSummary s = execute_study(c, o);
    EXPECT_EQ(s.processes, processes);
    EXPECT_EQ(s.result.computed, 12u);
    EXPECT_FALSE(fs::exists(journal_path(c)));
    if (first.empty()) first = c.output_dir;
    else expect_same_outputs(first, c.output_dir);
  }
  EXPECT_NE(read_text(first + "/trajectories.csv").find("\n0,min_jerk_free,free,0,0,"), std::string::npos);
  // Shards carry them too.
  const StudyConfig sharded = load(dir, "w.toml", "sharded", text);
  for (std::size_t part = 0; part < 2; ++part) {
    StudyExecutionOptions o;
    o.shard = WorkSlice{part, 2};
    execute_study(sharded, o);
  }
  merge_study_shards(sharded, 1);
  expect_same_outputs(first, sharded.output_dir);
}

TEST(StudyExecution, IpoptHypothesesChooseWorkerProcesses) {
  TempDir dir;
  StudyExecutionOptions o;
  o.threads = 2;
  EXPECT_EQ(worker_processes(load(dir, "a.toml", "a"), o), 1);  // threads suffice
  // A free trajectory by Newton's solver (the default) is thread-safe: threads suffice.
  const StudyConfig newton = load(dir, "n.toml", "n", "study = \"n\"\n[hypotheses]\nrun = [\"min_torque\"]\n");
  EXPECT_EQ(worker_processes(newton, o), 1);
  // By Ipopt (MUMPS serialises) it runs in worker processes.
  const StudyConfig free = load(dir, "b.toml", "b",
                                "study = \"b\"\n[hypotheses]\nrun = [\"min_torque\"]\n[hypotheses.min_torque]\nsolver = \"ipopt\"\n");
  EXPECT_EQ(worker_processes(free, o), 2);  // one per thread
  o.processes = 1;
  EXPECT_EQ(worker_processes(free, o), 1);  // asked for none
}

TEST(StudyExecution, MergeRefusesMissingOrForeignShards) {
  TempDir dir;
  const StudyConfig c = load(dir, "c.toml", "out");
  StudyExecutionOptions o;
  o.shard = WorkSlice{0, 2};
  execute_study(c, o);
  try {
    merge_study_shards(c, 1);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("shard 2 of 2 is missing"), std::string::npos) << e.what();
  }
  // A shard of another config (its text differs) in the same folder is refused.
  StudyConfig other = load(dir, "d.toml", "out", kConfig + "# changed\n");
  o.shard = WorkSlice{1, 2};
  execute_study(other, o);
  EXPECT_THROW(merge_study_shards(c, 1), InputError);
}

TEST(StudyExecution, InterruptedRunResumesWithoutRecomputing) {
  TempDir dir;
  const StudyConfig whole = load(dir, "c.toml", "whole");
  execute_study(whole, {});

  // Stopped after 40 items, as Ctrl-C would stop it: no new item starts, finished ones are kept.
  const StudyConfig c = load(dir, "c.toml", "interrupted");
  StudyExecutionOptions o;
  o.threads = 2;
  o.max_new_items = 40;
  const auto first = execute_study(c, o);
  ASSERT_EQ(first.outcome, StudyExecutionSummary::Outcome::kInterrupted);
  ASSERT_LT(first.result.computed, study_items(c));
  EXPECT_FALSE(fs::exists(c.output_dir + "/predictions.csv"));

  StudyExecutionOptions again;
  again.resume = true;
  const auto second = execute_study(c, again);
  ASSERT_EQ(second.outcome, StudyExecutionSummary::Outcome::kWritten);
  EXPECT_EQ(second.result.reused, first.result.computed);  // nothing finished is recomputed
  EXPECT_EQ(second.result.reused + second.result.computed, study_items(c));
  expect_same_outputs(whole.output_dir, c.output_dir);
}

TEST(StudyExecution, ResumeRefusesTheJournalOfAnotherConfig) {
  TempDir dir;
  const StudyConfig c = load(dir, "c.toml", "out");
  std::atomic<bool> stop{true};  // stopped before the first item: a journal with a header only
  StudyExecutionOptions o;
  o.stop = &stop;
  EXPECT_EQ(execute_study(c, o).outcome, StudyExecutionSummary::Outcome::kInterrupted);
  const StudyConfig changed = load(dir, "c.toml", "out", kConfig + "[fit]\noffset = true\n");
  StudyExecutionOptions resume;
  resume.resume = true;
  try {
    execute_study(changed, resume);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("written for another config"), std::string::npos) << e.what();
  }
}

// 1728 fast items (interaction over 24 sweep points x 72 targets, 0.6 ms each): a run long
// enough to be killed partway.
constexpr const char* kKillConfig =
    "study = \"k\"\n[targets]\ncount = 72\n[hypotheses]\nrun = "
    "[\"interaction\"]\n[sweep]\nK_aa_scale = [1, 1.25, 1.5, 1.75, 2, 2.25, 2.5, 2.75, 3, 3.25, 3.5, "
    "3.75, 4, 4.25, 4.5, 4.75, 5, 5.5, 6, 6.5, 7, 7.5, 8, 9]\n";

// mpirun as root, any number of ranks on this machine.
std::string mpirun(int ranks) {
  std::string s = "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 mpirun --oversubscribe -np ";
  s += static_cast<char>('0' + ranks);  // (appended, not "..." + to_string: a false -Wstringop-overread of g++ 12)
  s += ' ';
  return s;
}

TEST(StudyExecution, KilledCliRunResumesToTheSameOutputs) {
  // A real kill (SIGKILL, no chance to clean up) in the middle of a CLI run.
  TempDir dir;
  const std::string cfg = dir.write("k.toml", kKillConfig);
  const std::string cli = WRISTLAB_CLI_PATH;
  ASSERT_EQ(std::system(("'" + cli + "' run '" + cfg + "' --no-plots --out '" + dir.file("whole") +
                         "' 2>/dev/null").c_str()), 0);
  const std::string out = dir.file("killed");
  // One thread, killed once the journal holds 50 of the 1728 items (0.6 ms each, several times
  // that under the sanitizers): the kill waits for the run's own progress, not for a time that
  // a slow or loaded machine may not reach (polled every 10 ms, for at most 60 s).
  const std::string journal = out + "/journal.txt";
  std::system(("'" + cli + "' run '" + cfg + "' --threads 1 --no-plots --out '" + out + "' 2>/dev/null & pid=$!; " +
               "for i in $(seq 6000); do [ -f '" + journal + "' ] && [ $(wc -l < '" + journal +
               "') -ge 51 ] && break; sleep 0.01; done; kill -KILL $pid; wait $pid")
                  .c_str());
  ASSERT_TRUE(fs::exists(out + "/journal.txt")) << "the run finished before it was killed";
  ASSERT_FALSE(fs::exists(out + "/predictions.csv"));
  const auto r = test::run_cli("run '" + cfg + "' --resume --no-plots --out '" + out + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("taken from earlier runs"), std::string::npos) << r.err;
  expect_same_outputs(dir.file("whole"), out);
}

TEST(StudyExecution, TwoMpiRanksEqualOneProcess) {
  // The ranks take items from a shared counter (dynamic scheduling): however the items fall,
  // the outputs are those of one process.
  if (!MpiContext::built_with_mpi()) GTEST_SKIP() << "built without MPI";
  TempDir dir;
  const std::string cfg = dir.write("m.toml", kConfig);
  const std::string cli = WRISTLAB_CLI_PATH;
  ASSERT_EQ(std::system(("'" + cli + "' run '" + cfg + "' --no-plots --out '" + dir.file("one") +
                         "' 2>/dev/null").c_str()), 0);
  const std::string cmd = mpirun(2) + "'" + cli + "' run '" + cfg + "' --threads 1 --no-plots --out '" + dir.file("two") +
                          "' > '" + dir.file("mpi.log") + "' 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << read_text(dir.file("mpi.log"));
  expect_same_outputs(dir.file("one"), dir.file("two"));
}

TEST(StudyExecution, KilledMpiRankResumesWithTwoRanksOrOne) {
  if (!MpiContext::built_with_mpi()) GTEST_SKIP() << "built without MPI";
  // 1728 fast items (0.6 ms each). Rank 1 of two is SIGKILLed once its journal holds 30
  // items: mpirun then ends the job; the journals keep every finished item. Resumed with two
  // ranks and (from a copy) with one process, both give the uninterrupted outputs byte for byte.
  TempDir dir;
  const std::string cfg = dir.write("k.toml", kKillConfig);
  const std::string cli = WRISTLAB_CLI_PATH;
  ASSERT_EQ(std::system(("'" + cli + "' run '" + cfg + "' --no-plots --out '" + dir.file("whole") +
                         "' 2>/dev/null").c_str()), 0);
  const std::string out = dir.file("killed"), log = dir.file("killed.log");
  const std::string journal = out + "/journal-rank-1.txt";
  // The rank to kill is the child of mpirun whose environment says rank 1 (polled every 10 ms,
  // for at most 60 s: the kill waits for the run's progress, not for a time).
  const int code = std::system((mpirun(2) + "'" + cli + "' run '" + cfg + "' --threads 1 --no-plots --out '" + out +
                                "' > '" + log + "' 2>&1 & pid=$!; for i in $(seq 6000); do [ -f '" + journal +
                                "' ] && [ $(wc -l < '" + journal + "') -ge 31 ] && break; sleep 0.01; done; " +
                                "for p in $(cat /proc/$pid/task/*/children); do tr '\\0' '\\n' < /proc/$p/environ | " +
                                "grep -qx OMPI_COMM_WORLD_RANK=1 && kill -KILL $p; done; wait $pid")
                                   .c_str());
  EXPECT_NE(code, 0) << read_text(log);  // the job ended with an error, not with outputs
  ASSERT_FALSE(fs::exists(out + "/predictions.csv")) << "the run finished before the kill";
  // mpirun's own message names the rank that died.
  EXPECT_NE(read_text(log).find("signal 9"), std::string::npos) << read_text(log);
  ASSERT_TRUE(fs::exists(journal));
  const std::string copy = dir.file("killed-copy");
  fs::copy(out, copy);

  const std::string resume2 = mpirun(2) + "'" + cli + "' run '" + cfg + "' --threads 1 --resume --no-plots --out '" +
                              out + "' > '" + dir.file("resume2.log") + "' 2>&1";
  ASSERT_EQ(std::system(resume2.c_str()), 0) << read_text(dir.file("resume2.log"));
  expect_same_outputs(dir.file("whole"), out);
  EXPECT_FALSE(fs::exists(journal));  // the journals are removed once the outputs are written

  const auto one = test::run_cli("run '" + cfg + "' --resume --no-plots --out '" + copy + "'");
  ASSERT_EQ(one.exit_code, 0) << one.err;
  EXPECT_NE(one.err.find("taken from earlier runs"), std::string::npos) << one.err;
  expect_same_outputs(dir.file("whole"), copy);
}

// Runs `config_text` on one thread, two threads, two worker processes and two MPI ranks (dynamic
// scheduling) and expects the same outputs from all four.
void expect_same_on_threads_workers_and_ranks(const std::string& config_text) {
  TempDir dir;
  const std::string cfg = dir.write("f.toml", config_text);
  const std::string cli = WRISTLAB_CLI_PATH;
  const auto run = [&](const std::string& name, const std::string& flags) {
    const auto r = test::run_cli("run '" + cfg + "' --no-plots " + flags + " --out '" + dir.file(name) + "'");
    ASSERT_EQ(r.exit_code, 0) << r.err;
  };
  run("one", "--threads 1 --processes 1");
  run("threads", "--threads 2 --processes 1");
  run("workers", "--threads 1 --processes 2");
  expect_same_outputs(dir.file("one"), dir.file("threads"));
  expect_same_outputs(dir.file("one"), dir.file("workers"));
  if (!MpiContext::built_with_mpi()) GTEST_SKIP() << "built without MPI";
  const std::string cmd = mpirun(2) + "'" + cli + "' run '" + cfg + "' --threads 1 --no-plots --out '" +
                          dir.file("ranks") + "' > '" + dir.file("mpi.log") + "' 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << read_text(dir.file("mpi.log"));
  expect_same_outputs(dir.file("one"), dir.file("ranks"));
}

TEST(StudyExecution, FreeTrajectoriesAreTheSameOnThreadsWorkersAndRanks) {
  // min_torque_change (Newton's solver, thread-safe) on 6 targets.
  expect_same_on_threads_workers_and_ranks(
      "study = \"f\"\n[targets]\ncount = 6\n[hypotheses]\nrun = [\"min_torque_change\", \"coupled_interaction\"]\n");
}

TEST(StudyExecution, StochasticControllersAndTheirTrialsAreTheSameOnThreadsWorkersAndRanks) {
  // The two stochastic controllers with their own trials (closed-loop Monte Carlo and the plan's
  // noisy trials, seeded per item): predictions, trials and the UCM outputs alike, byte for byte.
  expect_same_on_threads_workers_and_ranks(
      "study = \"s\"\n[targets]\ncount = 4\n[hypotheses]\nrun = [\"optimal_feedback\", \"minimum_variance\"]\n"
      "[trials]\ncount = 5\n");
}

TEST(StudyExecution, ShardOptionIsChecked) {
  TempDir dir;
  const std::string cfg = dir.write("c.toml", kConfig);
  const auto r = test::run_cli("run '" + cfg + "' --shard 3/2 --no-plots --out '" + dir.file("o") + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("need 1 <= I <= N"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir.file("o")));
}

}  // namespace
}  // namespace wristlab
