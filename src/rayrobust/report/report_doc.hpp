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
// plots/<name>.png and .svg.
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

// `images`: name -> PNG bytes of the plots that were drawn; an image without bytes is
// written as its caption and a note that the plot is missing.
std::string render_markdown(const ReportDoc& doc, const std::map<std::string, bool>& drawn);
std::string render_html(const ReportDoc& doc, const std::map<std::string, std::string>& png);

std::string base64(const std::string& bytes);

}  // namespace rayrobust::report
