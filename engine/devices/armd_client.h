/// @brief ArmdClient: the engine's ArmController speaking pomeseg-armd's protocol (reconnects on the next call after a
/// lost connection).
#pragma once

#include "engine/devices/arm_controller.h"
#include "engine/devices/armd_protocol.h"
#include "engine/devices/tcp_socket.h"

#include <mutex>

namespace pomeseg::devices {

struct ArmdClientOptions {
  std::chrono::milliseconds connectTimeout{2000};
  std::chrono::milliseconds replyTimeout{10000};       ///< state, stop, set_canopy
  std::chrono::milliseconds moveReplyTimeout{300000};  ///< a move plans and executes before it answers
};

/// Threading: as ArmController. Requests share one connection under a mutex; stop() uses its own
/// short connection, so it reaches the server while a move() waits for its reply.
class ArmdClient final : public ArmController {
 public:
  ArmdClient(ArmdEndpoint endpoint, std::string token = {}, ArmdClientOptions options = {});

  [[nodiscard]] ArmState state() override;
  [[nodiscard]] MoveResult move(const MoveRequest& request, const std::stop_token& stop = {}) override;
  void stop() override;
  void setCanopy(const std::vector<Eigen::Vector3f>& centres, double voxel) override;
  [[nodiscard]] std::string describe() const override { return "pomeseg-armd at " + endpoint_.text(); }
  /// Round trip of a ping (ms); throws core::InputError when unreachable.
  double ping();

 private:
  /// Sends a request and returns the reply object; throws core::InputError on a lost connection.
  nlohmann::json call(ArmdRequest request, std::chrono::milliseconds timeout);
  [[nodiscard]] TcpSocket connectTo() const;
  nlohmann::json exchange(TcpSocket& socket, const nlohmann::json& request, std::chrono::milliseconds timeout) const;

  ArmdEndpoint endpoint_;
  std::string token_;
  ArmdClientOptions options_;
  std::mutex mutex_;
  TcpSocket socket_;
  std::int64_t nextId_ = 1;
};

}  // namespace pomeseg::devices
