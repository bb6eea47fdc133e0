/// @brief ArmdServer: pomeseg-armd's TCP front end — one thread per client, strict validation, size caps, timeouts,
/// optional token.
#pragma once

#include "engine/devices/arm_controller.h"
#include "engine/devices/armd_protocol.h"
#include "engine/devices/tcp_socket.h"

#include <atomic>
#include <functional>
#include <list>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

namespace pomeseg::devices {

struct ArmdServerOptions {
  std::string host = "127.0.0.1";  ///< loopback by default
  int port = kArmdDefaultPort;     ///< 0: any free port (see port())
  std::string token;               ///< empty: no token required
  std::size_t maxMessageBytes = kArmdDefaultMaxMessage;
  std::chrono::milliseconds idleTimeout{60000};    ///< a connection silent this long is closed
  std::chrono::milliseconds messageTimeout{5000};  ///< a started message must complete within this
  std::chrono::milliseconds writeTimeout{5000};
  int maxClients = 16;
};

struct ArmdServerStats {
  std::size_t connections = 0;
  std::size_t requests = 0;
  std::size_t rejected = 0;  ///< requests answered with an error before reaching the arm
  std::size_t dropped = 0;   ///< connections closed for framing errors, timeouts or the token
};

/// Threading: the constructor binds; serve() runs the accept loop on the calling thread until
/// stop() (from any thread) or the stop token; each client is served on its own thread. The
/// arm controller is shared by all clients (it serialises moves itself; stop reaches any move).
class ArmdServer {
 public:
  ArmdServer(std::shared_ptr<ArmController> arm, ArmdServerOptions options);
  ~ArmdServer();
  ArmdServer(const ArmdServer&) = delete;
  ArmdServer& operator=(const ArmdServer&) = delete;

  [[nodiscard]] int port() const { return port_; }
  void serve(const std::stop_token& stop = {});
  void stop();
  [[nodiscard]] ArmdServerStats stats() const;
  /// One line per event (connections, errors) for the log; optional.
  void setLog(std::function<void(const std::string&)> log) { log_ = std::move(log); }

  /// Handles one request's text and returns the reply JSON (no I/O): the part the fuzzer drives.
  [[nodiscard]] nlohmann::json handle(std::string_view text, bool& closeConnection);

 private:
  /// A client's thread and whether it has finished (then serve() joins it and frees its stack).
  struct ClientThread {
    std::jthread thread;
    bool finished = false;  ///< guarded by mutex_
  };
  void serveClient(TcpSocket socket, const std::stop_token& stop);
  /// Joins the threads of clients that have gone; the caller holds mutex_.
  void reapFinishedClients();
  void log(const std::string& line) const;

  std::shared_ptr<ArmController> arm_;
  ArmdServerOptions options_;
  TcpSocket listener_;
  int port_ = 0;
  std::atomic<bool> stopping_{false};
  mutable std::mutex mutex_;
  ArmdServerStats stats_;
  int active_ = 0;
  std::list<ClientThread> clients_;
  std::function<void(const std::string&)> log_;
};

}  // namespace pomeseg::devices
