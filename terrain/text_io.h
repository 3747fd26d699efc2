// Small text and file helpers shared by the file readers and writers (heightfields,
// meshes, property files, outputs): whitespace and CSV splitting, whole-token number
// parsing, "file:line: what" errors and write-then-rename. terrain/ is the lowest folder
// that reads files, so contact/, magicformula/ and engine/ can all use it.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace bt::text {

// Without leading and trailing spaces, tabs, CR and LF.
std::string trim(std::string_view s);
std::string lower(std::string s);
// Whitespace-separated tokens.
std::vector<std::string> split_ws(std::string_view s);
// Comma-separated cells, each trimmed; a trailing comma gives a last empty cell.
std::vector<std::string> split_csv(std::string_view line);

// The whole token as a number (a leading '+' is accepted; "inf" and "nan" parse, so
// callers check std::isfinite where they need it). False if it is not one number.
bool parse_double(std::string_view token, double& value);
bool parse_long(std::string_view token, long& value);

// Walks text line by line (LF or CRLF; a CR stays in the line, trim and split_ws drop it).
class LineCursor {
 public:
  explicit LineCursor(std::string_view text) : text_(text) {}
  // The next line; false at the end of the text.
  bool next(std::string_view& line);
  long number() const { return number_; }  // 1-based number of the last line returned

 private:
  std::string_view text_;
  std::size_t pos_ = 0;
  long number_ = 0;
};

// "file:line" (line > 0) or "file" (line <= 0: the whole file).
std::string where(const std::string& file, long line);

// Throws Error("file:line: what").
template <class Error>
[[noreturn]] void fail_at(const std::string& file, long line, const std::string& what) {
  throw Error(where(file, line) + ": " + what);
}

// The whole file as bytes; throws std::runtime_error("path: cannot open <what>").
std::string read_file(const std::string& path, const std::string& what = "file");

// Writes text to "<path>.partial" and renames it to path, so a reader never sees a
// half-written file; on failure the .partial is removed and std::runtime_error names
// the path.
void write_file_atomically(const std::string& path, std::string_view text);

}  // namespace bt::text
