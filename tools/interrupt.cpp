#include "interrupt.h"

#include <cerrno>
#include <csignal>
#include <cstring>
#include <ctime>

#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

namespace pcl_simplex {
namespace tools {
namespace interrupt {

namespace {

constexpr int kMaxFiles = 64;
constexpr int kMaxChildren = 16;
constexpr std::size_t kMaxPath = 4096;
constexpr int kSignals[] = {SIGINT, SIGTERM, SIGHUP};

// Written by the main thread, read by the handler: a slot's path is complete before it is marked used.
struct FileSlot
{
  volatile sig_atomic_t used = 0;
  char path[kMaxPath] = {0};
};
FileSlot g_files[kMaxFiles];
volatile sig_atomic_t g_children[kMaxChildren] = {0}; // pid, 0 = free
volatile sig_atomic_t g_installed = 0;
volatile sig_atomic_t g_handling = 0;

void
sleepMs(long ms)
{
  struct timespec t = {0, ms * 1000000L};
  while (nanosleep(&t, &t) != 0 && errno == EINTR) {
  }
}

/** Only async-signal-safe calls: kill, waitpid, nanosleep, unlink, signal, raise. */
void
onSignal(int sig)
{
  const int saved_errno = errno;
  if (g_handling) {
    errno = saved_errno;
    return;
  }
  g_handling = 1;
  pid_t children[kMaxChildren];
  for (int i = 0; i < kMaxChildren; ++i) {
    children[i] = static_cast<pid_t>(g_children[i]);
    if (children[i] > 0)
      kill(children[i], SIGTERM);
  }
  for (int waited = 0; waited < 200; ++waited) { // 2 s for the children to clean up after themselves
    bool running = false;
    for (pid_t& pid : children)
      if (pid > 0) {
        const pid_t r = waitpid(pid, nullptr, WNOHANG);
        if (r == pid || (r < 0 && errno == ECHILD))
          pid = 0;
        else
          running = true;
      }
    if (!running)
      break;
    sleepMs(10);
  }
  for (pid_t pid : children)
    if (pid > 0) {
      kill(pid, SIGKILL);
      while (waitpid(pid, nullptr, 0) < 0 && errno == EINTR) {
      }
    }
  for (FileSlot& f : g_files)
    if (f.used)
      unlink(f.path);
  signal(sig, SIG_DFL);
  raise(sig); // delivered when the handler returns: the process ends as without the handler
  errno = saved_errno;
}

} // namespace

void
install()
{
  if (g_installed)
    return;
  g_installed = 1;
  struct sigaction action;
  std::memset(&action, 0, sizeof(action));
  action.sa_handler = onSignal;
  sigemptyset(&action.sa_mask);
  for (int s : kSignals)
    sigaddset(&action.sa_mask, s);
  for (int s : kSignals)
    sigaction(s, &action, nullptr);
}

int
addFile(const std::string& path)
{
  if (path.size() >= kMaxPath)
    return -1;
  for (int i = 0; i < kMaxFiles; ++i)
    if (!g_files[i].used) {
      std::memcpy(g_files[i].path, path.c_str(), path.size() + 1);
      g_files[i].used = 1;
      return i;
    }
  return -1;
}

void
forgetFile(int slot)
{
  if (slot >= 0 && slot < kMaxFiles)
    g_files[slot].used = 0;
}

void
addChild(pid_t pid)
{
  for (int i = 0; i < kMaxChildren; ++i)
    if (g_children[i] == 0) {
      g_children[i] = pid;
      return;
    }
}

void
forgetChild(pid_t pid)
{
  for (int i = 0; i < kMaxChildren; ++i)
    if (g_children[i] == pid)
      g_children[i] = 0;
}

void
setUpChild(pid_t parent)
{
  for (FileSlot& f : g_files)
    f.used = 0;
  for (int i = 0; i < kMaxChildren; ++i)
    g_children[i] = 0;
  prctl(PR_SET_PDEATHSIG, SIGTERM);
  if (getppid() != parent) // the parent died before prctl(): no signal will come
    _exit(1);
}

} // namespace interrupt
} // namespace tools
} // namespace pcl_simplex
