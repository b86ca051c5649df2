#include "rayrobust/report/report_doc.hpp"

#include <sstream>

#include "rayrobust/verify/markup.hpp"

namespace rayrobust::report {

std::vector<const Image*> ReportDoc::images() const {
  std::vector<const Image*> out;
  for (const auto& s : sections)
    for (const auto& b : s.blocks)
      if (const auto* i = std::get_if<Image>(&b)) out.push_back(i);
  return out;
}

namespace {

std::string md_cell(std::string s) {
  for (std::size_t i = 0; (i = s.find('|', i)) != std::string::npos; i += 2) s.replace(i, 1, "\\|");
  return s;
}

std::string escape_html(const std::string& s) { return verify::escape_markup(s); }

// The inline Markdown the builder uses (`code`, **bold**), as HTML.
std::string inline_html(const std::string& s) {
  std::string out;
  bool code = false, bold = false, em = false;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (!code && s[i] == '*' && s.compare(i, 2, "**") != 0 &&
        (em || (i + 1 < s.size() && s[i + 1] != ' ' && s.find('*', i + 1) != std::string::npos))) {
      out += em ? "</em>" : "<em>";
      em = !em;
    } else if (s[i] == '`') {
      out += code ? "</code>" : "<code>";
      code = !code;
    } else if (!code && s.compare(i, 2, "**") == 0) {
      out += bold ? "</strong>" : "<strong>";
      bold = !bold;
      ++i;
    } else if (!code && s[i] == '\\' && i + 1 < s.size() && s[i + 1] == '|') {
      out += '|';
      ++i;
    } else {
      out += escape_html(std::string(1, s[i]));
    }
  }
  if (code) out += "</code>";
  if (em) out += "</em>";
  if (bold) out += "</strong>";
  return out;
}

const char* css = R"(
body{font-family:system-ui,-apple-system,"DejaVu Sans",sans-serif;margin:0;color:#1d2329;background:#fafafa;line-height:1.45}
header{background:#1d3557;color:#fff;padding:1.2rem 2rem}
header h1{margin:0;font-size:1.6rem}
nav{position:sticky;top:0;background:#e9eef3;padding:.4rem 2rem;border-bottom:1px solid #ccd;z-index:2;font-size:.9rem}
nav a{margin-right:1rem;color:#1d3557;text-decoration:none}
main{padding:0 2rem 3rem;max-width:1400px}
section{margin-top:2rem}
h2{border-bottom:2px solid #1d3557;padding-bottom:.2rem}
h3{margin-top:1.4rem}
.scroll{overflow-x:auto;max-width:100%}
table{border-collapse:collapse;font-size:.82rem;margin:.6rem 0}
th,td{border:1px solid #ccd;padding:.2rem .45rem;vertical-align:top}
th{background:#e9eef3}
td{white-space:nowrap}
td.wrap{white-space:normal;min-width:24rem}
header code{background:rgba(255,255,255,.16);color:#fff}
td.n{text-align:right;font-variant-numeric:tabular-nums}
tr:nth-child(even) td{background:#f2f4f7}
code{font-size:.85em;background:#eef;padding:0 .15rem;border-radius:2px}
figure{margin:1rem 0}
figure img{max-width:100%;height:auto;border:1px solid #ccd;background:#fff}
figcaption{font-size:.85rem;color:#445}
.missing{color:#a33}
)";

}  // namespace

std::string base64(const std::string& in) {
  static const char* table = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((in.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < in.size(); i += 3) {
    const unsigned v =
        (unsigned char)in[i] << 16 | (unsigned char)in[i + 1] << 8 | (unsigned char)in[i + 2];
    out += table[v >> 18 & 63];
    out += table[v >> 12 & 63];
    out += table[v >> 6 & 63];
    out += table[v & 63];
  }
  if (i < in.size()) {
    unsigned v = (unsigned char)in[i] << 16;
    if (i + 1 < in.size()) v |= (unsigned char)in[i + 1] << 8;
    out += table[v >> 18 & 63];
    out += table[v >> 12 & 63];
    out += i + 1 < in.size() ? table[v >> 6 & 63] : '=';
    out += '=';
  }
  return out;
}

std::string render_markdown(const ReportDoc& doc, const std::map<std::string, bool>& drawn,
                            bool svg) {
  std::ostringstream md;
  md << "# " << doc.title << "\n\n";
  for (const auto& p : doc.preamble) md << p.text << "\n\n";
  int n = 0;
  for (const auto& s : doc.sections) {
    md << "## " << ++n << ". " << s.title << "\n\n";
    for (const auto& b : s.blocks) {
      if (const auto* p = std::get_if<Paragraph>(&b)) {
        md << p->text << "\n\n";
      } else if (const auto* h = std::get_if<Heading>(&b)) {
        md << "### " << h->text << "\n\n";
      } else if (const auto* l = std::get_if<List>(&b)) {
        for (const auto& item : l->items) md << "- " << item << "\n";
        md << "\n";
      } else if (const auto* t = std::get_if<Table>(&b)) {
        md << "|";
        for (const auto& h2 : t->header) md << " " << md_cell(h2) << " |";
        md << "\n|";
        for (std::size_t c = 0; c < t->header.size(); ++c)
          md << (c < t->numeric.size() && t->numeric[c] ? "---:|" : "---|");
        md << "\n";
        for (const auto& row : t->rows) {
          md << "|";
          for (const auto& cell : row) md << " " << md_cell(cell) << " |";
          md << "\n";
        }
        md << "\n";
      } else if (const auto* i = std::get_if<Image>(&b)) {
        const auto it = drawn.find(i->name);
        if (it != drawn.end() && it->second)
          md << "![" << i->caption << "](plots/" << i->name << ".png)"
             << (svg ? " ([SVG](plots/" + i->name + ".svg))" : "") << "\n\n";
        else
          md << "*Plot not drawn: " << i->caption << ".*\n\n";
      }
    }
  }
  return md.str();
}

std::string render_html(const ReportDoc& doc, const std::map<std::string, std::string>& png) {
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
    << "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n<title>"
    << escape_html(doc.title) << "</title>\n<style>" << css
    << "</style>\n</head>\n<body>\n<header><h1>" << escape_html(doc.title) << "</h1>";
  for (const auto& p : doc.preamble) h << "<p>" << inline_html(p.text) << "</p>";
  h << "</header>\n<nav>";
  int n = 0;
  for (const auto& s : doc.sections)
    h << "<a href=\"#" << s.id << "\">" << ++n << ". " << escape_html(s.title) << "</a>";
  h << "</nav>\n<main>\n";
  n = 0;
  for (const auto& s : doc.sections) {
    h << "<section id=\"" << s.id << "\" class=\"report-section\">\n<h2>" << ++n << ". "
      << escape_html(s.title) << "</h2>\n";
    for (const auto& b : s.blocks) {
      if (const auto* p = std::get_if<Paragraph>(&b)) {
        h << "<p>" << inline_html(p->text) << "</p>\n";
      } else if (const auto* hd = std::get_if<Heading>(&b)) {
        h << "<h3>" << inline_html(hd->text) << "</h3>\n";
      } else if (const auto* l = std::get_if<List>(&b)) {
        h << "<ul>";
        for (const auto& item : l->items) h << "<li>" << inline_html(item) << "</li>";
        h << "</ul>\n";
      } else if (const auto* t = std::get_if<Table>(&b)) {
        h << "<div class=\"scroll\"><table><thead><tr>";
        for (const auto& c : t->header) h << "<th>" << inline_html(c) << "</th>";
        h << "</tr></thead><tbody>\n";
        for (const auto& row : t->rows) {
          h << "<tr>";
          for (std::size_t c = 0; c < row.size(); ++c)
            h << (c < t->numeric.size() && t->numeric[c] ? "<td class=\"n\">"
                  : row[c].size() > 80                   ? "<td class=\"wrap\">"
                                                         : "<td>")
              << inline_html(row[c]) << "</td>";
          h << "</tr>\n";
        }
        h << "</tbody></table></div>\n";
      } else if (const auto* i = std::get_if<Image>(&b)) {
        const auto it = png.find(i->name);
        if (it != png.end() && !it->second.empty())
          h << "<figure><img class=\"plot\" alt=\"" << escape_html(i->caption)
            << "\" src=\"data:image/png;base64," << base64(it->second) << "\"><figcaption>"
            << inline_html(i->caption) << "</figcaption></figure>\n";
        else
          h << "<p class=\"missing\">Plot not drawn: " << inline_html(i->caption) << ".</p>\n";
      }
    }
    h << "</section>\n";
  }
  // For tests in a headless browser: how many images decoded, which sections exist,
  // and any script error, as attributes of <body>.
  h << "</main>\n<script>\n"
       "window.addEventListener('error',function(){var "
       "b=document.body;b.dataset.errors=String(Number(b.dataset.errors||0)+1);});\n"
       "window.addEventListener('load',function(){var imgs=[].slice.call(document.images);"
       "var ok=imgs.filter(function(i){return i.complete&&i.naturalWidth>0;}).length;"
       "document.body.dataset.images=ok+'/'+imgs.length;"
       "document.body.dataset.sections=[].slice.call(document.querySelectorAll('section.report-"
       "section')).map(function(s){return s.id;}).join(',');"
       "document.body.dataset.ready='yes';});\n"
       "</script>\n</body>\n</html>\n";
  return h.str();
}

}  // namespace rayrobust::report
