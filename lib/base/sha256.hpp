// SHA-256 of a file (FIPS 180-4), for the provenance of inputs.
#pragma once

#include <string>

namespace fracfsi {

std::string sha256_hex(const std::string& bytes);
std::string sha256_file(const std::string& path);  // InputError if unreadable

}  // namespace fracfsi
