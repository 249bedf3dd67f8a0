#pragma once
// Low-level CSV pieces shared by every reader: a buffered line reader with line
// numbers, field splitting with column numbers, strict number parsing, and fast
// fixed-point number formatting. Plain comma-separated text; quoted fields are refused.
#include <cstddef>
#include <cstdio>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace imualign::io {

// Longest line any reader accepts: a longer one means the file is not a text log (or is
// binary, or has lost its line ends) and is refused rather than read into memory.
inline constexpr std::size_t kMaxLineBytes = 1 << 20;

// Reads a file line by line in bounded memory. Strips "\n", "\r\n" and a leading UTF-8 BOM.
class LineReader {
 public:
  explicit LineReader(const std::string& path);  // throws InputError if the file cannot be opened
  ~LineReader();
  LineReader(const LineReader&) = delete;
  LineReader& operator=(const LineReader&) = delete;

  // Next line without its terminator; false at end of file. The view is valid until the next call.
  bool next(std::string_view& line);
  std::size_t line_number() const { return line_number_; }  // 1-based number of the last line returned
  const std::string& path() const { return path_; }

 private:
  bool refill();
  std::string path_;
  std::FILE* file_ = nullptr;
  std::vector<char> buffer_;
  std::size_t begin_ = 0;
  std::size_t end_ = 0;
  bool eof_ = false;
  bool first_ = true;
  std::size_t line_number_ = 0;
};

// Splits on ',' into views; offsets[i] is the 0-based character offset of field i.
void split_fields(std::string_view line, std::vector<std::string_view>& fields, std::vector<std::size_t>& offsets);

// Strict parse of one finite number with the shared number reader (io/number.hpp: no
// '+', spaces, hex, nan/inf, decimal comma, overflow). Throws InputError naming file, line,
// column and column name.
double parse_finite(std::string_view field, const std::string& file, std::size_t line, std::size_t column,
                    std::string_view column_name);

// Strict integer field in [lo, hi] (e.g. a sample index); InputError as above.
long long parse_integer_field(std::string_view field, const std::string& file, std::size_t line, std::size_t column,
                              std::string_view column_name, long long lo, long long hi);

// Writes v with exactly `decimals` digits after the point (round half away from zero);
// falls back to shortest round-trip form for magnitudes beyond 1e15 / 10^decimals.
// Returns the end pointer. `out` must have 40 bytes free. Throws std::invalid_argument on
// a NaN or infinity: no CSV writer writes a non-finite number.
char* format_fixed(char* out, double v, int decimals);

}  // namespace imualign::io
