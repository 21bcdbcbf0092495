// The report's grids rendered: Markdown (padded columns), LaTeX (booktabs) and HTML tables.
#include <algorithm>
#include <cctype>
#include <string>

#include "eval/tables.h"

namespace tudp::eval {
namespace {

// the width of UTF-8 text in code points
std::size_t width(const std::string& s) {
  std::size_t n = 0;
  for (unsigned char c : s) n += (c & 0xC0) != 0x80 ? 1 : 0;
  return n;
}

std::string markdown_cell(const GridCell& c) {
  std::string t;
  for (char ch : c.text) t += ch == '|' ? std::string("\\|") : std::string(1, ch);
  switch (c.emphasis) {
    case Emphasis::kBold:
      return "**" + t + "**";
    case Emphasis::kUnderline:
      return "<u>" + t + "</u>";
    case Emphasis::kNone:
      break;
  }
  return t;
}

std::string escape_latex(const std::string& s) {
  static const std::vector<std::pair<std::string, std::string>> kMap = {{"\\", "\\textbackslash{}"},
                                                                        {"&", "\\&"},
                                                                        {"%", "\\%"},
                                                                        {"$", "\\$"},
                                                                        {"#", "\\#"},
                                                                        {"_", "\\_"},
                                                                        {"{", "\\{"},
                                                                        {"}", "\\}"},
                                                                        {"~", "\\textasciitilde{}"},
                                                                        {"^", "\\textasciicircum{}"},
                                                                        {"±", "$\\pm$"},
                                                                        {"✓", "$\\checkmark$"},
                                                                        {"✗", "$\\times$"},
                                                                        {"σ", "$\\sigma$"},
                                                                        {"—", "--"}};
  std::string out;
  for (std::size_t i = 0; i < s.size();) {
    bool mapped = false;
    for (const auto& [from, to] : kMap)
      if (s.compare(i, from.size(), from) == 0) {
        out += to;
        i += from.size();
        mapped = true;
        break;
      }
    if (!mapped) out += s[i++];
  }
  return out;
}

std::string latex_cell(const GridCell& c) {
  const std::string t = escape_latex(c.text);
  switch (c.emphasis) {
    case Emphasis::kBold:
      return "\\textbf{" + t + "}";
    case Emphasis::kUnderline:
      return "\\underline{" + t + "}";
    case Emphasis::kNone:
      break;
  }
  return t;
}

std::string html_cell(const GridCell& c) {
  const std::string t = escape_html(c.text);
  switch (c.emphasis) {
    case Emphasis::kBold:
      return "<b>" + t + "</b>";
    case Emphasis::kUnderline:
      return "<u>" + t + "</u>";
    case Emphasis::kNone:
      break;
  }
  return t;
}

}  // namespace

std::string file_part(const std::string& s) {
  std::string out;
  for (char c : s) out += std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' ? c : '_';
  return out;
}

std::string escape_html(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string to_markdown(const Grid& g) {
  // cells as they will print, to pad every column to its widest
  std::vector<std::vector<std::string>> lines;
  lines.emplace_back();
  for (const auto& c : g.header) lines.back().push_back(markdown_cell(c));
  for (const auto& row : g.rows) {
    lines.emplace_back();
    for (const auto& c : row) lines.back().push_back(markdown_cell(c));
  }
  std::vector<std::size_t> widths(g.header.size(), 3);
  for (const auto& line : lines)
    for (std::size_t i = 0; i < line.size(); ++i) widths[i] = std::max(widths[i], width(line[i]));
  auto print = [&](const std::vector<std::string>& line) {
    std::string out = "|";
    for (std::size_t i = 0; i < line.size(); ++i) {
      const std::string pad(widths[i] - width(line[i]), ' ');
      out += ' ';
      out += g.left(i) ? line[i] + pad : pad + line[i];
      out += " |";
    }
    return out + "\n";
  };
  std::string out = print(lines[0]) + "|";
  for (std::size_t i = 0; i < widths.size(); ++i)
    out += g.left(i) ? ':' + std::string(widths[i] + 1, '-') + '|' : std::string(widths[i] + 1, '-') + ":|";
  out += "\n";
  for (std::size_t r = 1; r < lines.size(); ++r) out += print(lines[r]);
  for (const auto& n : g.notes) out += "\n" + n + "\n";
  return out;
}

std::string to_latex(const Grid& g) {
  std::string spec;
  for (std::size_t i = 0; i < g.header.size(); ++i) spec += g.left(i) ? "l" : "r";
  std::string out = "% " + g.title + "\n% needs \\usepackage{booktabs,amssymb}\n\\begin{tabular}{" + spec +
                    "}\n\\toprule\n";
  auto line = [](const std::vector<GridCell>& cells) {
    std::string s;
    for (std::size_t i = 0; i < cells.size(); ++i) {
      if (i > 0) s += " & ";
      s += latex_cell(cells[i]);
    }
    return s + " \\\\\n";
  };
  out += line(g.header) + "\\midrule\n";
  for (std::size_t r = 0; r < g.rows.size(); ++r) {
    if (r == g.references_from && r > 0) out += "\\midrule\n";
    out += line(g.rows[r]);
  }
  out += "\\bottomrule\n\\end{tabular}\n";
  for (const auto& n : g.notes) out += "% " + n + "\n";
  return out;
}

std::string to_html(const Grid& g) {
  std::string out = "<table>\n<caption>" + escape_html(g.title) + "</caption>\n<thead><tr>";
  for (std::size_t i = 0; i < g.header.size(); ++i)
    out += std::string(g.left(i) ? "<th class=\"l\">" : "<th>") + html_cell(g.header[i]) + "</th>";
  out += "</tr></thead>\n<tbody>\n";
  for (std::size_t r = 0; r < g.rows.size(); ++r) {
    out += r >= g.references_from ? "<tr class=\"reference\">" : "<tr>";
    for (std::size_t i = 0; i < g.rows[r].size(); ++i)
      out += std::string(g.left(i) ? "<td class=\"l\">" : "<td>") + html_cell(g.rows[r][i]) + "</td>";
    out += "</tr>\n";
  }
  out += "</tbody>\n</table>\n";
  for (const auto& n : g.notes) out += "<p class=\"note\">" + escape_html(n) + "</p>\n";
  return out;
}

}  // namespace tudp::eval
