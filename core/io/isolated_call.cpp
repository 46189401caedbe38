#include "core/io/isolated_call.h"

#include <fcntl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <new>
#include <stdexcept>

namespace bubblesim {
namespace {

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kAddressSanitizer = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kAddressSanitizer = true;
#else
constexpr bool kAddressSanitizer = false;
#endif
#else
constexpr bool kAddressSanitizer = false;
#endif

// Sanitizer runtimes (the fuzz build) let a test harness hook their death; the child clears the
// hook so that a crash in it stays the child's. Absent in ordinary builds.
extern "C" void __sanitizer_set_death_callback(void (*callback)(void)) __attribute__((weak));

// The first byte the child writes says how `work` ended; the rest is its text.
constexpr char kReturnedTag = 'R';
constexpr char kThrewTag = 'T';
constexpr char kOutOfMemoryTag = 'M';

void writeAll(int fd, const std::string& bytes) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return;
    done += static_cast<std::size_t>(n);
  }
}

// The parent's handlers (bubblesim's stop request, a fuzzer's crash report) are not the child's.
void restoreDefaultSignals() {
  for (const int signal : {SIGSEGV, SIGBUS, SIGABRT, SIGILL, SIGFPE, SIGALRM, SIGINT, SIGTERM,
                           SIGHUP, SIGUSR1, SIGUSR2, SIGXCPU})
    std::signal(signal, SIG_DFL);
  if (__sanitizer_set_death_callback) __sanitizer_set_death_callback(nullptr);
}

void limitChild(const IsolationLimits& limits) {
  // ASan maps terabytes of shadow memory: no limit under it.
  if (limits.memory_bytes > 0 && !kAddressSanitizer) {
    const rlimit data{limits.memory_bytes, limits.memory_bytes};
    ::setrlimit(RLIMIT_DATA, &data);
  }
  if (limits.cpu_seconds > 0) {
    const rlimit cpu{limits.cpu_seconds, limits.cpu_seconds + 1};  // SIGXCPU, then SIGKILL
    ::setrlimit(RLIMIT_CPU, &cpu);
  }
  const int null = ::open("/dev/null", O_WRONLY | O_CLOEXEC);
  if (null >= 0) ::dup2(null, STDERR_FILENO);
}

[[noreturn]] void runChild(const std::function<std::string()>& work, const IsolationLimits& limits,
                           int out) {
  restoreDefaultSignals();
  limitChild(limits);
  std::string message;
  try {
    message = kReturnedTag + work();
  } catch (const std::bad_alloc&) {
    message = std::string(1, kOutOfMemoryTag);
  } catch (const std::exception& e) {
    message = kThrewTag + std::string(e.what());
  } catch (...) {
    message = kThrewTag + std::string("an exception of unknown type");
  }
  writeAll(out, message);
  ::_exit(0);  // no atexit handlers or static destructors of the parent's state
}

std::string readAll(int fd) {
  std::string bytes;
  char buffer[65536];
  while (true) {
    const ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    bytes.append(buffer, static_cast<std::size_t>(n));
  }
  return bytes;
}

IsolatedOutcome outcomeOf(int status, const std::string& bytes) {
  IsolatedOutcome outcome;
  if (WIFSIGNALED(status)) {
    const int signal = WTERMSIG(status);
    if (signal == SIGXCPU) {
      outcome.kind = IsolatedOutcome::Kind::kTooSlow;
      return outcome;
    }
    const char* name = ::strsignal(signal);
    outcome.text = "signal " + std::to_string(signal) + (name ? std::string(" (") + name + ")" : "");
    return outcome;
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 || bytes.empty()) {
    outcome.text = "exit status " + std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1);
    return outcome;
  }
  outcome.text = bytes.substr(1);
  switch (bytes[0]) {
    case kReturnedTag: outcome.kind = IsolatedOutcome::Kind::kReturned; break;
    case kThrewTag: outcome.kind = IsolatedOutcome::Kind::kThrew; break;
    case kOutOfMemoryTag: outcome.kind = IsolatedOutcome::Kind::kOutOfMemory; break;
    default: outcome.text = "an unreadable answer"; break;
  }
  return outcome;
}

}  // namespace

IsolatedOutcome runIsolated(const std::function<std::string()>& work,
                            const IsolationLimits& limits) {
  int pipe_fds[2];
  if (::pipe2(pipe_fds, O_CLOEXEC) != 0)
    throw std::runtime_error(std::string("cannot create a pipe: ") + std::strerror(errno));
  const pid_t child = ::fork();
  if (child < 0) {
    const int error = errno;
    ::close(pipe_fds[0]);
    ::close(pipe_fds[1]);
    throw std::runtime_error(std::string("cannot start a reader process: ") + std::strerror(error));
  }
  if (child == 0) {
    ::close(pipe_fds[0]);
    runChild(work, limits, pipe_fds[1]);
  }
  ::close(pipe_fds[1]);
  const std::string bytes = readAll(pipe_fds[0]);
  ::close(pipe_fds[0]);
  int status = 0;
  while (::waitpid(child, &status, 0) < 0 && errno == EINTR) {
  }
  return outcomeOf(status, bytes);
}

}  // namespace bubblesim
