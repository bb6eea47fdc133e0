/// @brief SHA-256 digests of text, files and whole folders (OpenSSL's EVP interface), for batch provenance.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace pomeseg::batch {

/// An input's checksum as a provenance file records it. Threading: a plain value.
struct InputDigest {
  std::filesystem::path path;
  std::string sha256;  ///< 64 lower-case hex digits
  std::uintmax_t bytes = 0;
  std::size_t files = 0;  ///< 1 for a file; the regular files of a folder
};

/// SHA-256 of `text` in hex.
[[nodiscard]] std::string sha256Hex(std::string_view text);

/// A file's digest, or a folder's: SHA-256 over its regular files in sorted relative-path order (each file's
/// relative path, size and bytes), so a renamed, added, removed or changed file changes it. Symbolic links are
/// followed. Throws core::InputError naming the path when it is missing or unreadable.
[[nodiscard]] InputDigest digestPath(const std::filesystem::path& path);

}  // namespace pomeseg::batch
