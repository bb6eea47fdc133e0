/// @brief TcpSocket: a small RAII wrapper of POSIX TCP sockets with deadlines (connect, listen, accept, exact reads and
/// writes).
#pragma once

#include <chrono>
#include <cstddef>
#include <string>

namespace pomeseg::devices {

enum class IoStatus { Ok, Closed, Timeout, Error };

/// Threading: one thread uses a socket at a time, except shutdown(), which may be called from
/// another thread to wake a blocked reader.
class TcpSocket {
 public:
  TcpSocket() = default;
  explicit TcpSocket(int fd) : fd_(fd) {}
  ~TcpSocket();
  TcpSocket(TcpSocket&& other) noexcept;
  TcpSocket& operator=(TcpSocket&& other) noexcept;
  TcpSocket(const TcpSocket&) = delete;
  TcpSocket& operator=(const TcpSocket&) = delete;

  /// Connects within `timeout`; throws core::InputError naming host:port with the reason.
  [[nodiscard]] static TcpSocket connect(const std::string& host, int port, std::chrono::milliseconds timeout);
  /// A listening socket on host:port (port 0: any free port). Throws core::InputError.
  [[nodiscard]] static TcpSocket listen(const std::string& host, int port, int backlog = 16);

  /// Waits up to `timeout` for a connection; an invalid socket on timeout.
  [[nodiscard]] TcpSocket accept(std::chrono::milliseconds timeout) const;
  /// Reads exactly `size` bytes; the deadline covers the whole read.
  [[nodiscard]] IoStatus readExact(char* data, std::size_t size, std::chrono::steady_clock::time_point deadline) const;
  /// Waits until data is readable (or the peer closed) up to `timeout`.
  [[nodiscard]] IoStatus waitReadable(std::chrono::milliseconds timeout) const;
  [[nodiscard]] IoStatus writeAll(const char* data, std::size_t size,
                                  std::chrono::steady_clock::time_point deadline) const;

  [[nodiscard]] bool valid() const { return fd_ >= 0; }
  [[nodiscard]] int localPort() const;
  void shutdown() const;
  void close();

 private:
  int fd_ = -1;
};

}  // namespace pomeseg::devices
