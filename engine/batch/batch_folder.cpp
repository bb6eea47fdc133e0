#include "engine/batch/batch_folder.h"

#include "engine/core/error.h"
#include "engine/io/atomic_file.h"
#include "engine/io/json_file.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <sys/file.h>
#include <system_error>
#include <unistd.h>

namespace pomeseg::batch {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr const char* kRecordFormat = "pomeseg-batch";

fs::path oldFolder(const fs::path& out, const std::string& id) {
  return itemsFolder(out) / (".old-" + id);
}
fs::path lockPath(const fs::path& out, const std::string& id) {
  return itemsFolder(out) / ".locks" / (id + ".lock");
}

void syncPath(const fs::path& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd >= 0) {
    ::fsync(fd);
    ::close(fd);
  }
}

/// True when another process holds the item's lock (tested without keeping it).
bool lockedElsewhere(const fs::path& out, const std::string& id) {
  std::error_code error;
  if (!fs::exists(lockPath(out, id), error)) {
    return false;
  }
  return !ItemLock::tryAcquire(out, id).has_value();
}

}  // namespace

void writeBatchRecord(const fs::path& out, const BatchRecord& record) {
  io::requireCreatable(out);
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) {  // e.g. a file where the folder should be
    throw core::InputError(out.string(), "cannot create the output folder: " + ec.message());
  }
  io::writeJsonFile(out / "batch.json", {{"format", kRecordFormat},
                                         {"version", 1},
                                         {"manifest", record.manifest.string()},
                                         {"config_file", record.configFile},
                                         {"config", record.baseConfig}});
}

BatchRecord readBatchRecord(const fs::path& out) {
  const fs::path file = out / "batch.json";
  std::error_code error;
  if (!fs::exists(file, error)) {
    throw core::InputError(out.string(), "not a batch folder (no batch.json; batch run or batch slurm makes one)");
  }
  const json document = io::readJsonFile(file);
  if (!document.is_object() || !document.contains("format") || document["format"] != kRecordFormat) {
    throw core::InputError(file.string(), "not a batch record");
  }
  try {
    BatchRecord record;
    record.manifest = document.at("manifest").get<std::string>();
    record.configFile = document.value("config_file", std::string());
    record.baseConfig = document.value("config", json::object());
    return record;
  } catch (const json::exception& e) {
    throw core::InputError(file.string(), std::string("malformed batch record: ") + e.what());
  }
}

fs::path itemsFolder(const fs::path& out) {
  return out / "items";
}
fs::path itemFolder(const fs::path& out, const std::string& id) {
  return itemsFolder(out) / id;
}
fs::path partialFolder(const fs::path& out, const std::string& id) {
  return itemsFolder(out) / (".partial-" + id);
}

std::optional<ItemLock> ItemLock::tryAcquire(const fs::path& out, const std::string& id) {
  const fs::path path = lockPath(out, id);
  fs::create_directories(path.parent_path());
  const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) {
    throw core::InputError(path.string(), std::string("cannot open the item's lock: ") + std::strerror(errno));
  }
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    ::close(fd);
    return std::nullopt;
  }
  return ItemLock(fd);
}

ItemLock::ItemLock(ItemLock&& other) noexcept : fd_(other.fd_) {
  other.fd_ = -1;
}

ItemLock::~ItemLock() {
  if (fd_ >= 0) {
    ::close(fd_);  // releases the flock
  }
}

void writeSyncedFile(const fs::path& file, const std::string& text) {
  const int fd = ::open(file.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) {
    throw core::InputError(file.string(), std::string("cannot write: ") + std::strerror(errno));
  }
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) {
      continue;
    }
    if (n <= 0) {
      const int code = errno;
      ::close(fd);
      throw core::InputError(file.string(), std::string("cannot write: ") + std::strerror(code));
    }
    done += static_cast<std::size_t>(n);
  }
  ::fsync(fd);
  ::close(fd);
}

void removeLeftovers(const fs::path& out, const std::string& id) {
  fs::remove_all(partialFolder(out, id));
  fs::remove_all(oldFolder(out, id));
}

void publishItem(const fs::path& out, const std::string& id) {
  const fs::path target = itemFolder(out, id);
  const fs::path aside = oldFolder(out, id);
  const fs::path partial = partialFolder(out, id);
  syncPath(partial);
  fs::remove_all(aside);
  std::error_code error;
  if (fs::exists(target, error)) {
    // One atomic swap where the file system has it (ext4, xfs, btrfs, tmpfs): the item is always there, old or new;
    // the partial folder then holds the old item and is removed (or, after a kill, by the next run).
    if (::renameat2(AT_FDCWD, partial.c_str(), AT_FDCWD, target.c_str(), RENAME_EXCHANGE) == 0) {
      syncPath(itemsFolder(out));
      fs::remove_all(partial);
      return;
    }
    fs::rename(target, aside);  // e.g. NFS: a kill between these two renames leaves the item only as .old-ID
  }
  fs::rename(partial, target);
  syncPath(itemsFolder(out));
  fs::remove_all(aside);
}

std::string statusName(ItemStatus status) {
  switch (status) {
    case ItemStatus::Done:
      return "done";
    case ItemStatus::Failed:
      return "failed";
    case ItemStatus::Pending:
      return "pending";
    case ItemStatus::Stale:
      return "stale";
    case ItemStatus::Running:
      return "running";
    case ItemStatus::Invalid:
      return "invalid";
  }
  return "unknown";
}

std::vector<InputDigest> digestInputs(const BatchItem& item) {
  std::vector<InputDigest> digests;
  for (const fs::path& input : item.inputs) {
    digests.push_back(digestPath(input));
  }
  if (item.groundTruth && (item.inputs.empty() || item.groundTruth->parent_path() != item.inputs.front())) {
    digests.push_back(digestPath(*item.groundTruth));  // inside a session folder it is already in its digest
  }
  return digests;
}

std::vector<ItemState> assessBatch(const fs::path& out, const Manifest& manifest, const json& baseConfig,
                                   bool checkInputs) {
  std::vector<ItemState> states(manifest.rows);
  for (const ManifestProblem& problem : manifest.problems) {
    states[problem.index] = {problem.id, problem.index, problem.row, ItemStatus::Invalid, problem.line(), std::nullopt};
  }
  for (const BatchItem& item : manifest.items) {
    ItemState& state = states[item.index];
    state.id = item.id;
    state.index = item.index;
    state.row = item.row;
    if (lockedElsewhere(out, item.id)) {
      state.status = ItemStatus::Running;
    }
    try {
      state.provenance = readProvenance(itemFolder(out, item.id));
    } catch (const core::InputError& e) {
      state.status = state.status == ItemStatus::Running ? ItemStatus::Running : ItemStatus::Stale;
      state.message = e.what();
      continue;
    }
    if (state.status == ItemStatus::Running || !state.provenance) {
      continue;
    }
    if (!state.provenance->succeeded) {
      state.status = ItemStatus::Failed;
      state.message = state.provenance->error;
      continue;
    }
    try {
      const ItemPlan plan = planItem(item, baseConfig);
      const std::vector<InputDigest> inputs = checkInputs ? digestInputs(item) : state.provenance->inputs;
      state.message = staleReason(*state.provenance, plan, inputs);
      state.status = state.message.empty() ? ItemStatus::Done : ItemStatus::Stale;
    } catch (const core::InputError& e) {
      state.status = ItemStatus::Stale;
      state.message = e.what();
    }
  }
  return states;
}

BatchFolderState readBatchFolder(const fs::path& out, bool checkInputs) {
  BatchFolderState state;
  state.record = readBatchRecord(out);
  state.manifest = readManifest(state.record.manifest);
  state.items = assessBatch(out, state.manifest, state.record.baseConfig, checkInputs);
  return state;
}

}  // namespace pomeseg::batch
