// The report's charts as inline SVG for index.html: each row's average success with its 95 %
// interval, and per task every row's success side by side (tasks as rows, so the chart keeps a
// laptop screen's width for any number of tasks). Intervals: Student's t over repeats where a row
// has two or more, else Wilson's score interval over its episodes (the caption says which).
#pragma once

#include <string>

#include "eval/report.h"

namespace tudp::eval {

std::string averages_chart_svg(const Table& table);
std::string tasks_chart_svg(const Table& table);

}  // namespace tudp::eval
