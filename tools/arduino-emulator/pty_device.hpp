#ifndef DDMR_TOOLS_PTY_DEVICE_HPP
#define DDMR_TOOLS_PTY_DEVICE_HPP

// The board side of a pseudo-terminal, published at a path of the test's choosing (a symlink
// to the slave), so that the host opens it as it would open /dev/ttyACM0. Used by the
// emulated Arduino (this folder) and by the simavr harness (firmware/sim, GPL-3.0, which may
// include this Apache-2.0 header). Each test passes its own path, so that tests running in
// parallel never share a device.

#include <fcntl.h>
#include <poll.h>
#include <stdlib.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>

namespace ddmr::tools {

class PtyDevice {
 public:
  PtyDevice() = default;
  PtyDevice(const PtyDevice&) = delete;
  PtyDevice& operator=(const PtyDevice&) = delete;
  ~PtyDevice() { destroy(); }

  /// Opens a non-blocking master and links `link` to its slave. False (and a message on
  /// stderr naming `who`) on failure.
  bool create(const std::string& link, const char* who) {
    master_ = posix_openpt(O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
    if (master_ < 0 || grantpt(master_) != 0 || unlockpt(master_) != 0) {
      std::fprintf(stderr, "%s: posix_openpt: %s\n", who, std::strerror(errno));
      return false;
    }
    const char* name = ptsname(master_);
    // A slave that was never opened reports no hang-up; open and close it once so that
    // connected() is false until the host opens it.
    const int slave = open(name, O_RDWR | O_NOCTTY | O_CLOEXEC);
    if (slave >= 0) {
      close(slave);
    }
    unlink(link.c_str());
    if (symlink(name, link.c_str()) != 0) {
      std::fprintf(stderr, "%s: symlink %s: %s\n", who, link.c_str(), std::strerror(errno));
      return false;
    }
    link_ = link;
    return true;
  }
  /// Closes the master and removes the link: to the host, the device was unplugged.
  void destroy() {
    if (master_ >= 0) {
      close(master_);
      master_ = -1;
    }
    if (!link_.empty()) {
      unlink(link_.c_str());
      link_.clear();
    }
  }
  /// True while the host holds the slave open (the master reports no hang-up).
  bool connected() const {
    pollfd p{master_, 0, 0};
    poll(&p, 1, 0);
    return (p.revents & POLLHUP) == 0;
  }
  int fd() const { return master_; }

 private:
  int master_ = -1;
  std::string link_;
};

}  // namespace ddmr::tools

#endif
