#pragma once

#include <stdexcept>
#include <string>

namespace floorscan {

// Every error the library raises. The message names the stage, the file and the position, so the
// CLI can print it as one line: "<stage>: <file>: <position>: <what>".
class Error : public std::runtime_error {
public:
    Error(std::string stage, std::string file, std::string position, const std::string& what);

    const std::string& stage() const { return stage_; }
    const std::string& file() const { return file_; }
    const std::string& position() const { return position_; }
    // The bare description, without stage, file and position.
    const std::string& detail() const { return detail_; }

private:
    std::string stage_;
    std::string file_;
    std::string position_;
    std::string detail_;
};

// The user asked for something impossible: a missing file, an option out of range. Exit code 2.
class UsageError : public Error {
public:
    using Error::Error;
};

// A file or input that cannot be used: unreadable, empty, no valid points. Exit code 1.
class InputError : public Error {
public:
    using Error::Error;
};

// A file whose content breaks its format: truncated, malformed header, counts that disagree.
class FormatError : public InputError {
public:
    using InputError::InputError;
};

// The input was read but a stage cannot produce a result from it (no floor, no walls).
class ProcessingError : public Error {
public:
    using Error::Error;
};

// A failure writing an output (disk full, permission denied).
class OutputError : public Error {
public:
    using Error::Error;
};

// `text` with control characters (tab and newline included) and bytes that are not valid UTF-8
// written as \xNN: every Error message goes through it.
std::string printable(const std::string& text);

// Positions for error messages.
std::string at_byte(unsigned long long offset);
std::string at_line(unsigned long long line);

}  // namespace floorscan
