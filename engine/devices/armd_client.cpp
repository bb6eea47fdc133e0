#include "engine/devices/armd_client.h"

#include "engine/core/error.h"

#include <chrono>

namespace pomeseg::devices {

ArmdClient::ArmdClient(ArmdEndpoint endpoint, std::string token, ArmdClientOptions options)
    : endpoint_(std::move(endpoint)), token_(std::move(token)), options_(options) {}

nlohmann::json ArmdClient::exchange(TcpSocket& socket, const nlohmann::json& request,
                                    std::chrono::milliseconds timeout) const {
  const std::string subject = "pomeseg-armd at " + endpoint_.text();
  if (!writeArmdMessage(socket, request.dump(), options_.replyTimeout)) {
    socket.close();
    throw core::InputError(subject, "lost the connection while sending a request");
  }
  std::string text;
  const FrameStatus status = readArmdMessage(socket, text, kArmdDefaultMaxMessage, timeout, timeout);
  if (status != FrameStatus::Ok) {
    socket.close();
    throw core::InputError(subject, status == FrameStatus::IdleTimeout
                                        ? "no reply within " + std::to_string(timeout.count()) + " ms"
                                        : "lost the connection (the server closed it or died)");
  }
  nlohmann::json reply;
  try {
    reply = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception&) {
    socket.close();
    throw core::InputError(subject, "the reply is not valid JSON");
  }
  if (!reply.is_object() || !reply.contains("ok") || !reply["ok"].is_boolean()) {
    socket.close();
    throw core::InputError(subject, "the reply is not an armd reply object");
  }
  return reply;
}

nlohmann::json ArmdClient::call(ArmdRequest request, std::chrono::milliseconds timeout) {
  const std::lock_guard lock(mutex_);
  request.token = token_;
  request.id = nextId_++;
  if (!socket_.valid()) {
    socket_ = connectTo();
  }
  nlohmann::json reply = exchange(socket_, armdRequestJson(request), timeout);
  if (reply.contains("id") && (!reply["id"].is_number_integer() || reply["id"].get<std::int64_t>() != *request.id)) {
    socket_.close();
    throw core::InputError("pomeseg-armd at " + endpoint_.text(), "the reply answers another request");
  }
  return reply;
}

ArmState ArmdClient::state() {
  ArmdRequest r;
  r.command = ArmdCommand::GetState;
  const nlohmann::json reply = call(r, options_.replyTimeout);
  if (!reply["ok"].get<bool>()) {
    throw core::InputError("pomeseg-armd at " + endpoint_.text(),
                           reply.value("error", std::string("get_state failed")));
  }
  try {
    return armStateFromJson(reply.at("state"));
  } catch (const std::exception& e) {
    throw core::InputError("pomeseg-armd at " + endpoint_.text(), e.what());
  }
}

MoveResult ArmdClient::move(const MoveRequest& request, const std::stop_token& stop) {
  ArmdRequest r;
  r.command = ArmdCommand::Move;
  r.move = request;
  const std::stop_callback onStop(stop, [this] {
    try {
      this->stop();
    } catch (const core::InputError&) {
      // The server is gone; the move's own call reports the lost connection.
    }
  });
  const nlohmann::json reply = call(r, options_.moveReplyTimeout);
  try {
    return moveResultFromJson(reply);
  } catch (const std::exception& e) {
    throw core::InputError("pomeseg-armd at " + endpoint_.text(), e.what());
  }
}

TcpSocket ArmdClient::connectTo() const {
  try {
    return TcpSocket::connect(endpoint_.host, endpoint_.port, options_.connectTimeout);
  } catch (const core::InputError& e) {
    throw core::InputError("pomeseg-armd at " + endpoint_.text(), e.reason() + " (is pomeseg-armd running?)");
  }
}

void ArmdClient::stop() {
  TcpSocket socket = connectTo();
  ArmdRequest r;
  r.command = ArmdCommand::Stop;
  r.token = token_;
  (void)exchange(socket, armdRequestJson(r), options_.replyTimeout);
}

void ArmdClient::setCanopy(const std::vector<Eigen::Vector3f>& centres, double voxel) {
  ArmdRequest r;
  r.command = ArmdCommand::SetCanopy;
  r.canopy = centres;
  r.voxel = voxel;
  const nlohmann::json reply = call(r, options_.replyTimeout);
  if (!reply["ok"].get<bool>()) {
    throw core::InputError("pomeseg-armd at " + endpoint_.text(),
                           reply.value("error", std::string("set_canopy failed")));
  }
}

double ArmdClient::ping() {
  const auto start = std::chrono::steady_clock::now();
  ArmdRequest r;
  r.command = ArmdCommand::Ping;
  (void)call(r, options_.replyTimeout);
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace pomeseg::devices
