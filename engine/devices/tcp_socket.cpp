#include "engine/devices/tcp_socket.h"

#include "engine/core/error.h"

#include <arpa/inet.h>
#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

namespace pomeseg::devices {
namespace {

int remainingMs(std::chrono::steady_clock::time_point deadline) {
  const auto left =
      std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now()).count();
  return left <= 0 ? 0 : static_cast<int>(std::min<long long>(left, 1 << 30));
}

sockaddr_in resolve(const std::string& host, int port) {
  if (port < 0 || port > 65535) {
    throw core::InputError(host + ":" + std::to_string(port), "the port must be 0..65535");
  }
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(static_cast<std::uint16_t>(port));
  const std::string name = host == "localhost" ? "127.0.0.1" : host;
  if (inet_pton(AF_INET, name.c_str(), &address.sin_addr) != 1) {
    addrinfo hints{};
    hints.ai_family = AF_INET;
    addrinfo* found = nullptr;
    if (getaddrinfo(name.c_str(), nullptr, &hints, &found) != 0 || found == nullptr) {
      throw core::InputError(host + ":" + std::to_string(port), "cannot resolve the host name");
    }
    address.sin_addr = reinterpret_cast<sockaddr_in*>(found->ai_addr)->sin_addr;
    freeaddrinfo(found);
  }
  return address;
}

}  // namespace

TcpSocket::~TcpSocket() {
  close();
}

TcpSocket::TcpSocket(TcpSocket&& other) noexcept : fd_(other.fd_) {
  other.fd_ = -1;
}

TcpSocket& TcpSocket::operator=(TcpSocket&& other) noexcept {
  if (this != &other) {
    close();
    fd_ = other.fd_;
    other.fd_ = -1;
  }
  return *this;
}

void TcpSocket::close() {
  if (fd_ >= 0) {
    ::close(fd_);
    fd_ = -1;
  }
}

void TcpSocket::shutdown() const {
  if (fd_ >= 0) {
    ::shutdown(fd_, SHUT_RDWR);
  }
}

TcpSocket TcpSocket::connect(const std::string& host, int port, std::chrono::milliseconds timeout) {
  const std::string subject = host + ":" + std::to_string(port);
  const sockaddr_in address = resolve(host, port);
  TcpSocket socket(::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0));
  if (!socket.valid()) {
    throw core::InputError(subject, std::string("cannot create a socket: ") + std::strerror(errno));
  }
  if (::connect(socket.fd_, reinterpret_cast<const sockaddr*>(&address), sizeof address) != 0) {
    if (errno != EINPROGRESS) {
      throw core::InputError(subject, std::string("cannot connect: ") + std::strerror(errno));
    }
    pollfd p{socket.fd_, POLLOUT, 0};
    const int ready = ::poll(&p, 1, static_cast<int>(timeout.count()));
    if (ready <= 0) {
      throw core::InputError(subject, "cannot connect: no answer within " + std::to_string(timeout.count()) + " ms");
    }
    int error = 0;
    socklen_t length = sizeof error;
    getsockopt(socket.fd_, SOL_SOCKET, SO_ERROR, &error, &length);
    if (error != 0) {
      throw core::InputError(subject, std::string("cannot connect: ") + std::strerror(error));
    }
  }
  const int one = 1;
  setsockopt(socket.fd_, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
  return socket;
}

TcpSocket TcpSocket::listen(const std::string& host, int port, int backlog) {
  const std::string subject = host + ":" + std::to_string(port);
  const sockaddr_in address = resolve(host, port);
  TcpSocket socket(::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0));
  if (!socket.valid()) {
    throw core::InputError(subject, std::string("cannot create a socket: ") + std::strerror(errno));
  }
  const int one = 1;
  setsockopt(socket.fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  if (::bind(socket.fd_, reinterpret_cast<const sockaddr*>(&address), sizeof address) != 0) {
    throw core::InputError(subject, std::string("cannot listen: ") + std::strerror(errno));
  }
  if (::listen(socket.fd_, backlog) != 0) {
    throw core::InputError(subject, std::string("cannot listen: ") + std::strerror(errno));
  }
  return socket;
}

TcpSocket TcpSocket::accept(std::chrono::milliseconds timeout) const {
  pollfd p{fd_, POLLIN, 0};
  if (::poll(&p, 1, static_cast<int>(timeout.count())) <= 0) {
    return {};
  }
  TcpSocket client(::accept4(fd_, nullptr, nullptr, SOCK_CLOEXEC | SOCK_NONBLOCK));
  if (client.valid()) {
    const int one = 1;
    setsockopt(client.fd_, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
  }
  return client;
}

IoStatus TcpSocket::waitReadable(std::chrono::milliseconds timeout) const {
  pollfd p{fd_, POLLIN, 0};
  const int ready = ::poll(&p, 1, static_cast<int>(timeout.count()));
  if (ready == 0) {
    return IoStatus::Timeout;
  }
  if (ready < 0) {
    return errno == EINTR ? IoStatus::Timeout : IoStatus::Error;
  }
  return IoStatus::Ok;
}

IoStatus TcpSocket::readExact(char* data, std::size_t size, std::chrono::steady_clock::time_point deadline) const {
  std::size_t done = 0;
  while (done < size) {
    const ssize_t n = ::recv(fd_, data + done, size - done, 0);
    if (n > 0) {
      done += static_cast<std::size_t>(n);
      continue;
    }
    if (n == 0) {
      return IoStatus::Closed;
    }
    if (errno == EINTR) {
      continue;
    }
    if (errno != EAGAIN && errno != EWOULDBLOCK) {
      return IoStatus::Error;
    }
    pollfd p{fd_, POLLIN, 0};
    const int ready = ::poll(&p, 1, remainingMs(deadline));
    if (ready == 0) {
      return IoStatus::Timeout;
    }
    if (ready < 0 && errno != EINTR) {
      return IoStatus::Error;
    }
  }
  return IoStatus::Ok;
}

IoStatus TcpSocket::writeAll(const char* data, std::size_t size, std::chrono::steady_clock::time_point deadline) const {
  std::size_t done = 0;
  while (done < size) {
    const ssize_t n = ::send(fd_, data + done, size - done, MSG_NOSIGNAL);
    if (n > 0) {
      done += static_cast<std::size_t>(n);
      continue;
    }
    if (n < 0 && errno == EINTR) {
      continue;
    }
    if (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK) {
      return errno == EPIPE || errno == ECONNRESET ? IoStatus::Closed : IoStatus::Error;
    }
    pollfd p{fd_, POLLOUT, 0};
    const int ready = ::poll(&p, 1, remainingMs(deadline));
    if (ready == 0) {
      return IoStatus::Timeout;
    }
    if (ready < 0 && errno != EINTR) {
      return IoStatus::Error;
    }
  }
  return IoStatus::Ok;
}

int TcpSocket::localPort() const {
  sockaddr_in address{};
  socklen_t length = sizeof address;
  if (getsockname(fd_, reinterpret_cast<sockaddr*>(&address), &length) != 0) {
    return -1;
  }
  return ntohs(address.sin_port);
}

}  // namespace pomeseg::devices
