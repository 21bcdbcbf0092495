// The report's tables as format-neutral grids, its plots as LinePlots,, and their Markdown, LaTeX (booktabs),
// HTML and CSV renderings. Internal to the report (report.h says what the tables hold).
//
// Call order: build a Grid from a Table (success_grid, components_grid, ...), then render it with
// to_markdown / to_latex / to_html; the CSV writers work from the Report's numbers directly, with
// the 95 % intervals that the grids leave out.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "eval/plots.h"
#include "eval/report.h"

namespace tudp::eval {

enum class Emphasis { kNone, kBold, kUnderline };

// a cell's text is UTF-8 ("±", "✓", "✗", "σ", "—"); to_latex maps those to LaTeX
struct GridCell {
  std::string text;
  Emphasis emphasis = Emphasis::kNone;
};

struct Grid {
  std::string title;
  std::vector<GridCell> header;
  std::vector<std::vector<GridCell>> rows;
  std::size_t references_from = SIZE_MAX;  // the first reference row (a rule above it); SIZE_MAX = none
  std::string align = "l";                 // per column 'l' or 'r'; columns beyond it are right-aligned
  std::vector<std::string> notes;          // printed under the table (e.g. tasks not comparable with RLBench)

  bool left(std::size_t column) const { return column < align.size() && align[column] == 'l'; }
};

// per-task success: label, one column per task, Avg, Avg rank ("mean ± std", % over repeats)
Grid success_grid(const Table& table);
// components ablation: label, action-wise, velocity limit, early termination, success %, time s
Grid components_grid(const Table& table);
// radius or variance ablation: the param (descending), label, average success %
Grid param_grid(const Table& table, const std::string& key, const std::string& symbol);
// iterations: method, label, N/K, average success %, inference s per action (ascending N per method)
Grid iterations_grid(const Table& table);
// The one grid an ablation group's table has besides its success grid, by group: components_grid,
// radius and variance param_grid, iterations_grid; none for the main table. `latex`: whether the
// report writes a .tex of it besides the Markdown.
struct GroupGrid {
  Grid grid;
  bool latex = true;
};
std::optional<GroupGrid> group_grid(const Table& table);
// failures: task, label, unsuccessful of episodes, a count per failure reason, the unmet conditions
Grid failures_grid(const Table& table);

// the keyframe errors of the trainings the report's runs evaluated: task (then "all"), and per training
// its median position error (cm) on training and on validation samples; empty rows when none
Grid training_grid(const Report& report);

// the iterations plot of a table: per method its average success (%, error bars the std over repeats)
// or, with `time_per_action`, its mean inference time per action (s), against params.iterations
LinePlot iterations_plot(const Table& table, bool time_per_action);

std::string to_markdown(const Grid& grid);
std::string to_latex(const Grid& grid);  // a booktabs tabular; needs \usepackage{booktabs,amssymb}
std::string to_html(const Grid& grid);   // a <table>

// long-format CSVs: one line per (row, task) plus "Avg" with mean, std, ci95 and counts
std::string success_csv(const Table& table);
// every row of the ablation groups with its params, average success, interval and time per action
std::string ablations_csv(const Report& report);
// per setting, row and task: episodes, unsuccessful, each failure reason, the unmet conditions
std::string failures_csv(const Report& report);

// "87.5 ± 17.7", or "87.5" with one repeat; "—" when absent
std::string format_stat(const std::optional<SuccessStat>& s);
std::string escape_html(const std::string& s);
// a name as it may appear in a file name: every character but letters, digits, '-' and '_' as '_'
std::string file_part(const std::string& s);
// the display name of a method in plots and tables: "TUDP", "DDPM", "Oracle", "Random"
std::string method_name(const std::string& method);

}  // namespace tudp::eval
