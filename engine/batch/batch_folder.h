/// @brief A batch's output folder: its layout, the record of what it was asked to run (batch.json), the per-item
/// locks, the atomic publication of an item, and every item's state (done / failed / pending / stale / running).
#pragma once

#include "engine/batch/manifest.h"
#include "engine/batch/provenance.h"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace pomeseg::batch {

/// What `batch run` / `batch slurm` was given, so `status`, `collect` and the GUI need only the folder.
struct BatchRecord {
  std::filesystem::path manifest;                        ///< absolute
  nlohmann::json baseConfig = nlohmann::json::object();  ///< the --config document ({} = the defaults)
  std::string configFile;                                ///< where it came from ("" = none)
};

/// Writes OUT/batch.json (atomically; the folder is created).
void writeBatchRecord(const std::filesystem::path& out, const BatchRecord& record);
/// Reads OUT/batch.json; core::InputError "not a batch folder" when there is none, or when it is malformed.
[[nodiscard]] BatchRecord readBatchRecord(const std::filesystem::path& out);

[[nodiscard]] std::filesystem::path itemsFolder(const std::filesystem::path& out);
[[nodiscard]] std::filesystem::path itemFolder(const std::filesystem::path& out, const std::string& id);
/// Where an item is made before it is published (".partial-ID"); a killed run leaves it for the next to remove.
[[nodiscard]] std::filesystem::path partialFolder(const std::filesystem::path& out, const std::string& id);

/// An exclusive advisory lock (flock) on one item, held while it runs. Threading: owned by one thread; the lock is
/// released by the destructor or by the process's death (so a SIGKILL leaves no stale lock).
class ItemLock {
 public:
  /// The lock, or nullopt when another process (another shard or batch run) holds it.
  [[nodiscard]] static std::optional<ItemLock> tryAcquire(const std::filesystem::path& out, const std::string& id);
  ItemLock(ItemLock&& other) noexcept;
  ItemLock& operator=(ItemLock&& other) = delete;
  ItemLock(const ItemLock&) = delete;
  ItemLock& operator=(const ItemLock&) = delete;
  ~ItemLock();

 private:
  explicit ItemLock(int fd) : fd_(fd) {}
  int fd_ = -1;
};

/// Replaces OUT/items/ID by its partial folder in renames only, syncing the files and folders so a crash leaves
/// either the old item or the new one: an atomic exchange of the two folders (renameat2 RENAME_EXCHANGE), then the
/// old one removed; where the file system cannot exchange, the old folder is moved aside first and removed after.
void publishItem(const std::filesystem::path& out, const std::string& id);
/// Removes what an interrupted run left of an item (its partial folder, a folder moved aside).
void removeLeftovers(const std::filesystem::path& out, const std::string& id);
/// Writes `text` to `file` and fsyncs it (provenance must reach the disk before the item is published).
void writeSyncedFile(const std::filesystem::path& file, const std::string& text);

enum class ItemStatus { Done, Failed, Pending, Stale, Running, Invalid };
[[nodiscard]] std::string statusName(ItemStatus status);

/// One manifest row's state in the folder. Threading: a plain value.
struct ItemState {
  std::string id;
  std::size_t index = 0;
  std::size_t row = 0;
  ItemStatus status = ItemStatus::Pending;
  std::string message;  ///< the failure's line, why it is stale, or why the row is invalid
  std::optional<Provenance> provenance;
};

/// Every row of `manifest` against OUT (input checksums are computed for the items that are done). `checkInputs`
/// false skips them (a done item is then only checked for its build and settings).
[[nodiscard]] std::vector<ItemState> assessBatch(const std::filesystem::path& out, const Manifest& manifest,
                                                 const nlohmann::json& baseConfig, bool checkInputs = true);

/// A batch folder read back: what it was asked to run and every row's state (what `batch status`, `batch collect`
/// and the GUI's Batch dock show).
struct BatchFolderState {
  BatchRecord record;
  Manifest manifest;
  std::vector<ItemState> items;
};

/// readBatchRecord, the manifest it names, and assessBatch with its base configuration. Throws core::InputError when
/// OUT is not a batch folder or its manifest cannot be read.
[[nodiscard]] BatchFolderState readBatchFolder(const std::filesystem::path& out, bool checkInputs = true);

/// The digests of an item's inputs (its input paths and its ground truth).
[[nodiscard]] std::vector<InputDigest> digestInputs(const BatchItem& item);

}  // namespace pomeseg::batch
