// Errors that come from outside the program: a file, a model, an image, the command line.
//
// Every such error says what went wrong and where (a file with its byte offset or line, an option,
// an image id), so the CLI can print one line `handsplatter: <what>: <where>`. Internal invariants
// use assert; anything read from input throws hs::Error (exit code 1) or hs::UsageError (exit 2).
#pragma once

#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <utility>

namespace hs {

class Error : public std::runtime_error {
 public:
  explicit Error(std::string what, std::string where = {});

  const std::string& what_part() const { return what_; }
  const std::string& where() const { return where_; }

 private:
  std::string what_;
  std::string where_;
};

// A mistake in how the tool was called (bad option value, missing argument).
class UsageError : public Error {
 public:
  using Error::Error;
};

// A bad value in an options struct, thrown by its check(). The message describes the setting in
// words and `where` names the struct's member (e.g. "CarveOptions::min_views"); `field` is that
// member's address, by which a front end that bound it (the CLI binds flags to members) can name
// its own spelling instead. Libraries never name command-line flags.
class OptionError : public UsageError {
 public:
  OptionError(std::string what, const void* field, std::string member)
      : UsageError(std::move(what), std::move(member)), field_(field) {}
  const void* field() const { return field_; }

 private:
  const void* field_;
};

// "file.bin at byte 1234", the form every binary parser uses for `where`.
std::string at_byte(const std::filesystem::path& file, std::uint64_t offset);
// "file.txt line 12", the form every text parser uses for `where`.
std::string at_line(const std::filesystem::path& file, std::uint64_t line);

}  // namespace hs
