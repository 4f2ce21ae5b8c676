#include "marblebot/eval/table.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "marblebot/core/error.h"

namespace marblebot::eval {

void Table::add(std::vector<std::string> cells) {
  MB_ASSERT(cells.size() == columns_.size(), "table row with the wrong number of cells");
  rows_.push_back(std::move(cells));
}

namespace {

std::string joined(const std::vector<std::string>& cells, const char* separator) {
  std::string line;
  for (std::size_t i = 0; i < cells.size(); ++i) line += (i ? separator : "") + cells[i];
  return line;
}

}  // namespace

std::string Table::csv() const {
  std::string text = joined(columns_, ",") + "\n";
  for (const auto& row : rows_) text += joined(row, ",") + "\n";
  return text;
}

std::string Table::markdown() const {
  std::string text = "| " + joined(columns_, " | ") + " |\n|";
  for (std::size_t i = 0; i < columns_.size(); ++i) text += " --- |";
  text += "\n";
  for (const auto& row : rows_) text += "| " + joined(row, " | ") + " |\n";
  return text;
}

std::string format(const char* pattern, double value) {
  char text[64];
  std::snprintf(text, sizeof text, pattern, value);
  return text;
}

std::string fixedOrEmpty(double value, int decimals) {
  if (!std::isfinite(value)) return "";
  std::ostringstream out;
  out.setf(std::ios::fixed);
  out.precision(decimals);
  out << value;
  return out.str();
}

}  // namespace marblebot::eval
