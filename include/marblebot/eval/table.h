#pragma once
// A table of an experiment: named columns and rows of already formatted cells, written as CSV
// (comma separated, one header line) or as a Markdown table.
#include <string>
#include <vector>

namespace marblebot::eval {

class Table {
 public:
  explicit Table(std::vector<std::string> columns) : columns_(std::move(columns)) {}
  /// Appends a row; it must have one cell per column (checked: an internal error otherwise).
  void add(std::vector<std::string> cells);
  const std::vector<std::string>& columns() const { return columns_; }
  const std::vector<std::vector<std::string>>& rows() const { return rows_; }
  /// Header line and one line per row, cells joined by commas, each line ending in '\n'.
  std::string csv() const;
  /// A GitHub-flavoured Markdown table.
  std::string markdown() const;

 private:
  std::vector<std::string> columns_;
  std::vector<std::vector<std::string>> rows_;
};

/// printf-style formatting of one number ("%.3f", "%.4g", ...).
std::string format(const char* pattern, double value);
/// Fixed-point with `decimals` decimals; "" for a non-finite value.
std::string fixedOrEmpty(double value, int decimals);

}  // namespace marblebot::eval
