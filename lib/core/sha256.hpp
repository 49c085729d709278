#pragma once
#include <string>
#include <string_view>

namespace dembreak {
/// Lower-case hex SHA-256 of `bytes` (OpenSSL's libcrypto).
std::string sha256_hex(std::string_view bytes);
}  // namespace dembreak
