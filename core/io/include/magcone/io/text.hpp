// Text that comes from outside (command lines, files, links), checked before it is used:
//   decimal numbers  [+-] digits [. digits] [(e|E) [+-] digits], or [+-] . digits [...]:
//                    nothing else (no hex, no inf or nan, no spaces), the one form every
//                    front end and both builds (glibc, Emscripten's libc) read alike;
//   UTF-8            strings that end up in JSON must be valid UTF-8; file names that are
//                    not are reported with the bad bytes as \xNN;
//   excerpts         a value quoted in a message is cut to a readable length;
//   files            read whole, regular files and pipes alike (/dev/stdin), up to a size
//                    limit, so that no buffer grows with what an input claims.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace magcone::io {

// True when text is a decimal number of the form above; value is then its value (+-inf
// when it overflows: the caller decides whether that is allowed).
bool parse_decimal(std::string_view text, double& value);

bool valid_utf8(std::string_view text);
// text unchanged when it is valid UTF-8, else every byte that is not part of a valid
// sequence written as \xNN.
std::string utf8_escaped(std::string_view text);

// text when it is at most max_chars bytes, else its start, "...", and its size in bytes;
// UTF-8 escaped either way (a message must stay printable).
std::string excerpt(std::string_view text, std::size_t max_chars = 64);

// Reads the whole file at path into out: a regular file, a pipe or a character device
// (/dev/stdin). Returns an empty string on success, else what went wrong ("no such file",
// "is a folder", "larger than 16 MiB", ...), without the path.
std::string read_file(const std::string& path, std::size_t max_bytes, std::string& out);

constexpr std::size_t kMiB = std::size_t{1} << 20;

}  // namespace magcone::io
