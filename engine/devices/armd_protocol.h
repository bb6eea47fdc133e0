/// @brief The pomeseg-armd protocol: 4-byte big-endian length + JSON object per message; request parsing with full
/// validation, reply encoding.
#pragma once

#include "engine/devices/arm_controller.h"
#include "engine/devices/tcp_socket.h"

#include <nlohmann/json.hpp>

#include <chrono>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace pomeseg::devices {

constexpr std::size_t kArmdDefaultMaxMessage = 8U << 20U;  ///< bytes of one message's JSON
constexpr int kArmdDefaultPort = 47800;
constexpr std::size_t kArmdMaxPathPoints = 2000;  ///< waypoints of a path in a move request or reply

/// A request the server must refuse; what() is the reason sent back.
class ProtocolError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class ArmdCommand { Ping, GetState, Move, Stop, SetCanopy };
[[nodiscard]] const char* armdCommandName(ArmdCommand command);

struct ArmdRequest {
  ArmdCommand command = ArmdCommand::Ping;
  std::optional<std::int64_t> id;  ///< echoed in the reply
  std::string token;
  MoveRequest move;                     ///< Move
  std::vector<Eigen::Vector3f> canopy;  ///< SetCanopy
  double voxel = 0.03;
};

/// Parses and validates one request: a JSON object with a known "type", only known fields, of
/// the right types, finite and in range. Throws ProtocolError with the reason.
/// Threading: pure function.
[[nodiscard]] ArmdRequest parseArmdRequest(std::string_view text);
/// The request's JSON (the client side).
[[nodiscard]] nlohmann::json armdRequestJson(const ArmdRequest& request);

[[nodiscard]] nlohmann::json armStateJson(const ArmState& state);
[[nodiscard]] ArmState armStateFromJson(const nlohmann::json& json);
[[nodiscard]] nlohmann::json moveResultJson(const MoveResult& result);
[[nodiscard]] MoveResult moveResultFromJson(const nlohmann::json& json);

/// Frame I/O. readArmdMessage waits up to `idle` for a message to start, then `messageTimeout`
/// for the rest of it; a length above `maxBytes` is refused without reading the body.
enum class FrameStatus { Ok, Closed, IdleTimeout, Truncated, TooLarge, Error };
[[nodiscard]] FrameStatus readArmdMessage(const TcpSocket& socket, std::string& out, std::size_t maxBytes,
                                          std::chrono::milliseconds idle, std::chrono::milliseconds messageTimeout);
[[nodiscard]] bool writeArmdMessage(const TcpSocket& socket, const std::string& json,
                                    std::chrono::milliseconds timeout);

/// HOST:PORT of an armd.
struct ArmdEndpoint {
  std::string host = "127.0.0.1";
  int port = kArmdDefaultPort;
  /// Parses "HOST:PORT" (or ":PORT"); throws core::InputError naming `subject`.
  [[nodiscard]] static ArmdEndpoint parse(const std::string& text, const std::string& subject);
  [[nodiscard]] std::string text() const { return host + ":" + std::to_string(port); }
};

/// The shared secret: the file's first line, trimmed; throws core::InputError when missing or empty.
[[nodiscard]] std::string readTokenFile(const std::string& path);

}  // namespace pomeseg::devices
