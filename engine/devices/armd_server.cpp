#include "engine/devices/armd_server.h"

#include "engine/core/error.h"

#include <chrono>

namespace pomeseg::devices {
namespace {

/// Constant-time comparison of the shared secret.
bool sameToken(const std::string& a, const std::string& b) {
  unsigned char diff = a.size() == b.size() ? 0 : 1;
  for (std::size_t i = 0; i < b.size(); ++i) {
    diff |= static_cast<unsigned char>(static_cast<unsigned char>(i < a.size() ? a[i] : 0) ^
                                       static_cast<unsigned char>(b[i]));
  }
  return diff == 0;
}

nlohmann::json errorReply(const std::string& type, const std::optional<std::int64_t>& id, const std::string& reason) {
  nlohmann::json j{{"type", type}, {"ok", false}, {"error", reason}};
  if (id) {
    j["id"] = *id;
  }
  return j;
}

}  // namespace

ArmdServer::ArmdServer(std::shared_ptr<ArmController> arm, ArmdServerOptions options)
    : arm_(std::move(arm)), options_(std::move(options)) {
  listener_ = TcpSocket::listen(options_.host, options_.port);
  port_ = listener_.localPort();
}

ArmdServer::~ArmdServer() {
  stop();
  std::list<ClientThread> clients;
  {
    const std::lock_guard lock(mutex_);
    clients.swap(clients_);
  }
  for (auto& c : clients) {
    c.thread.request_stop();
  }
  clients.clear();  // joins
}

void ArmdServer::stop() {
  stopping_ = true;
  arm_->stop();
}

ArmdServerStats ArmdServer::stats() const {
  const std::lock_guard lock(mutex_);
  return stats_;
}

void ArmdServer::log(const std::string& line) const {
  if (log_) {
    log_(line);
  }
}

void ArmdServer::reapFinishedClients() {
  // A finished thread's join returns at once; until then its stack stays allocated (a leak per connection).
  clients_.remove_if([](const ClientThread& c) { return c.finished; });
}

void ArmdServer::serve(const std::stop_token& stop) {
  while (!stopping_ && !stop.stop_requested()) {
    TcpSocket client = listener_.accept(std::chrono::milliseconds(100));
    const std::lock_guard lock(mutex_);
    reapFinishedClients();
    if (!client.valid()) {
      continue;
    }
    ++stats_.connections;
    if (active_ >= options_.maxClients) {
      ++stats_.dropped;
      (void)writeArmdMessage(client, errorReply("error", std::nullopt, "too many clients").dump(),
                             std::chrono::milliseconds(500));
      log("refused a client: too many clients");
      continue;
    }
    ++active_;
    ClientThread& slot = clients_.emplace_back();
    slot.thread = std::jthread([this, &slot, socket = std::move(client)](const std::stop_token& st) mutable {
      serveClient(std::move(socket), st);
      const std::lock_guard innerLock(mutex_);
      --active_;
      slot.finished = true;
    });
  }
}

nlohmann::json ArmdServer::handle(std::string_view text, bool& closeConnection) {
  closeConnection = false;
  ArmdRequest request;
  try {
    request = parseArmdRequest(text);
  } catch (const ProtocolError& e) {
    const std::lock_guard lock(mutex_);
    ++stats_.rejected;
    return errorReply("error", std::nullopt, e.what());
  }
  const std::string type = armdCommandName(request.command);
  if (!options_.token.empty() && !sameToken(request.token, options_.token)) {
    closeConnection = true;
    const std::lock_guard lock(mutex_);
    ++stats_.rejected;
    return errorReply(type, request.id, "unauthorised: missing or wrong token");
  }
  nlohmann::json reply{{"type", type}, {"ok", true}};
  if (request.id) {
    reply["id"] = *request.id;
  }
  try {
    switch (request.command) {
      case ArmdCommand::Ping:
        break;
      case ArmdCommand::GetState:
        reply["state"] = armStateJson(arm_->state());
        break;
      case ArmdCommand::Stop:
        arm_->stop();
        break;
      case ArmdCommand::SetCanopy: {
        const auto start = std::chrono::steady_clock::now();
        arm_->setCanopy(request.canopy, request.voxel);
        reply["voxels"] = request.canopy.size();
        reply["timings"] = {
            {"scene_ms", std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count()}};
        break;
      }
      case ArmdCommand::Move: {
        const MoveResult result = arm_->move(request.move);
        const nlohmann::json body = moveResultJson(result);
        reply.update(body);
        reply["ok"] = result.success;
        if (!result.success) {
          reply["error"] = result.stage + ": " + result.reason;
        }
        break;
      }
    }
  } catch (const core::InputError& e) {
    return errorReply(type, request.id, e.what());
  } catch (const std::exception& e) {
    return errorReply(type, request.id, std::string("internal error: ") + e.what());
  }
  {
    const std::lock_guard lock(mutex_);
    ++stats_.requests;
  }
  return reply;
}

void ArmdServer::serveClient(TcpSocket socket, const std::stop_token& stop) {
  std::string message;
  const auto tick = std::chrono::milliseconds(200);
  auto idleSince = std::chrono::steady_clock::now();
  while (!stopping_ && !stop.stop_requested()) {
    const FrameStatus status =
        readArmdMessage(socket, message, options_.maxMessageBytes, tick, options_.messageTimeout);
    if (status == FrameStatus::IdleTimeout) {
      if (std::chrono::steady_clock::now() - idleSince > options_.idleTimeout) {
        log("closed an idle connection");
        const std::lock_guard lock(mutex_);
        ++stats_.dropped;
        return;
      }
      continue;
    }
    if (status == FrameStatus::Closed) {
      return;
    }
    if (status != FrameStatus::Ok) {
      const std::string reason =
          status == FrameStatus::TooLarge ? "message larger than " + std::to_string(options_.maxMessageBytes) + " bytes"
          : status == FrameStatus::Truncated
              ? "message not completed within " + std::to_string(options_.messageTimeout.count()) + " ms"
              : "connection error";
      (void)writeArmdMessage(socket, errorReply("error", std::nullopt, reason).dump(), options_.writeTimeout);
      log("dropped a client: " + reason);
      const std::lock_guard lock(mutex_);
      ++stats_.dropped;
      return;
    }
    bool close = false;
    const nlohmann::json reply = handle(message, close);
    if (!writeArmdMessage(socket, reply.dump(), options_.writeTimeout) || close) {
      if (close) {
        log("dropped a client: " + reply.value("error", std::string()));
        const std::lock_guard lock(mutex_);
        ++stats_.dropped;
      }
      return;
    }
    idleSince = std::chrono::steady_clock::now();
  }
}

}  // namespace pomeseg::devices
