// The report as a document: sections of paragraphs, tables, lists and images, built
// once from results.json and rendered twice, as Markdown (report.md) and as one
// self-contained HTML page (index.html), so the two always say the same thing.
#pragma once

#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <variant>
#include <vector>

namespace rayrobust::report {

// Inline text: `code` spans and **bold** are written in Markdown syntax and rendered
// by both writers.
struct Paragraph {
  std::string text;
};
struct Table {
  std::vector<std::string> header;
  std::vector<bool> numeric;  // right-aligned columns
  std::vector<std::vector<std::string>> rows;
};
struct List {
  std::vector<std::string> items;
};
// A plot the plotter draws from `spec` (reports/plot.py), written as
// plots/<name>.png (and .svg on request).
struct Image {
  std::string name, caption;
  nlohmann::json spec;
};
struct Heading {
  std::string text;  // a sub-heading inside a section
};
using Block = std::variant<Paragraph, Table, List, Image, Heading>;

struct Section {
  std::string id, title;
  std::vector<Block> blocks;
};

struct ReportDoc {
  std::string title;
  std::vector<Paragraph> preamble;
  std::vector<Section> sections;

  std::vector<const Image*> images() const;
};

// Markdown: `drawn` says which plots have their plots/<name>.png; with `svg`, each of them
// also has its plots/<name>.svg (rayrobust report --svg), which the page links beside the
// image. HTML: `png` holds name -> PNG bytes of the plots that were drawn, embedded in the
// page. In both, a plot not drawn is written as its caption and a note that it is missing.
std::string render_markdown(const ReportDoc& doc, const std::map<std::string, bool>& drawn,
                            bool svg = false);
std::string render_html(const ReportDoc& doc, const std::map<std::string, std::string>& png);

std::string base64(const std::string& bytes);

}  // namespace rayrobust::report
