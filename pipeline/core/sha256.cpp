#include "pipeline/core/sha256.h"

#include <openssl/evp.h>

#include <cstdio>
#include <fstream>
#include <memory>
#include <vector>

#include "pipeline/core/error.h"

namespace msk {
namespace {

struct DigestContext {
  DigestContext() : ctx(EVP_MD_CTX_new()) {
    if (!ctx || EVP_DigestInit_ex(ctx, EVP_sha256(), nullptr) != 1)
      throw InternalError("OpenSSL: cannot initialise SHA-256");
  }
  ~DigestContext() { EVP_MD_CTX_free(ctx); }
  void Update(const void* data, size_t n) {
    if (EVP_DigestUpdate(ctx, data, n) != 1) throw InternalError("OpenSSL: SHA-256 update failed");
  }
  std::string HexDigest() {
    unsigned char md[EVP_MAX_MD_SIZE];
    unsigned int len = 0;
    if (EVP_DigestFinal_ex(ctx, md, &len) != 1) throw InternalError("OpenSSL: SHA-256 final failed");
    static const char* hex = "0123456789abcdef";
    std::string out;
    out.reserve(2 * len);
    for (unsigned int i = 0; i < len; ++i) {
      out.push_back(hex[md[i] >> 4]);
      out.push_back(hex[md[i] & 15]);
    }
    return out;
  }
  EVP_MD_CTX* ctx;
};

}  // namespace

std::string Sha256OfFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "cannot open file to compute its sha256 (missing or unreadable)");
  DigestContext digest;
  std::vector<char> buffer(1 << 16);
  while (in) {
    in.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
    if (in.gcount() > 0) digest.Update(buffer.data(), static_cast<size_t>(in.gcount()));
  }
  if (in.bad()) throw InputError(path, "", "read error while computing sha256");
  return digest.HexDigest();
}

std::string Sha256OfString(const std::string& data) {
  DigestContext digest;
  digest.Update(data.data(), data.size());
  return digest.HexDigest();
}

}  // namespace msk
