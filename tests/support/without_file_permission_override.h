/// @brief WithoutFilePermissionOverride: makes root obey file permissions on this thread, so read-only folders can be
/// tested where CI runs as root.
#pragma once

#include <cstdint>
#include <linux/capability.h>
#include <sys/syscall.h>
#include <unistd.h>

namespace pomeseg::test {

/// While alive, the calling thread has no CAP_DAC_OVERRIDE, CAP_DAC_READ_SEARCH or CAP_FOWNER in its effective set
/// (they stay permitted, and the destructor raises them again): a process running as root then gets EACCES from a
/// read-only folder as any user would. A no-op for other users, who have none of them. Threading: capabilities are
/// per thread in Linux; only the thread that made the object is affected, and it must also destroy it.
class WithoutFilePermissionOverride {
 public:
  WithoutFilePermissionOverride() {
    if (!capget(saved_)) {
      return;
    }
    __user_cap_data_struct lowered[2] = {saved_[0], saved_[1]};
    lowered[0].effective &= ~kOverrides;
    active_ = capset(lowered);
  }
  ~WithoutFilePermissionOverride() {
    if (active_) {
      capset(saved_);
    }
  }
  WithoutFilePermissionOverride(const WithoutFilePermissionOverride&) = delete;
  WithoutFilePermissionOverride& operator=(const WithoutFilePermissionOverride&) = delete;

  /// Whether the capabilities were lowered (false for a user without them, or where capset is refused).
  [[nodiscard]] bool active() const { return active_; }

 private:
  static constexpr std::uint32_t kOverrides =
      (1U << CAP_DAC_OVERRIDE) | (1U << CAP_DAC_READ_SEARCH) | (1U << CAP_FOWNER);

  static bool capget(__user_cap_data_struct (&data)[2]) {
    __user_cap_header_struct header{_LINUX_CAPABILITY_VERSION_3, 0};
    return syscall(SYS_capget, &header, data) == 0 && (data[0].effective & kOverrides) != 0;
  }
  static bool capset(__user_cap_data_struct (&data)[2]) {
    __user_cap_header_struct header{_LINUX_CAPABILITY_VERSION_3, 0};
    return syscall(SYS_capset, &header, data) == 0;
  }

  __user_cap_data_struct saved_[2]{};
  bool active_ = false;
};

}  // namespace pomeseg::test
