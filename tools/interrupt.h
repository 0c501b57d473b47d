/** \file interrupt.h
 *  \brief What a tool leaves behind when it is interrupted (SIGINT, SIGTERM, SIGHUP): nothing
 *         partial. The handler sends SIGTERM to the registered child processes and waits for them
 *         (SIGKILL after 2 s), removes the registered files (temporary files of atomic writes),
 *         then lets the signal end the process as it would have without the handler.
 *         A forked child calls setUpChild(): it forgets its parent's registrations and dies with
 *         SIGTERM when the parent dies, even from SIGKILL (PR_SET_PDEATHSIG). PCL-free. */
#pragma once

#include <string>

#include <sys/types.h>

namespace pcl_simplex {
namespace tools {
namespace interrupt {

/** \brief Install the handler for SIGINT, SIGTERM and SIGHUP (once; later calls do nothing). */
void install();

/** \brief Remove path if the process is interrupted. \return a slot for forgetFile(), or -1 when the
 *  table (64 files) is full or path is too long. */
int addFile(const std::string& path);
/** \brief Stop removing the file of slot (done: renamed into place or removed). */
void forgetFile(int slot);

/** \brief Send SIGTERM to pid (and wait for it) if the process is interrupted. */
void addChild(pid_t pid);
/** \brief The child has been waited for. */
void forgetChild(pid_t pid);

/** \brief In a child right after fork(): forget the parent's files and children, ask for SIGTERM
 *  when the parent dies, and _exit(1) at once if the parent (pid before the fork) is already gone. */
void setUpChild(pid_t parent);

/** \brief A file registered with addFile() for the lifetime of this object. */
class RegisteredFile
{
public:
  explicit RegisteredFile(const std::string& path) : slot_(addFile(path)) {}
  ~RegisteredFile() { forgetFile(slot_); }
  RegisteredFile(const RegisteredFile&) = delete;
  RegisteredFile& operator=(const RegisteredFile&) = delete;

private:
  int slot_;
};

} // namespace interrupt
} // namespace tools
} // namespace pcl_simplex
