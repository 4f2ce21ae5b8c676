#pragma once
// PNG plots of the learning module (drawn with OpenCV inside the module; no OpenCV types here).
#include <string>
#include <vector>

#include "marblebot/learning/q_learning.h"

namespace marblebot::learning {

/// Learning curve: mean discounted training return per window against episodes, with the
/// optimal expected return as a horizontal line. Writes a PNG to `path`.
void writeLearningCurvePng(const std::string& path, const std::vector<LearningCurvePoint>& curve,
                           double optimal_return, double learned_return);

/// Heat map of values[row * cols + col] with labels and each cell's value printed.
void writeHeatMapPng(const std::string& path, const std::string& title, const std::string& row_name,
                     const std::vector<std::string>& row_labels, const std::string& col_name,
                     const std::vector<std::string>& col_labels, const std::vector<double>& values);

}  // namespace marblebot::learning
