// Bounded IDL strings (`string<N>` in idl/, a char[N+1] array in the C types): the one
// copy-in and copy-out helper every service uses. Header-only, no DDS calls.
#pragma once

#include <cstddef>
#include <cstring>
#include <string>
#include <string_view>

namespace cohelm::dds {

/// Copies s into dst (at most N - 1 characters, then NUL). False when s was cut.
template <std::size_t N>
bool set_text(char (&dst)[N], std::string_view s) {
  const std::size_t n = s.size() < N - 1 ? s.size() : N - 1;
  std::memcpy(dst, s.data(), n);
  dst[n] = '\0';
  return n == s.size();
}

/// The text of a bounded string (up to its NUL, or all N characters without one).
template <std::size_t N>
std::string text_of(const char (&src)[N]) {
  return std::string(src, strnlen(src, N));
}

}  // namespace cohelm::dds
