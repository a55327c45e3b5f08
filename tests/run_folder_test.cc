// The results folder a run owns (docs/results-folder.md), in one process: the lock refuses a
// second owner, an earlier run's files never survive into a new run, a folder that is not a
// run's is never replaced, the summary says "running" until Finish records how the run ended,
// and files are written whole. Killed runs, full disks and concurrent processes are the fault
// suite's (tests/faults/faults.py, label `faults`).

#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/resource.h>
#include <unistd.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <ancf/ancf.h>

#include "io/summary_file.h"

namespace ancf {
namespace {

namespace fs = std::filesystem;

std::string Read(const fs::path& path) {
  std::ifstream file(path);
  std::stringstream text;
  text << file.rdbuf();
  return text.str();
}

nlohmann::json Summary(const fs::path& folder) {
  return nlohmann::json::parse(Read(folder / "summary.json"));
}

// A fresh scratch folder per test.
class RunFolderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("ancf_run_folder_" + std::to_string(::getpid()) + "_" +
                                         ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override { fs::remove_all(root_); }
  fs::path root_;
};

TEST_F(RunFolderTest, SummarySaysRunningUntilFinishRecordsTheEnd) {
  const fs::path out = root_ / "out";
  RunFolder folder(out.string(), "ancf run test");
  const nlohmann::json running = Summary(out);
  EXPECT_EQ(running["status"], "running");
  EXPECT_EQ(running["run"]["pid"], ::getpid());
  EXPECT_NE(running["message"].get<std::string>().find("killed"), std::string::npos);
  WriteFileAtomically((out / "shape.csv").string(), "beam,node\nb,0\n");
  folder.Finish(RunFolder::End::kInterrupted, "stopped by SIGINT", 130);
  const nlohmann::json done = Summary(out);
  EXPECT_EQ(done["status"], "interrupted");  // the writers left no summary of their own
  EXPECT_EQ(done["run"]["state"], "interrupted");
  EXPECT_EQ(done["run"]["exit_code"], 130);
  EXPECT_EQ(done["run"]["files"], nlohmann::json({{"shape.csv", 14}}));
  EXPECT_FALSE(fs::exists(out / ".ancf-reserve"));  // its room went to the summary
}

TEST_F(RunFolderTest, FinishKeepsTheWritersSummaryAndAddsTheRecord) {
  const fs::path out = root_ / "out";
  RunFolder folder(out.string(), "ancf run test");
  WriteFileAtomically((out / "summary.json").string(), R"({"status": "converged", "steps": 3})");
  folder.Finish(RunFolder::End::kFinished, "", 0);
  const nlohmann::json done = Summary(out);
  EXPECT_EQ(done["status"], "converged");
  EXPECT_EQ(done["steps"], 3);
  EXPECT_EQ(done["run"]["state"], "finished");
  EXPECT_EQ(done["run"]["files"], nlohmann::json::object());
}

// The writers' summary keeps the "running" record until Finish: a process killed in between
// leaves a folder that still says it did not finish.
TEST_F(RunFolderTest, WritersSummaryStillSaysRunningUntilFinish) {
  const fs::path out = root_ / "out";
  RunFolder folder(out.string(), "ancf run test");
  WriteSummaryFile(out.string(), {{"status", "converged"}, {"steps", 3}});
  const nlohmann::json written = Summary(out);
  EXPECT_EQ(written["status"], "converged");
  EXPECT_EQ(written["run"]["state"], "running");
  EXPECT_EQ(written["run"]["pid"], ::getpid());
  EXPECT_NE(written["run"]["detail"].get<std::string>().find("killed"), std::string::npos);
  folder.Finish(RunFolder::End::kFinished, "", 0);
  const nlohmann::json done = Summary(out);
  EXPECT_EQ(done["steps"], 3);
  EXPECT_EQ(done["run"]["state"], "finished");
  EXPECT_FALSE(done["run"].contains("detail"));
}

// Outside a run folder the writers' summary is theirs alone.
TEST_F(RunFolderTest, SummaryOutsideARunFolderHasNoRecord) {
  WriteSummaryFile(root_.string(), {{"status", "converged"}});
  EXPECT_EQ(Summary(root_), nlohmann::json({{"status", "converged"}}));
}

TEST_F(RunFolderTest, SecondOwnerIsRefusedNamingTheFirst) {
  const fs::path out = root_ / "out";
  RunFolder first(out.string(), "ancf run first.json");
  try {
    RunFolder second(out.string(), "ancf run second.json");
    FAIL() << "a second run took a locked folder";
  } catch (const InputError& error) {
    EXPECT_EQ(error.path(), "output");
    EXPECT_NE(std::string(error.what()).find("is in use by another run (process " + std::to_string(::getpid())),
              std::string::npos)
        << error.what();
    EXPECT_NE(std::string(error.what()).find("ancf run first.json"), std::string::npos) << error.what();
  }
  EXPECT_EQ(Summary(out)["run"]["command"], "ancf run first.json");  // untouched by the refusal
}

TEST_F(RunFolderTest, EarlierRunsFilesDoNotSurvive) {
  const fs::path out = root_ / "out";
  {
    RunFolder folder(out.string(), "first");
    fs::create_directories(out / "vtk");
    WriteFileAtomically((out / "vtk" / "frame_000000.vtp").string(), "<VTKFile/>");
    WriteFileAtomically((out / "load_path.csv").string(), "step\n0\n");
    folder.Finish(RunFolder::End::kFinished, "", 0);
  }
  RunFolder folder(out.string(), "second");
  EXPECT_FALSE(fs::exists(out / "vtk"));
  EXPECT_FALSE(fs::exists(out / "load_path.csv"));
  EXPECT_EQ(Summary(out)["run"]["command"], "second");
  for (const fs::directory_entry& entry : fs::directory_iterator(root_)) {  // no leftovers beside it
    const std::string name = entry.path().filename().string();
    EXPECT_TRUE(name == "out" || name == ".out.lock") << name;
  }
}

TEST_F(RunFolderTest, FolderOfOtherFilesIsNeverReplaced) {
  const fs::path mine = root_ / "mine";
  fs::create_directories(mine);
  std::ofstream(mine / "notes.txt") << "keep me\n";
  try {
    RunFolder folder(mine.string(), "test");
    FAIL() << "a folder of other files was taken";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("holds \"notes.txt\", which is not an ancf run's file"), std::string::npos)
        << error.what();
  }
  EXPECT_EQ(Read(mine / "notes.txt"), "keep me\n");
}

TEST_F(RunFolderTest, FolderOfAnOlderRunWithoutMarkerIsReplaced) {
  const fs::path old = root_ / "old";
  fs::create_directories(old / "vtk");
  std::ofstream(old / "summary.json") << "{}";
  std::ofstream(old / "time_series.csv") << "t\n0\n";
  RunFolder folder(old.string(), "test");
  EXPECT_FALSE(fs::exists(old / "time_series.csv"));
  EXPECT_EQ(Summary(old)["status"], "running");
}

TEST_F(RunFolderTest, AtomicWritesLeaveNoTemporaryAndNameTheSystemsReason) {
  WriteFileAtomically((root_ / "a.csv").string(), "x\n");
  for (const fs::directory_entry& entry : fs::directory_iterator(root_)) {
    EXPECT_EQ(entry.path().filename(), "a.csv");
  }
  try {
    WriteFileAtomically((root_ / "missing" / "a.csv").string(), "x\n");
    FAIL() << "wrote into a folder that does not exist";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("No such file or directory"), std::string::npos) << error.what();
  }
}

// A file size limit stands in for a full disk: the append that does not fit fails with the
// system's reason and the file keeps exactly the rows before it.
TEST_F(RunFolderTest, RowFileKeepsWholeRowsWhenAWriteFails) {
  rlimit saved{};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &saved), 0);
  std::signal(SIGXFSZ, SIG_IGN);
  const fs::path path = root_ / "rows.csv";
  {
    RowFile rows(path.string());
    rows.Append("t,x\n");
    rows.Append("0,1\n");
    rlimit limit = saved;
    limit.rlim_cur = 12;  // room for the header, one row and half of the next
    ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &limit), 0);
    try {
      rows.Append("0.5,2\n");
      FAIL() << "a row beyond the file size limit was written";
    } catch (const std::runtime_error& error) {
      EXPECT_NE(std::string(error.what()).find("File too large"), std::string::npos) << error.what();
    }
    ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &saved), 0);
    rows.Append("1,3\n");  // room again: the next row follows the last whole one
  }
  std::signal(SIGXFSZ, SIG_DFL);
  EXPECT_EQ(Read(path), "t,x\n0,1\n1,3\n");
}

// SolveStatic reports every Newton iteration, and a StopRun from that report ends the solve
// at the last converged point: what an interrupt inside one long load step does.
TEST(IterationObserver, SeesEachIterationAndCanStopInsideAStep) {
  const Scene scene = ParseScene(R"({
    "beams": [{"name": "c", "start": [0, 0], "direction": [1, 0], "length": 1, "elements": 8,
               "EA": 1e7, "EI": 1, "formulation": "gerstmayr_irschik"}],
    "supports": [{"type": "clamp", "beam": "c", "node": "start"}],
    "loads": [{"type": "force", "beam": "c", "node": "end", "value": [0, -3]}],
    "analysis": {"type": "static", "load_steps": 2}
  })");
  int seen = 0;
  const StaticSummary full =
      SolveStatic(scene.model, scene.analysis.statics, nullptr, [&](const IterationReport& report) {
        EXPECT_GE(report.iteration, 1);
        ++seen;
      });
  ASSERT_TRUE(full.usable());
  // Each attempt reports every residual it evaluates before a Newton step, and the one that
  // passes the residual test when that ends it.
  EXPECT_GE(seen, full.iterations);
  EXPECT_LE(seen, full.iterations + full.steps + full.rejected_steps);
  const StaticSummary stopped =
      SolveStatic(scene.model, scene.analysis.statics, nullptr, [&](const IterationReport& report) {
        if (report.load_factor > 0.5 && report.iteration == 3) throw StopRun{"stopped by the test"};
      });
  EXPECT_EQ(stopped.status, SolveStatus::kNotConverged);
  EXPECT_EQ(stopped.message, "stopped by the test");
  EXPECT_EQ(stopped.load_factor, 0.5);  // the first step, converged; the second stopped inside
  EXPECT_EQ(stopped.path.size(), 2u);
}

}  // namespace
}  // namespace ancf
