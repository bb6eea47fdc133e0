#include "engine/batch/file_digest.h"

#include "engine/core/error.h"

#include <algorithm>
#include <array>
#include <fstream>
#include <memory>
#include <openssl/evp.h>
#include <vector>

namespace pomeseg::batch {
namespace {

namespace fs = std::filesystem;

/// One running SHA-256 (RAII over EVP_MD_CTX).
class Sha256 {
 public:
  Sha256() : context_(EVP_MD_CTX_new(), &EVP_MD_CTX_free) {
    if (!context_ || EVP_DigestInit_ex(context_.get(), EVP_sha256(), nullptr) != 1) {
      throw std::runtime_error("SHA-256 is not available from OpenSSL");
    }
  }
  void add(const void* data, std::size_t size) {
    if (EVP_DigestUpdate(context_.get(), data, size) != 1) {
      throw std::runtime_error("SHA-256 update failed");
    }
  }
  void add(std::string_view text) { add(text.data(), text.size()); }
  [[nodiscard]] std::string hex() {
    std::array<unsigned char, EVP_MAX_MD_SIZE> digest{};
    unsigned int size = 0;
    if (EVP_DigestFinal_ex(context_.get(), digest.data(), &size) != 1) {
      throw std::runtime_error("SHA-256 final failed");
    }
    static constexpr char kHex[] = "0123456789abcdef";
    std::string text;
    for (unsigned int i = 0; i < size; ++i) {
      text += kHex[digest[i] >> 4U];
      text += kHex[digest[i] & 15U];
    }
    return text;
  }

 private:
  std::unique_ptr<EVP_MD_CTX, decltype(&EVP_MD_CTX_free)> context_;
};

/// Adds the file's bytes; returns its size.
std::uintmax_t addFile(Sha256& hash, const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    throw core::InputError(file.string(), "cannot open file");
  }
  std::vector<char> buffer(1U << 20U);
  std::uintmax_t total = 0;
  while (in) {
    in.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
    const auto got = static_cast<std::size_t>(in.gcount());
    hash.add(buffer.data(), got);
    total += got;
  }
  if (in.bad()) {
    throw core::InputError(file.string(), "read error");
  }
  return total;
}

}  // namespace

std::string sha256Hex(std::string_view text) {
  Sha256 hash;
  hash.add(text);
  return hash.hex();
}

InputDigest digestPath(const fs::path& path) {
  InputDigest digest;
  digest.path = path;
  std::error_code error;
  const fs::file_status status = fs::status(path, error);
  if (error || !fs::exists(status)) {
    throw core::InputError(path.string(), "no such file or folder");
  }
  Sha256 hash;
  if (fs::is_regular_file(status)) {
    digest.bytes = addFile(hash, path);
    digest.files = 1;
    digest.sha256 = hash.hex();
    return digest;
  }
  if (!fs::is_directory(status)) {
    throw core::InputError(path.string(), "neither a file nor a folder");
  }
  std::vector<fs::path> files;
  for (fs::recursive_directory_iterator it(path, fs::directory_options::follow_directory_symlink, error), end;
       !error && it != end; it.increment(error)) {
    if (it->is_regular_file()) {
      files.push_back(fs::relative(it->path(), path));
    }
  }
  if (error) {
    throw core::InputError(path.string(), "cannot list the folder: " + error.message());
  }
  std::sort(files.begin(), files.end());
  for (const fs::path& relative : files) {
    const std::string name = relative.generic_string();
    hash.add(name.data(), name.size() + 1);  // with its terminating NUL: names cannot run into the bytes
    Sha256 fileHash;
    const std::uintmax_t size = addFile(fileHash, path / relative);
    hash.add(std::to_string(size) + ":" + fileHash.hex());
    digest.bytes += size;
  }
  digest.files = files.size();
  digest.sha256 = hash.hex();
  return digest;
}

}  // namespace pomeseg::batch
