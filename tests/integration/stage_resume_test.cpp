// kill -9 at random points of msk-cmc and msk-trials, then a re-run: the run resumes from its
// checkpoint and its artefact equals that of an uninterrupted run (h5diff from hdf5-tools,
// and dataset by dataset). Each test kills the same output up to four times at random times
// within the uninterrupted run's wall time, resuming each time, so a kill can land before the
// first checkpoint, between checkpoints, during a checkpoint write or just before the rename;
// at least one kill must have left a checkpoint to resume from.
// The seed of the kill times is printed (MSK_KILL_SEED replays it).
#include <gtest/gtest.h>

#include <filesystem>
#include <random>

#include "tests/common/ci_upstream.h"
#include "tests/common/kill_at_random.h"
#include "tests/common/run_tool.h"
#include "tests/common/same_datasets.h"
#include "tests/common/temp_dir.h"

namespace msk {
namespace {

namespace fs = std::filesystem;
using testing::ShellQuote;

using testing::kModel;
using testing::kCi;

class StageResume : public testing::CiUpstreamSuite {
 protected:

  // The command line of `stage` writing `out` (one thread: the slowest, so the most room).
  static std::string Command(const std::string& stage, const std::string& out) {
    std::string cmd = ShellQuote(std::string(MSK_BIN_DIR) + "/" + stage) + " --model " + ShellQuote(kModel) +
                      " --experiment " + ShellQuote(kCi) + " --threads 1 --quiet";
    if (stage == "msk-cmc") cmd += " --in " + ShellQuote(File("movements.h5"));
    if (stage == "msk-trials")
      cmd += " --condition high-precision --in " + ShellQuote(File("synergies.h5")) + " " +
             ShellQuote(File("activations.h5"));
    return cmd + " --out " + ShellQuote(out);
  }

  static void KillResumeCompare(const std::string& stage) {
    const std::string fresh = File(stage + "_fresh.h5"), out = File(stage + "_killed.h5");
    const double wall = testing::TimeCommand(Command(stage, fresh));
    ASSERT_TRUE(fs::exists(fresh)) << stage << " did not finish uninterrupted";
    const unsigned seed = testing::KillSeed();
    std::cout << stage << ": uninterrupted run " << wall << " s; kill times from MSK_KILL_SEED=" << seed << "\n";
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> when(0.0, wall);
    // Up to four kills, each resumed by the next run. A kill counts for the resume only if it left
    // a checkpoint; a run that ends before any such kill proves nothing, so its artefact is
    // removed and another time drawn (the fresh run's wall time is only an estimate of this one's).
    int interrupted = 0, resumable = 0;
    for (int draw = 0; draw < 8 && interrupted < 4; ++draw) {
      const double t = when(rng);
      bool killed = testing::RunAndKillAfter(Command(stage, out), t, File("pid"));
      const bool checkpoint = fs::exists(out + ".partial");
      // A kill that lands after the artefact's atomic rename (the process still exiting) finds a
      // whole artefact and no checkpoint: the run had finished, and the comparison below checks
      // that the artefact is whole. Any other kill must leave no artefact.
      const bool committed = killed && !checkpoint && fs::exists(out);
      if (committed) killed = false;
      std::cout << "  kill at " << t << " s: "
                << (killed ? (checkpoint ? "interrupted after a checkpoint" : "interrupted before any checkpoint")
                           : committed ? "had committed its artefact (killed while exiting)" : "had finished")
                << "\n";
      if (killed) {
        ++interrupted;
        resumable += checkpoint;
        EXPECT_FALSE(fs::exists(out)) << "a killed run must leave no artefact (kill at " << t << " s)";
        continue;
      }
      if (resumable > 0) break;  // finished by resuming: the artefact to compare
      fs::remove(out);
      interrupted = 0;
    }
    ASSERT_GT(resumable, 0) << "no kill interrupted a run after a checkpoint: the test proved nothing (seed " << seed
                            << ")";
    ASSERT_EQ(std::system((Command(stage, out) + " 2>/dev/null").c_str()), 0) << stage << " did not resume";
    EXPECT_FALSE(fs::exists(out + ".partial"));
    // Attributes hold wall times (summary JSON) and the inputs' paths; the datasets must match.
    EXPECT_EQ(testing::H5Diff(fresh, out), 0) << "h5diff " << fresh << " " << out << " (seed " << seed << ")";
    testing::ExpectSameDatasets(fresh, out);
  }
};

TEST_F(StageResume, CmcKilledAtRandomPointsResumesToTheUninterruptedArtefact) { KillResumeCompare("msk-cmc"); }

TEST_F(StageResume, TrialsKilledAtRandomPointsResumesToTheUninterruptedArtefact) { KillResumeCompare("msk-trials"); }

}  // namespace
}  // namespace msk
