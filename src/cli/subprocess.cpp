#include "cli/subprocess.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <mutex>
#include <set>

namespace tampc::cli {

namespace {

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kCanLimitMemory = false;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kCanLimitMemory = false;
#else
constexpr bool kCanLimitMemory = true;
#endif
#else
constexpr bool kCanLimitMemory = true;
#endif

std::mutex childrenMutex;
std::set<pid_t> children;

// Reads what is available from `fd` into `into`; false at end of file.
bool drain(int fd, std::string& into, std::size_t limit, bool& tooMuch) {
  char buffer[65536];
  ssize_t n = read(fd, buffer, sizeof buffer);
  if (n <= 0) return n < 0 && errno == EINTR;
  if (into.size() + std::size_t(n) > limit) {
    tooMuch = true;
    return false;
  }
  into.append(buffer, std::size_t(n));
  return true;
}

}  // namespace

ChildResult runSelf(const std::vector<std::string>& args, const std::string& workdir, const ChildLimits& limits) {
  ChildResult result;
  auto start = std::chrono::steady_clock::now();
  // Everything the child needs is prepared before fork: between fork and exec only
  // async-signal-safe calls are allowed in a multithreaded process.
  std::vector<std::string> words{"tampc"};
  words.insert(words.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& w : words) argv.push_back(w.data());
  argv.push_back(nullptr);
  int outPipe[2], errPipe[2];
  if (pipe2(outPipe, O_CLOEXEC) != 0) return result;
  if (pipe2(errPipe, O_CLOEXEC) != 0) {
    close(outPipe[0]), close(outPipe[1]);
    return result;
  }
  rlimit memory{limits.memoryBytes, limits.memoryBytes};
  pid_t pid = fork();
  if (pid == 0) {
    dup2(outPipe[1], 1);
    dup2(errPipe[1], 2);
    int null = open("/dev/null", O_RDONLY);
    if (null >= 0) dup2(null, 0);
    if (chdir(workdir.c_str()) != 0) _exit(127);
    if (kCanLimitMemory) setrlimit(RLIMIT_AS, &memory);
    execv("/proc/self/exe", argv.data());
    _exit(127);
  }
  close(outPipe[1]);
  close(errPipe[1]);
  if (pid < 0) {
    close(outPipe[0]), close(errPipe[0]);
    return result;
  }
  {
    std::lock_guard lock(childrenMutex);
    children.insert(pid);
  }
  auto deadline = start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                              std::chrono::duration<double>(limits.seconds));
  bool outOpen = true, errOpen = true;
  while (outOpen || errOpen) {
    auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) {
      result.timedOut = true;
      break;
    }
    pollfd fds[2] = {{outOpen ? outPipe[0] : -1, POLLIN, 0}, {errOpen ? errPipe[0] : -1, POLLIN, 0}};
    int ready = poll(fds, 2, int(std::min<long long>(left.count(), 1000)));
    if (ready < 0 && errno != EINTR) break;
    if (outOpen && (fds[0].revents & (POLLIN | POLLHUP | POLLERR)))
      outOpen = drain(outPipe[0], result.out, limits.maxOutput, result.tooMuchOutput);
    if (errOpen && (fds[1].revents & (POLLIN | POLLHUP | POLLERR)))
      errOpen = drain(errPipe[0], result.err, limits.maxOutput, result.tooMuchOutput);
    if (result.tooMuchOutput) break;
  }
  if (outOpen || errOpen) kill(pid, SIGKILL);
  close(outPipe[0]);
  close(errPipe[0]);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  {
    std::lock_guard lock(childrenMutex);
    children.erase(pid);
  }
  if (!result.timedOut && !result.tooMuchOutput && WIFEXITED(status)) result.exitCode = WEXITSTATUS(status);
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

void killChildren() {
  std::lock_guard lock(childrenMutex);
  for (pid_t pid : children) kill(pid, SIGKILL);
}

}  // namespace tampc::cli
