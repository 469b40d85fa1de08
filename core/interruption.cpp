#include "core/interruption.hpp"

#include <pthread.h>
#include <unistd.h>

#include <csignal>
#include <cstdlib>
#include <map>
#include <mutex>
#include <string>
#include <system_error>
#include <thread>

namespace hhv {
namespace {

struct Entry {
  std::filesystem::path path;
  bool remove = true;  // a temporary; false: a file kept on purpose
};

struct Registry {
  std::mutex mutex;
  std::map<long, Entry> entries;
  long next_id = 0;
};

// Never destroyed: the waiting thread may use it while the process exits.
Registry& registry() {
  static Registry* r = new Registry;
  return *r;
}

const char* signal_name(int sig) {
  switch (sig) {
    case SIGINT: return "SIGINT";
    case SIGTERM: return "SIGTERM";
    case SIGHUP: return "SIGHUP";
  }
  return "a signal";
}

sigset_t interruption_signals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGHUP);
  return set;
}

[[noreturn]] void clean_up_after(int sig) {
  Registry& r = registry();
  r.mutex.lock();  // and never unlocked: nothing is created or renamed into place after this
  std::string removed, kept;
  for (const auto& [id, e] : r.entries) {
    std::error_code ec;
    if (!e.remove)
      kept += (kept.empty() ? "" : ", ") + e.path.string();
    else if (std::filesystem::remove(e.path, ec))
      removed += (removed.empty() ? "" : ", ") + e.path.string();
  }
  std::string line = std::string("hhv: interrupted by ") + signal_name(sig);
  if (!removed.empty()) line += "; removed the unfinished " + removed;
  if (!kept.empty()) line += "; kept " + kept + " (run the same command again to resume)";
  line += "\n";
  [[maybe_unused]] const ssize_t written = ::write(STDERR_FILENO, line.data(), line.size());
  std::_Exit(128 + sig);  // no static destructors while the other threads still run
}

}  // namespace

void install_interruption_handlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    std::signal(SIGXFSZ, SIG_IGN);
    const sigset_t set = interruption_signals();
    pthread_sigmask(SIG_BLOCK, &set, nullptr);
    std::thread([set] {
      int sig = 0;
      while (sigwait(&set, &sig) != 0) {
      }
      clean_up_after(sig);
    }).detach();
  });
}

InterruptRegistration InterruptRegistration::create_temporary(const std::filesystem::path& path,
                                                              const std::function<void()>& create) {
  Registry& r = registry();
  std::lock_guard lock(r.mutex);
  create();
  r.entries[r.next_id] = Entry{path, true};
  return InterruptRegistration(r.next_id++);
}

InterruptRegistration InterruptRegistration::keep(const std::filesystem::path& path) {
  Registry& r = registry();
  std::lock_guard lock(r.mutex);
  r.entries[r.next_id] = Entry{path, false};
  return InterruptRegistration(r.next_id++);
}

InterruptRegistration::InterruptRegistration(InterruptRegistration&& other) noexcept : id_(other.id_) {
  other.id_ = -1;
}

InterruptRegistration& InterruptRegistration::operator=(InterruptRegistration&& other) noexcept {
  if (this != &other) {
    release();
    id_ = other.id_;
    other.id_ = -1;
  }
  return *this;
}

InterruptRegistration::~InterruptRegistration() { release(); }

void InterruptRegistration::release_after(const std::function<void()>& action) {
  Registry& r = registry();
  std::lock_guard lock(r.mutex);
  action();
  r.entries.erase(id_);
  id_ = -1;
}

void InterruptRegistration::release() {
  if (id_ < 0) return;
  Registry& r = registry();
  std::lock_guard lock(r.mutex);
  r.entries.erase(id_);
  id_ = -1;
}

}  // namespace hhv
