// SHA-256 of files and strings for provenance (OpenSSL libcrypto EVP API).
#pragma once

#include <string>

namespace msk {

// Lower-case hex digest of the file's bytes. Missing/unreadable file →
// InputError naming the file.
std::string Sha256OfFile(const std::string& path);

// Lower-case hex digest of the bytes of `data`.
std::string Sha256OfString(const std::string& data);

}  // namespace msk
