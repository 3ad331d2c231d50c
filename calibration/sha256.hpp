// SHA-256 (FIPS 180-4) of a file's bytes: the input checksums of a calibration's provenance.
#pragma once

#include <filesystem>
#include <string>

namespace granwave::calibration {

std::string sha256_hex(const std::string& bytes); // 64 lowercase hex digits
std::string
sha256_file(const std::filesystem::path& file); // throws std::runtime_error if unreadable

} // namespace granwave::calibration
