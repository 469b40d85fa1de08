// Interruptions and failed writes leave nothing behind (core/interruption.hpp, core/output_file.hpp,
// core/result_file.hpp): SIGINT, SIGTERM and SIGHUP while an output is being written remove its
// temporary, name the signal and a kept file on one line and end with 128 + the signal; a write
// beyond the file-size limit is an OutputError naming the cause, with no temporary left and the
// earlier file untouched; temporaries of dead processes are cleaned by the next write of the same
// output, those of live processes are not. Each case runs in a forked child (handlers, rlimits).
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <fstream>
#include <functional>
#include <sstream>
#include <vector>

#include "core/error.hpp"
#include "core/interruption.hpp"
#include "core/output_file.hpp"
#include "core/result_file.hpp"
#include "tests/support/test_support.hpp"

namespace hhv {
namespace {

using ::testing::HasSubstr;

struct ChildResult {
  int status = 0;    // waitpid's
  std::string err;   // what the child wrote on stderr
};

// Runs `body` in a forked child with stderr captured; the child exits 0 when `body` returns.
ChildResult in_child(const std::function<void()>& body) {
  int pipe_fds[2];
  EXPECT_EQ(::pipe(pipe_fds), 0);
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::close(pipe_fds[0]);
    ::dup2(pipe_fds[1], STDERR_FILENO);
    try {
      body();
    } catch (const std::exception& e) {
      const std::string line = std::string("exception: ") + e.what() + "\n";
      [[maybe_unused]] auto n = ::write(STDERR_FILENO, line.data(), line.size());
      std::_Exit(99);
    }
    std::_Exit(0);
  }
  ::close(pipe_fds[1]);
  ChildResult r;
  char buffer[4096];
  for (ssize_t n; (n = ::read(pipe_fds[0], buffer, sizeof buffer)) > 0;) r.err.append(buffer, static_cast<std::size_t>(n));
  ::close(pipe_fds[0]);
  ::waitpid(pid, &r.status, 0);
  return r;
}

std::vector<std::string> names_in(const std::filesystem::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

class Interruption : public ::testing::TestWithParam<int> {};

TEST_P(Interruption, RemovesTheTemporaryNamesWhatIsKeptAndExitsWith128PlusTheSignal) {
  const int sig = GetParam();
  test::TempDir dir;
  const auto out = dir.path() / "out.h5", kept = dir.path() / "out.h5.checkpoint";
  std::ofstream(kept) << "kept\n";
  const ChildResult r = in_child([&] {
    install_interruption_handlers();
    const auto own = temporary_path_for(out);
    const InterruptRegistration writing =
        InterruptRegistration::create_temporary(own, [&] { std::ofstream(own) << "half a file"; });
    const InterruptRegistration keep = InterruptRegistration::keep(kept);
    ::kill(::getpid(), sig);
    for (;;) ::pause();  // the handling thread ends the process
  });
  ASSERT_TRUE(WIFEXITED(r.status)) << r.err;
  EXPECT_EQ(WEXITSTATUS(r.status), 128 + sig);
  EXPECT_EQ(test::line_count(r.err), 1) << r.err;
  const char* name = sig == SIGINT ? "SIGINT" : sig == SIGTERM ? "SIGTERM" : "SIGHUP";
  EXPECT_THAT(r.err, HasSubstr(std::string("hhv: interrupted by ") + name + "; removed the unfinished "));
  EXPECT_THAT(r.err, HasSubstr(dir.path().string() + "/out.h5.tmp-"));
  EXPECT_THAT(r.err, HasSubstr("; kept " + kept.string() + " (run the same command again to resume)"));
  EXPECT_EQ(names_in(dir.path()), std::vector<std::string>{"out.h5.checkpoint"});  // no temporary, no out.h5
}

INSTANTIATE_TEST_SUITE_P(Signals, Interruption, ::testing::Values(SIGINT, SIGTERM, SIGHUP));

// The file-size limit of `ulimit -f`: with SIGXFSZ ignored (as the handlers do) write(2) fails with EFBIG.
void limit_file_size(rlim_t bytes) {
  std::signal(SIGXFSZ, SIG_IGN);
  const rlimit limit{bytes, bytes};
  ::setrlimit(RLIMIT_FSIZE, &limit);
}

TEST(OutputFile, AWriteBeyondTheFileSizeLimitNamesTheCauseAndLeavesTheEarlierFile) {
  test::TempDir dir;
  const auto out = dir.write("out.csv", "earlier\n");
  const ChildResult r = in_child([&] {
    limit_file_size(16384);
    try {
      write_file_atomically(out, std::string(100000, 'x'));
    } catch (const OutputError& e) {
      std::fprintf(stderr, "%s\n", e.what());
      std::_Exit(4);
    }
  });
  ASSERT_TRUE(WIFEXITED(r.status)) << r.err;
  EXPECT_EQ(WEXITSTATUS(r.status), 4) << r.err;
  EXPECT_THAT(r.err, HasSubstr(out.string() + ": cannot write: File too large"));
  EXPECT_EQ(names_in(dir.path()), std::vector<std::string>{"out.csv"});
  EXPECT_EQ(slurp(out), "earlier\n");
}

TEST(ResultFile, AnHdf5WriteBeyondTheFileSizeLimitIsAnOutputErrorNamingTheCause) {
  test::TempDir dir;
  const auto out = dir.path() / "out.h5";
  const ChildResult r = in_child([&] {
    limit_file_size(16384);
    try {
      ResultFile f(out, "test", "");
      f.write_series("x", std::vector<double>(100000, 1.0), "1");
      f.commit();
    } catch (const OutputError& e) {
      std::fprintf(stderr, "%s\n", e.what());
      std::_Exit(4);
    }
  });
  ASSERT_TRUE(WIFEXITED(r.status)) << r.err;
  EXPECT_EQ(WEXITSTATUS(r.status), 4) << r.err;
  EXPECT_THAT(r.err, HasSubstr(out.string() + ": cannot write: File too large"));
  EXPECT_TRUE(names_in(dir.path()).empty());
}

TEST(OutputFile, TemporariesOfDeadProcessesAreRemovedByTheNextWriteOfTheSameOutput) {
  test::TempDir dir;
  const pid_t dead = ::fork();
  if (dead == 0) std::_Exit(0);
  ::waitpid(dead, nullptr, 0);  // reaped: its PID names no process now
  const std::string alive = std::to_string(::getppid());
  dir.write("out.h5.tmp-" + std::to_string(dead), "stale");
  dir.write("out.h5.tmp-" + alive, "a live process's");
  dir.write("other.h5.tmp-" + std::to_string(dead), "another output's");
  dir.write("out.h5.tmp-notapid", "not ours");
  ResultFile f(dir.path() / "out.h5", "test", "");
  f.commit();  // cleans before it writes its own
  std::vector<std::string> want{"other.h5.tmp-" + std::to_string(dead), "out.h5", "out.h5.tmp-" + alive,
                                "out.h5.tmp-notapid"};
  std::sort(want.begin(), want.end());
  EXPECT_EQ(names_in(dir.path()), want);
}

}  // namespace
}  // namespace hhv
