// The report as one self-contained HTML page: inline CSS, every table as an HTML table, the plots as
// inline SVG, the runs with their resolved configs and every warning. Nothing is loaded from elsewhere.
#pragma once

#include <string>

#include "eval/report.h"

namespace tudp::eval {

std::string index_html(const Report& report);

}  // namespace tudp::eval
