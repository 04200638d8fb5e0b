#include "handsplatter/server/credentials.h"

#include <sodium.h>

#include <array>
#include <cstdint>
#include <semaphore>

#include "handsplatter/core/error.h"

namespace hs::server {

namespace {

// At most two argon2id hashes at once, whatever the number of requests: each takes 64 MiB, and
// a burst of sign-ins (an attacker's, before the rate limit has counted their failures) must not
// take the machine's memory.
std::counting_semaphore<2>& hashing_slots() {
  static std::counting_semaphore<2> slots(2);
  return slots;
}

struct HashingSlot {
  HashingSlot() { hashing_slots().acquire(); }
  ~HashingSlot() { hashing_slots().release(); }
  HashingSlot(const HashingSlot&) = delete;
  HashingSlot& operator=(const HashingSlot&) = delete;
};

void start_sodium() {
  static const int started = sodium_init();
  if (started < 0) throw Error("libsodium could not start", "server credentials");
}

std::string hex(const unsigned char* bytes, std::size_t n) {
  std::string out(n * 2 + 1, '\0');
  sodium_bin2hex(out.data(), out.size(), bytes, n);
  out.pop_back();
  return out;
}

}  // namespace

std::string hash_password(std::string_view password) {
  start_sodium();
  std::array<char, crypto_pwhash_STRBYTES> out{};
  const HashingSlot slot;
  if (crypto_pwhash_str(out.data(), password.data(), password.size(), crypto_pwhash_OPSLIMIT_INTERACTIVE,
                        crypto_pwhash_MEMLIMIT_INTERACTIVE) != 0) {
    throw Error("cannot hash the password (out of memory)", "argon2id");
  }
  return std::string(out.data());
}

bool verify_password(std::string_view password, const std::string& hash) {
  start_sodium();
  const HashingSlot slot;
  return crypto_pwhash_str_verify(hash.c_str(), password.data(), password.size()) == 0;
}

std::string random_token() {
  start_sodium();
  std::array<unsigned char, 32> bytes{};
  randombytes_buf(bytes.data(), bytes.size());
  return hex(bytes.data(), bytes.size());
}

std::string token_digest(std::string_view token) {
  start_sodium();
  std::array<unsigned char, 32> digest{};
  crypto_generichash(digest.data(), digest.size(), reinterpret_cast<const unsigned char*>(token.data()),
                     token.size(), nullptr, 0);
  return hex(digest.data(), digest.size());
}

bool same_secret(std::string_view a, std::string_view b) {
  start_sodium();
  if (a.size() != b.size()) return false;
  return sodium_memcmp(a.data(), b.data(), a.size()) == 0;
}

bool acceptable_password(std::string_view password) { return password.size() >= 10 && password.size() <= 1024; }

}  // namespace hs::server
