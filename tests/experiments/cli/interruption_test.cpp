// The command line interrupted or short of room (issue 19, items 3-5 and concurrent sweeps): a
// result beyond `ulimit -f` is exit 4 with one line naming the cause and no file left; a sweep whose
// checkpoint cannot grow says so (not "No such file or directory"); SIGTERM in the middle of a sweep
// is exit 143 with one line, keeps the checkpoint and leaves no temporary, and the sweep run again
// computes only what is missing; a second sweep on the same output while the first runs is refused
// (exit 2) without touching the first one's checkpoint.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <fcntl.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "tests/support/test_support.hpp"

extern char** environ;

namespace hhv {
namespace {

using test::quoted;
using test::run_hhv;
using ::testing::HasSubstr;

const std::string kGrid = "--grid-pressure 47 --grid-displacement 21 --threads 1 --cycle ece15";

std::filesystem::path smoke() { return std::filesystem::path(HHV_SOURCE_DIR) / "data/studies/smoke.toml"; }

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

int lines_in(const std::filesystem::path& p) {
  const std::string text = slurp(p);
  return static_cast<int>(std::count(text.begin(), text.end(), '\n'));
}

std::vector<std::string> names_in(const std::filesystem::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

// `argv` started in the background, stderr to `err`.
pid_t spawn(std::vector<std::string> argv, const std::filesystem::path& err) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  std::vector<char*> args;
  for (auto& a : argv) args.push_back(a.data());
  args.push_back(nullptr);
  pid_t pid = -1;
  EXPECT_EQ(posix_spawn(&pid, args[0], &actions, nullptr, args.data(), environ), 0);
  posix_spawn_file_actions_destroy(&actions);
  return pid;
}

pid_t spawn_hhv(std::vector<std::string> args, const std::filesystem::path& err) {
  args.insert(args.begin(), HHV_BINARY);
  return spawn(std::move(args), err);
}

int exit_code_of(pid_t pid) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

// `sh -c script` with $1 = the hhv binary and $2... = `args`: its exit code and stderr.
test::CommandResult run_shell(const std::string& script, const std::vector<std::string>& args,
                              const test::TempDir& dir) {
  const auto err = dir.path() / "stderr.txt";
  std::vector<std::string> argv{"/bin/sh", "-c", script, "sh", HHV_BINARY};
  argv.insert(argv.end(), args.begin(), args.end());
  test::CommandResult r;
  r.exit_code = exit_code_of(spawn(argv, err));
  r.err = slurp(err);
  std::filesystem::remove(err);
  return r;
}

// Waits (at most a minute) until the checkpoint holds its header and `records` points.
bool wait_for_records(const std::filesystem::path& checkpoint, int records) {
  for (int i = 0; i < 6000; ++i) {
    if (std::filesystem::exists(checkpoint) && lines_in(checkpoint) >= 1 + records) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

TEST(CliInterruption, AResultBeyondTheFileSizeLimitIsExit4NamingTheCauseWithNoFileLeft) {
  test::TempDir dir;
  const auto out = dir.path() / "out.h5";
  const auto r = run_shell("ulimit -f 16; exec \"$1\" dp " + kGrid + " -o \"$2\"", {out.string()}, dir);
  EXPECT_EQ(r.exit_code, 4) << r.err;
  EXPECT_EQ(test::line_count(r.err), 1) << r.err;
  EXPECT_THAT(r.err, HasSubstr("hhv: error: " + out.string() + ": cannot write: File too large"));
  EXPECT_TRUE(names_in(dir.path()).empty());  // no out.h5, no out.h5.tmp-PID
}

TEST(CliInterruption, ACheckpointThatCannotGrowNamesTheRealCause) {
  test::TempDir dir;
  const auto out = dir.path() / "out.h5";
  const auto r = run_shell("ulimit -f 2; exec \"$1\" sweep \"$2\" -o \"$3\" --quiet --threads 1",
                           {smoke().string(), out.string()}, dir);
  EXPECT_EQ(r.exit_code, 4) << r.err;
  EXPECT_EQ(test::line_count(r.err), 1) << r.err;
  EXPECT_THAT(r.err, HasSubstr(out.string() + ".checkpoint: cannot write: File too large"));
  EXPECT_EQ(names_in(dir.path()), std::vector<std::string>{"out.h5.checkpoint"});  // what was finished stays
}

TEST(CliInterruption, SigtermMidSweepExits143KeepsTheCheckpointAndTheRerunComputesOnlyWhatIsMissing) {
  test::TempDir dir;
  const auto out = dir.path() / "out.h5", cp = dir.path() / "out.h5.checkpoint", err = dir.path() / "err.txt";
  const pid_t pid = spawn_hhv({"sweep", smoke().string(), "-o", out.string(), "--threads", "1", "--quiet"}, err);
  ASSERT_TRUE(wait_for_records(cp, 1));
  ::kill(pid, SIGTERM);
  EXPECT_EQ(exit_code_of(pid), 143);
  const std::string message = slurp(err);
  EXPECT_EQ(test::line_count(message), 1) << message;
  EXPECT_THAT(message, HasSubstr("hhv: interrupted by SIGTERM; kept " + cp.string() +
                                 " (run the same command again to resume)"));
  std::filesystem::remove(err);
  EXPECT_EQ(names_in(dir.path()), std::vector<std::string>{"out.h5.checkpoint"});
  const int finished = lines_in(cp) - 1;
  ASSERT_GE(finished, 1);
  ASSERT_LT(finished, 6);

  const auto r = run_hhv("sweep " + quoted(smoke()) + " -o " + quoted(out) + " --json --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["points_resumed"], finished);
  EXPECT_EQ(j["points_computed"], 6 - finished);
  EXPECT_EQ(names_in(dir.path()), std::vector<std::string>{"out.h5"});
}

TEST(CliInterruption, ASecondSweepOnTheSameOutputIsRefusedWhileTheFirstRuns) {
  test::TempDir dir;
  // The smoke study on a finer grid: the first sweep is still running when the second starts.
  std::string text = slurp(smoke());
  text.replace(text.find("grid_pressure = 41"), 18, "grid_pressure = 201");
  const auto study = dir.write("slow.toml", text);
  const auto out = dir.path() / "out.h5", cp = dir.path() / "out.h5.checkpoint", err = dir.path() / "err.txt";
  const pid_t first = spawn_hhv({"sweep", study.string(), "-o", out.string(), "--threads", "1", "--quiet"}, err);
  ASSERT_TRUE(wait_for_records(cp, 0));
  const auto second = run_hhv("sweep " + quoted(study) + " -o " + quoted(out) + " --quiet");
  EXPECT_EQ(second.exit_code, 2) << second.err;
  EXPECT_EQ(test::line_count(second.err), 1) << second.err;
  EXPECT_THAT(second.err, HasSubstr(cp.string() + ": another sweep of the same output is running"));
  ::kill(first, SIGTERM);
  EXPECT_EQ(exit_code_of(first), 143);
  // Only the first sweep wrote to the checkpoint: its header and whole records, one per line.
  std::istringstream lines(slurp(cp));
  std::string line;
  ASSERT_TRUE(std::getline(lines, line));
  EXPECT_THAT(line, ::testing::StartsWith("hhv-sweep-checkpoint 1 "));
  while (std::getline(lines, line)) EXPECT_THAT(line, ::testing::MatchesRegex("P [0-9]+ .* ;")) << line;
}

}  // namespace
}  // namespace hhv
