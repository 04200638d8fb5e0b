// Secrets, by libsodium: password hashes (argon2id, libsodium's "interactive" cost: 64 MiB and
// a few tenths of a second a hash, which is what makes a stolen database slow to attack),
// random tokens for sessions and CSRF, the hash under which a session token is stored (so the
// database never holds a token that would let its reader log in), and a comparison that takes
// the same time whatever the bytes. At most two hashes are computed at once (a bound on the
// memory a burst of sign-ins can take: 2 x 64 MiB); the others wait their turn.
#pragma once

#include <string>
#include <string_view>

namespace hs::server {

// hs::Error when libsodium cannot start or the hash cannot be made (out of memory).
std::string hash_password(std::string_view password);
bool verify_password(std::string_view password, const std::string& hash);
// 32 random bytes as 64 lower-case hex digits.
std::string random_token();
// BLAKE2b-256 of the token, hex: what the sessions table keeps.
std::string token_digest(std::string_view token);
bool same_secret(std::string_view a, std::string_view b);
// Passwords a clinic may use: 10 to 1024 bytes (argon2 hashes any length; the cap keeps a
// request from making the server hash megabytes).
bool acceptable_password(std::string_view password);

}  // namespace hs::server
