#pragma once
// SHA-256 (FIPS 180-4), for the per-DUT record's hashes of the recipe and rig config that screened
// the part. Written here rather than taken from OpenSSL so that the station image, the cross and
// sanitizer builds need no further package for a hash of a few kB per run (README "DUT identity").
// Tested against the FIPS 180-4 example vectors (tests/config/test_sha256.cpp).
#include <string>
#include <string_view>

namespace tr::config {

// The digest of `bytes` as 64 lower-case hex digits (what sha256sum prints).
std::string sha256_hex(std::string_view bytes);

}  // namespace tr::config
