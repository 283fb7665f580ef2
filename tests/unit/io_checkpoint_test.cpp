// Checkpoint/resume and crash safety of ArtefactWriter (docs/design.md §3).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <thread>

#include "pipeline/core/error.h"
#include "pipeline/io/artefact_reader.h"
#include "pipeline/io/artefact_validate.h"
#include "pipeline/io/artefact_writer.h"
#include "pipeline/io/hdf5_store.h"
#include "tests/common/synthetic_artefact.h"
#include "tests/common/temp_dir.h"

namespace msk::io {
namespace {

Provenance Prov(std::uint64_t seed = 7) {
  Provenance p;
  p.tool = "checkpoint-test";
  p.seed = seed;
  p.config = {{"trials", 5}};
  return p;
}

TEST(Checkpoint, ResumedRunEqualsUninterruptedRun) {
  testing::TempDir dir;
  // Uninterrupted.
  {
    ArtefactWriter w("trials", dir / "full.h5", Prov());
    testing::FillArtefact(w, 120, 5);
    w.Commit();
  }
  // Interrupted after 3 of 5 trials: the writer is dropped without Commit.
  {
    ArtefactWriter w("trials", dir / "resumed.h5", Prov());
    EXPECT_TRUE(w.Resume().empty());
    testing::FillArtefact(w, 120, 3);
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "resumed.h5"));
  ASSERT_TRUE(std::filesystem::exists(dir / "resumed.h5.partial"));
  {
    ArtefactReader partial(dir / "resumed.h5.partial", "trials", {true, /*allow_partial=*/true});
    EXPECT_EQ(partial.status(), "partial");
    EXPECT_EQ(partial.Instances("/trials").size(), 3u);
    EXPECT_THROW(ArtefactReader(dir / "resumed.h5.partial", "trials"), InputError);
  }
  {
    ArtefactWriter w("trials", dir / "resumed.h5", Prov());
    std::string note;
    const auto done = w.Resume(&note);
    EXPECT_EQ(done, (std::set<std::string>{"/sensitivity", "/trials/0001", "/trials/0002", "/trials/0003"})) << note;
    testing::FillArtefact(w, 120, 5, done);
    w.Commit();
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "resumed.h5.partial"));
  const ArtefactTree a = LoadHdf5(dir / "full.h5"), b = LoadHdf5(dir / "resumed.h5");
  ASSERT_EQ(a.datasets().size(), b.datasets().size());
  for (const auto& [path, d] : a.datasets()) {
    ASSERT_NE(b.find(path), nullptr) << path;
    EXPECT_EQ(d.f64, b.find(path)->f64) << path;
    EXPECT_EQ(d.i64, b.find(path)->i64) << path;
  }
  for (const auto& [path, g] : a.groups()) {
    ASSERT_TRUE(b.has_group(path)) << path;
    auto ga = g.attributes, gb = b.find_group(path)->attributes;
    ga.erase("created_by");
    gb.erase("created_by");
    EXPECT_EQ(ga, gb) << path;
  }
}

TEST(Checkpoint, CheckpointOfAnotherRunIsDiscarded) {
  testing::TempDir dir;
  {
    ArtefactWriter w("trials", dir / "x.h5", Prov(1));
    testing::FillArtefact(w, 20, 2);
  }
  ArtefactWriter w("trials", dir / "x.h5", Prov(2));
  std::string note;
  EXPECT_TRUE(w.Resume(&note).empty());
  EXPECT_NE(note.find("seed differs"), std::string::npos) << note;
  EXPECT_FALSE(std::filesystem::exists(dir / "x.h5.partial"));
}

TEST(Checkpoint, CommitRefusesIncompleteArtefact) {
  testing::TempDir dir;
  ArtefactWriter w("activations", dir / "a.h5", Prov());
  testing::FillArtefact(w, 20, 1, {"/movements/theta_y"});
  EXPECT_THROW(w.Commit(), InternalError);
  EXPECT_FALSE(std::filesystem::exists(dir / "a.h5"));
}

TEST(Checkpoint, WriterRejectsDatasetsOutsideTheSchema) {
  testing::TempDir dir;
  ArtefactWriter w("activations", dir / "a.h5", Prov());
  EXPECT_THROW(w.PutVector("/movements/theta_x/nonsense", Eigen::VectorXd::Zero(3)), InternalError);
  EXPECT_THROW(w.PutVector("/movements/theta_x/U", Eigen::VectorXd::Zero(3)), InternalError);  // rank 1 vs 2
  w.PutMatrix("/movements/theta_x/q", Eigen::MatrixXd::Zero(10, 5));
  EXPECT_THROW(w.PutMatrix("/movements/theta_x/q_d", Eigen::MatrixXd::Zero(11, 5)), InternalError);  // n_samples
  EXPECT_THROW(w.PutMatrix("/movements/theta_x/U", Eigen::MatrixXd::Constant(16, 10, 2.0)), InternalError);
}

TEST(Checkpoint, IsUpToDateComparesProvenance) {
  testing::TempDir dir;
  ArtefactWriter w("synergies", dir / "s.h5", Prov(3));
  testing::FillArtefact(w, 30);
  w.Commit();
  EXPECT_TRUE(IsUpToDate(dir / "s.h5", "synergies", Prov(3)));
  EXPECT_FALSE(IsUpToDate(dir / "s.h5", "synergies", Prov(4)));
  EXPECT_FALSE(IsUpToDate(dir / "missing.h5", "synergies", Prov(3)));
}

// A writer killed with SIGKILL at an arbitrary moment leaves no X.h5 and a
// .partial that is either absent or a valid checkpoint.
TEST(Checkpoint, SigkillMidWriteLeavesNoArtefactAndAValidOrAbsentPartial) {
  testing::TempDir dir;
  const std::string target = dir / "trials.h5";
  // Kill times spread over the first checkpoints (each ~tens of ms).
  const int delays_ms[] = {0, 1, 3, 7, 15, 30, 60, 120, 250, 400};
  int valid_partials = 0;
  for (int delay : delays_ms) {
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      try {
        ArtefactWriter w("trials", target, Prov());
        w.Resume();
        testing::FillArtefact(w, 2000, 1000);  // never finishes before the kill
        w.Commit();
      } catch (...) {
      }
      ::_exit(0);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(delay));
    ::kill(child, SIGKILL);
    int status = 0;
    ::waitpid(child, &status, 0);
    EXPECT_FALSE(std::filesystem::exists(target)) << "delay " << delay;
    if (std::filesystem::exists(target + ".partial")) {
      const ArtefactTree t = LoadHdf5(target + ".partial");  // throws if corrupt
      EXPECT_TRUE(ValidateTree(t, GetArtefactSchema("trials"), Completeness::kCheckpoint).empty());
      ++valid_partials;
    }
  }
  EXPECT_GT(valid_partials, 0) << "no kill landed after a checkpoint; the test proved nothing";
}

}  // namespace
}  // namespace msk::io
