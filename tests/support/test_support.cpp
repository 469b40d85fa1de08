#include "tests/support/test_support.hpp"

#include <gmock/gmock.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace hhv::test {
namespace {

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

CommandResult run_hhv(const std::string& args) {
  TempDir dir;
  const auto out = dir.path() / "stdout";
  const auto err = dir.path() / "stderr";
  const std::string command =
      std::string("'") + HHV_BINARY + "' " + args + " </dev/null >'" + out.string() + "' 2>'" + err.string() + "'";
  const int status = std::system(command.c_str());
  CommandResult result;
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  result.out = slurp(out);
  result.err = slurp(err);
  return result;
}

// Appends rather than `"'" + s + "'"`, which trips GCC 12's false -Wrestrict (GCC bug 105329).
std::string quoted(const std::filesystem::path& p) {
  std::string q(1, '\'');
  q.append(p.string()).push_back('\'');
  return q;
}

int line_count(const std::string& s) {
  int n = 0;
  for (char c : s) n += (c == '\n');
  return n;
}

std::filesystem::path shared_data_dir() {
  std::filesystem::path dir;
  if (const char* env = std::getenv("HHV_SHARED_DATA"); env && *env) {
    dir = env;
  } else {
    dir = std::filesystem::path(HHV_SOURCE_DIR) / ".." / "shared" / "data";
  }
  std::error_code ec;
  return std::filesystem::is_directory(dir, ec) ? std::filesystem::weakly_canonical(dir) : std::filesystem::path();
}

TempDir::TempDir() {
  static std::atomic<int> counter{0};
  path_ = std::filesystem::temp_directory_path() /
          ("hhv-test-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
  std::filesystem::create_directories(path_);
}

TempDir::~TempDir() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

std::filesystem::path TempDir::write(const std::string& name, const std::string& content) const {
  const auto p = path_ / name;
  std::ofstream(p, std::ios::binary) << content;
  return p;
}

void expect_failure(const std::string& args, int code, const std::string& expect) {
  TempDir dir;
  const auto out = dir.path() / "r.h5";
  const auto r = run_hhv(args + " -o " + quoted(out));
  EXPECT_EQ(r.exit_code, code) << args << "\n" << r.err;
  EXPECT_EQ(line_count(r.err), 1) << r.err;
  EXPECT_THAT(r.err, ::testing::HasSubstr(expect));
  EXPECT_EQ(r.out, "");
  EXPECT_FALSE(std::filesystem::exists(out));
}

}  // namespace hhv::test
