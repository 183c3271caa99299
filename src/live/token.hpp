#pragma once
// The live view's control token: 128 random bits as 32 hex digits, drawn from the kernel's
// random source (/dev/urandom through std::random_device). It is printed on the
// terminal only: never logged, never written to the run folder.
#include <string>
#include <string_view>

namespace helmcal::live {

std::string make_token();

// Compares in time independent of where the strings differ, so the token cannot be guessed a
// character at a time from response times.
bool token_matches(std::string_view expected, std::string_view given);

}  // namespace helmcal::live
