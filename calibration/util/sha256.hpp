#pragma once
// SHA-256 (FIPS 180-4) through OpenSSL's EVP interface: the checksum that ties a calibrated
// material to the exact data set it was fitted to, and that guards library records on read.
#include <filesystem>
#include <string>
#include <string_view>

namespace bpmcal::io {

// Lower-case hex digest of the bytes.
std::string sha256_hex(std::string_view bytes);

// Digest of a file's bytes; throws InputError naming the file when it cannot be read.
std::string sha256_file(const std::filesystem::path& file);

// Digest of a folder: every regular file below it (hidden ones and those named `skip` aside),
// taken in sorted relative-path order, each contributing "relative/path\0<file digest>\n".
// Renaming, adding or changing any file changes it; the folder's location does not.
std::string sha256_tree(const std::filesystem::path& folder, std::string_view skip = {});

}  // namespace bpmcal::io
